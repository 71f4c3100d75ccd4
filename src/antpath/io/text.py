"""0/1 text matrices (.txt, .dat, no extension) and CSV (.csv).

One row per line, row 0 first, ``1`` blocked and ``0`` free. The reader is forgiving
about the ways grids get pasted around: values may be separated by whitespace, commas
or semicolons; ``#`` and ``%`` start comments; blank lines are skipped; and MATLAB
matrices such as ``G=[0 0 1; 1 0 0];`` (on one line or many) are understood.

Examples
--------
>>> from antpath.io.text import parse_text
>>> parse_text("G=[0 1;\\n 1 0];").astype(int).tolist()
[[0, 1], [1, 0]]
>>> parse_text("# a room\\n0,0,1\\n1;0;0\\n").astype(int).tolist()
[[0, 0, 1], [1, 0, 0]]
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np

from ..errors import InvalidMap
from ..grid import GridMap
from ._files import read_text, write_text

_SEPARATORS = re.compile(r"[\s,;]+")
# ``G = [``, ``map=[[`` ...: a MATLAB (or Python) assignment in front of the matrix
_ASSIGNMENT = re.compile(r"^[A-Za-z_]\w*\s*=\s*")
_COMMENT = re.compile(r"[#%].*$")
#: peak bytes per byte of file while a text map is parsed (tokens, rows; measured: 10,
#: more when the cells are written 0.0 / 1.0)
LOAD_EXPANSION = 32


def _rows(text: str) -> list[tuple[int, list[str]]]:
    """(line number, tokens) of each data row, comments and brackets removed."""
    lines = text.splitlines()
    # a bracket anywhere means MATLAB: a ';' then ends a row rather than separating values
    matlab = any("[" in _COMMENT.sub("", line) for line in lines)
    rows: list[tuple[int, list[str]]] = []
    for number, raw in enumerate(lines, start=1):
        line = _COMMENT.sub("", raw).strip()
        line = _ASSIGNMENT.sub("", line)
        line = line.replace("[", " ").replace("]", " ").strip()
        pieces = line.split(";") if matlab else [line]
        for piece in pieces:
            tokens = [t for t in _SEPARATORS.split(piece.strip()) if t]
            if tokens:
                rows.append((number, tokens))
    return rows


def _cell_value(token: str, number: int, source: str) -> bool:
    if token == "0":
        return False
    if token == "1":
        return True
    try:
        value = float(token)
    except ValueError:
        raise InvalidMap(
            f"{source} line {number}: value {token!r} is not 0 or 1; "
            "a text map holds 0 (free) and 1 (blocked) only"
        ) from None
    if math.isnan(value):
        raise InvalidMap(f"{source} line {number}: value {token!r} is NaN; mark each cell 0 (free) or 1 (blocked)")
    if value in (0.0, 1.0):
        return bool(value)
    raise InvalidMap(
        f"{source} line {number}: value {token!r} is not 0 or 1; "
        "a text map holds 0 (free) and 1 (blocked) only"
    )


def parse_text(text: str, source: str = "<text>") -> np.ndarray:
    """The blocked array of a 0/1 text matrix; ``source`` names it in error messages."""
    rows = _rows(text.removeprefix("\ufeff"))
    if not rows:
        raise InvalidMap(f"{source} is empty: it has no rows of 0/1 values; write one map row per line")
    first_line, first = rows[0]
    width = len(first)
    for index, (number, tokens) in enumerate(rows, start=1):
        if len(tokens) != width:
            raise InvalidMap(
                f"{source} line {number}: row {index} has {len(tokens)} values, row 1 has {width}; "
                "every row of a map needs the same number of cells"
            )
    return np.array(
        [[_cell_value(t, number, source) for t in tokens] for number, tokens in rows], dtype=bool
    )


def load_text(path: Path) -> GridMap:
    """Read a 0/1 text or CSV map."""
    blocked = parse_text(read_text(path, "a 0/1 text map", LOAD_EXPANSION), str(path))
    return GridMap(blocked, name=path.name)


def format_text(blocked: np.ndarray, separator: str = " ") -> str:
    """One line per row, 0 free and 1 blocked, joined by ``separator``."""
    return "".join(separator.join("1" if b else "0" for b in row) + "\n" for row in np.asarray(blocked))


def save_text(grid: GridMap, path: Path) -> None:
    separator = "," if path.suffix.lower() == ".csv" else " "
    write_text(path, format_text(grid.blocked, separator))
