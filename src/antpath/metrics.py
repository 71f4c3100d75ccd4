"""Path metrics and the path validator.

Every path a planner returns is checked here: connected by single moves, on free cells,
no corner cut (unless allowed), right endpoints, and its length as claimed.

Examples
--------
>>> import numpy as np
>>> from antpath.grid import GridMap
>>> from antpath.metrics import path_length, count_turns, validate_path
>>> g = GridMap(np.zeros((3, 3), dtype=bool))
>>> p = [(0, 0), (1, 1), (1, 2), (2, 2)]
>>> round(path_length(p), 4), count_turns(p)
(3.4142, 2)
>>> validate_path(g, p, (0, 0), (2, 2)) is None
True
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from .errors import InvalidParameter
from .grid import SQRT2, Cell, GridMap, move_between


def _moves(path: Sequence[Cell]) -> list[int]:
    return [move_between(tuple(a), tuple(b)) for a, b in zip(path[:-1], path[1:])]


def octile(a: Cell, b: Cell) -> float:
    """Octile distance: the exact length on an empty 8-connected grid.

    >>> round(octile((0, 0), (2, 3)), 4)   # two diagonals and one straight step
    3.8284
    """
    dr, dc = abs(a[0] - b[0]), abs(a[1] - b[1])
    return (SQRT2 - 1.0) * min(dr, dc) + max(dr, dc)


def path_length(path: Sequence[Cell]) -> float:
    """Length in cells: 1 per straight step, sqrt(2) per diagonal step.

    Summed as (straight count) + (diagonal count) * sqrt(2), so equal paths give
    bit-equal lengths whatever their order of moves.
    """
    straight = diagonal = 0
    for a, b in zip(path[:-1], path[1:]):
        dr, dc = abs(b[0] - a[0]), abs(b[1] - a[1])
        if dr + dc == 1:
            straight += 1
        elif dr == 1 and dc == 1:
            diagonal += 1
        else:
            raise InvalidParameter(f"cells {tuple(a)} and {tuple(b)} are not neighbours")
    return straight + diagonal * math.sqrt(2.0)


def count_turns(path: Sequence[Cell]) -> int:
    """Inflection points: interior cells where the move direction changes."""
    moves = _moves(path)
    return sum(1 for m1, m2 in zip(moves[:-1], moves[1:]) if m1 != m2)


def turning_angle(path: Sequence[Cell]) -> float:
    """Total turning angle in degrees (each turn counts 45, 90, 135 or 180)."""
    moves = _moves(path)
    total = 0
    for m1, m2 in zip(moves[:-1], moves[1:]):
        k = abs(m1 - m2)
        total += 45 * min(k, 8 - k)
    return float(total)


def min_clearance(grid: GridMap, path: Sequence[Cell]) -> float:
    """Smallest distance in metres from a path cell's centre to a blocked cell's centre."""
    if not path:
        return math.nan
    clearance = grid.clearance()
    rows = np.array([c[0] for c in path])
    cols = np.array([c[1] for c in path])
    return float(clearance[rows, cols].min())


def validate_path(
    grid: GridMap,
    path: Sequence[Cell],
    start: Cell,
    goal: Cell,
    *,
    corner_cutting: bool = False,
    connectivity: int = 8,
    claimed_length: float | None = None,
) -> str | None:
    """Return ``None`` for a valid path, else a sentence naming the first violation."""
    if len(path) == 0:
        return "the path is empty"
    if tuple(path[0]) != tuple(start):
        return f"the path starts at {tuple(path[0])}, not at the start {tuple(start)}"
    if tuple(path[-1]) != tuple(goal):
        return f"the path ends at {tuple(path[-1])}, not at the goal {tuple(goal)}"
    for i, cell in enumerate(path):
        if not grid.contains(tuple(cell)):
            return f"step {i}: cell {tuple(cell)} is outside the map"
        if grid.blocked[cell[0], cell[1]]:
            return f"step {i}: cell {tuple(cell)} is blocked"
    for i, (a, b) in enumerate(zip(path[:-1], path[1:])):
        d = move_between(tuple(a), tuple(b))
        if d < 0:
            return f"step {i + 1}: jump from {tuple(a)} to {tuple(b)}"
        if d % 2 == 1:
            if connectivity == 4:
                return f"step {i + 1}: diagonal move from {tuple(a)} to {tuple(b)} under 4-connectivity"
            if not corner_cutting and (grid.blocked[a[0], b[1]] or grid.blocked[b[0], a[1]]):
                return f"step {i + 1}: the diagonal from {tuple(a)} to {tuple(b)} cuts a blocked corner"
    if claimed_length is not None and abs(path_length(path) - claimed_length) > 1e-9 * max(1.0, claimed_length):
        return f"claimed length {claimed_length} but the path measures {path_length(path)}"
    return None
