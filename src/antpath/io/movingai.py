"""MovingAI benchmark files: ``.map`` grids and ``.scen`` scenario lists.

A ``.map`` file (Sturtevant's format) starts with a header::

    type octile
    height 49
    width 49
    map

then ``height`` rows of ``width`` characters. ``.``, ``G`` and ``S`` are passable; every
other character (``@``, ``O``, ``T``, ``W``, ...) is blocked.

A ``.scen`` file optionally starts with ``version 1`` and then holds one problem per
line, tab separated: ``bucket map width height start_x start_y goal_x goal_y optimal``.
**x is the column and y the row**, so a scenario's ``start`` is ``(start_y, start_x)``.
The published optima assume 8-connected moves with no corner cutting.

Examples
--------
>>> from antpath.io.movingai import parse_scen_line
>>> s = parse_scen_line("0\\tarena.map\\t49\\t49\\t19\\t26\\t19\\t29\\t3.00000000")
>>> s.start, s.goal, s.optimal, s.decimals
((26, 19), (29, 19), 3.0, 8)
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import NamedTuple

import numpy as np

from ..errors import InvalidMap, MapNotFound
from ..grid import Cell, GridMap
from ._files import check_cells, file_status, read_text, write_text

#: peak bytes the .map reader holds per cell (text, row list, joined bytes, mask; measured)
LOAD_BYTES_PER_CELL = 16
#: peak bytes per byte of a .map or .scen file while it is parsed
LOAD_EXPANSION = 16

#: characters a unit can stand on; everything else is an obstacle
PASSABLE = ".GS"



class Scenario(NamedTuple):
    """One problem of a ``.scen`` file; cells are ``(row, col)``."""

    bucket: int
    map_name: str
    width: int
    height: int
    start: Cell
    goal: Cell
    optimal: float
    #: digits after the decimal point of the printed optimum (older files print 6
    #: significant digits, so compare with a tolerance of about ``10 ** -decimals``)
    decimals: int


_HEADER_HELP = "a MovingAI .map starts with 'type octile', 'height H', 'width W', 'map'"


def parse_movingai(text: str, path: Path) -> np.ndarray:
    """The blocked array of a ``.map`` file's text; ``path`` names it in errors."""
    lines = text.splitlines()
    if not any(line.strip() for line in lines):
        raise InvalidMap(f"{path} is empty; {_HEADER_HELP}")
    # pad a short file so a truncated header is reported at the line that is missing
    header = (lines + [""] * 4)[:4]
    if header[0].split()[:1] != ["type"]:
        raise InvalidMap(f"{path} line 1: expected 'type octile', got {header[0].strip()!r}; {_HEADER_HELP}")
    if header[0].split()[1:] != ["octile"]:
        # 'type hex' and other grids have other neighbours: read as octile they would be wrong maps
        raise InvalidMap(f"{path} line 1: map type {' '.join(header[0].split()[1:])!r} is not supported; antpath "
                         "reads octile grids only ('type octile', 8 neighbours)")
    size: dict[str, int] = {}
    for number in (2, 3):
        parts = header[number - 1].split()
        key = parts[0].lower() if parts else ""
        # ASCII digits only: str.isdigit() also accepts '²', which int() refuses; at most 18
        # digits, so int() never meets Python's 4300-digit limit (the size check follows)
        value = parts[1] if len(parts) == 2 else ""
        if len(parts) != 2 or key not in ("height", "width") or key in size \
                or not (value.isascii() and value.isdigit() and len(value) <= 18) or int(value) == 0:
            raise InvalidMap(
                f"{path} line {number}: expected 'height H' or 'width W' with a positive integer, "
                f"got {header[number - 1].strip()!r}; {_HEADER_HELP}"
            )
        size[key] = int(parts[1])
    if header[3].strip().lower() != "map":
        raise InvalidMap(f"{path} line 4: expected 'map', got {header[3].strip()!r}; the grid rows follow a 'map' line")
    height, width = size["height"], size["width"]
    # a header asking for billions of cells is refused before the rows are looked at
    check_cells(height, width, str(path), LOAD_BYTES_PER_CELL)
    body = lines[4:]
    # trailing blank lines are harmless; anything else past the last row is not
    while body and not body[-1].strip():
        body.pop()
    if len(body) < height:
        raise InvalidMap(
            f"{path} has {len(body)} map rows but its header says height {height}; "
            "add the missing rows or fix the header"
        )
    if len(body) > height:
        raise InvalidMap(
            f"{path} line {5 + height}: more than the {height} rows the header announces; "
            "remove the extra rows or fix the header"
        )
    for row, line in enumerate(body):
        if len(line) != width:
            raise InvalidMap(
                f"{path} line {5 + row}: row {row + 1} has {len(line)} characters, the header says width {width}; "
                "every row needs exactly width characters"
            )
    chars = np.frombuffer("".join(body).encode("utf-8", "replace"), dtype=np.uint8)
    if chars.size != height * width:  # a non-ASCII character took more than one byte
        raise InvalidMap(f"{path} holds non-ASCII characters in its rows; use . G S for free and @ O T W for blocked")
    passable = np.isin(chars, np.frombuffer(PASSABLE.encode(), dtype=np.uint8))
    return ~passable.reshape(height, width)


def load_movingai_map(path: str | Path) -> GridMap:
    """Read a MovingAI ``.map`` file."""
    path = Path(path)
    blocked = parse_movingai(read_text(path, "a MovingAI .map file", LOAD_EXPANSION), path)
    return GridMap(blocked, name=path.name)


def format_movingai(blocked: np.ndarray) -> str:
    h, w = blocked.shape
    rows = ("".join("@" if b else "." for b in row) for row in np.asarray(blocked))
    return f"type octile\nheight {h}\nwidth {w}\nmap\n" + "".join(r + "\n" for r in rows)


def save_movingai(grid: GridMap, path: Path) -> None:
    write_text(path, format_movingai(grid.blocked))


def _decimals(text: str) -> int:
    mantissa = text.lower().split("e")[0]
    return len(mantissa.split(".")[1]) if "." in mantissa else 0


def parse_scen_line(line: str, source: str = "<scen>", number: int = 1) -> Scenario:
    """One scenario line (tab separated; runs of spaces are tolerated)."""
    fields = [f.strip() for f in line.strip().split("\t")] if "\t" in line else line.split()
    fields = [f for f in fields if f]
    if len(fields) != 9:
        raise InvalidMap(
            f"{source} line {number}: {len(fields)} fields, expected 9 "
            "(bucket map width height start_x start_y goal_x goal_y optimal)"
        )
    try:
        bucket, width, height, sx, sy, gx, gy = (int(fields[i]) for i in (0, 2, 3, 4, 5, 6, 7))
        optimal = float(fields[8])
    except ValueError:
        raise InvalidMap(
            f"{source} line {number}: bucket, sizes and coordinates must be integers and the optimum a number, "
            f"got {' '.join(fields)!r}"
        ) from None
    where = f"{source} line {number}"
    if width <= 0 or height <= 0:
        raise InvalidMap(f"{where}: map size {width}x{height} must be positive (width then height)")
    for what, x, y in (("start", sx, sy), ("goal", gx, gy)):
        if not (0 <= x < width and 0 <= y < height):
            raise InvalidMap(
                f"{where}: {what} x={x}, y={y} lies outside the {width}x{height} map "
                f"(x is the column 0-{width - 1}, y the row 0-{height - 1})"
            )
    if not (math.isfinite(optimal) and optimal >= 0):
        raise InvalidMap(f"{where}: the optimum must be a finite length >= 0, got {fields[8]!r}")
    return Scenario(bucket, fields[1], width, height, (sy, sx), (gy, gx), optimal, _decimals(fields[8]))


def read_scen(path: str | Path) -> list[Scenario]:
    """All scenarios of a ``.scen`` file, in file order."""
    path = Path(path)
    scenarios = []
    for number, line in enumerate(read_text(path, "a MovingAI .scen file", LOAD_EXPANSION).splitlines(), start=1):
        if not line.strip():
            continue
        if not scenarios and line.split()[0].lower() == "version":
            continue
        scenarios.append(parse_scen_line(line, str(path), number))
    return scenarios


def scen_map_path(scen_path: str | Path, scenario: Scenario) -> Path:
    """The map a scenario names, looked up beside the scenario file.

    MovingAI keeps a ``.scen`` in the same folder as its map, but the map column may
    carry the folder the benchmark was built in (``maps/dao/den009d.map``), so the
    basename is tried as well.
    """
    folder = Path(scen_path).resolve().parent
    candidates = [folder / scenario.map_name, folder / Path(scenario.map_name).name]
    for candidate in candidates:
        status = file_status(candidate)  # a name too long is an InvalidMap, not an OSError
        if status is not None and candidate.is_file():
            return candidate
    tried = ", ".join(dict.fromkeys(str(c) for c in candidates))
    raise MapNotFound(f"map {scenario.map_name!r} of {scen_path} not found (tried {tried}); put the .map beside the .scen")
