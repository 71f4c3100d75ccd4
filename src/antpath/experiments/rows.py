"""Helpers for campaign CSV rows, shared by every campaign kind (reproduce, bench, sweep, tune).

A row is a ``{column: text}`` mapping as :func:`antpath.experiments.campaign.read_rows`
returns it; numbers are parsed here, once, the same way for every report.

Examples
--------
>>> from antpath.experiments.rows import map_label, floats, group
>>> map_label("demo20"), map_label("../shared/benchmarks/movingai/dao/arena.map")
('demo20', 'dao/arena')
>>> rows = [{"a": "x", "v": "1.5"}, {"a": "y", "v": ""}, {"a": "x", "v": "2"}]
>>> floats(rows, "v"), list(group(rows, "a"))
([1.5, 2.0], [('x',), ('y',)])
"""

from __future__ import annotations

import math
import statistics
from collections.abc import Callable, Hashable, Mapping, Sequence
from pathlib import Path

Rows = Sequence[Mapping[str, str]]


def map_label(map_ref: str) -> str:
    """A map's name in reports: a bundled name as is, a file as ``folder/stem``.

    The folder is kept because it tells MovingAI maps apart (``dao/arena``, ``mapf/empty-8-8``)
    and says where a classic grid came from (``classic/yonlux_30x30``).
    """
    ref = str(map_ref)
    if "/" not in ref and "\\" not in ref and "." not in ref:
        return ref  # a bundled map name
    path = Path(ref)
    return f"{path.parent.name}/{path.stem}" if path.parent.name else path.stem


def file_label(map_ref: str) -> str:
    """:func:`map_label` fit for a file name (``classic_yonlux_30x30``)."""
    return map_label(map_ref).replace("/", "_")


def floats(rows: Rows, column: str) -> list[float]:
    """The column's numbers, rows where it is empty or missing left out."""
    return [float(r[column]) for r in rows if r.get(column) not in (None, "")]


def median(values: Sequence[float]) -> float:
    """The median, or nan for no values."""
    return statistics.median(values) if values else math.nan


def group(rows: Rows, *columns: str, key: Callable[[Mapping[str, str]], Hashable] | None = None) -> dict:
    """Rows by the values of ``columns`` (or by ``key(row)``), in first-seen order."""
    out: dict = {}
    for row in rows:
        k = key(row) if key is not None else tuple(row[c] for c in columns)
        out.setdefault(k, []).append(row)
    return out
