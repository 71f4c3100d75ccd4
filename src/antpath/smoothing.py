"""Any-angle point-to-point paths: a grid path shortened by line of sight (``plan(smooth=True)``).

A path of 8-connected moves between cell centres zig-zags wherever the straight line is
not a move direction. String pulling keeps, from each kept vertex, the farthest later vertex
of the path that it *sees*: every cell the straight segment between the two centres passes
through is free (the exact supercover of the segment, Dedu's Bresenham-based walk). Where the
segment runs exactly through a grid corner, both cells beside the corner must be free, as
for a diagonal move without corner cutting (``corner_cutting=True`` lets it pass).

The smoothed path (each kept vertex jumps to the farthest later vertex it sees, looking on
until ``MISSES`` vertices in a row are hidden) is never longer than the grid path (each jump replaces a walk between the
same two points by the straight line) and turns less, and it stays on free cells.

Examples
--------
>>> import numpy as np
>>> from antpath.smoothing import smooth_path, polyline_length
>>> free = np.zeros((5, 9), bool)
>>> path = [(0, 0), (1, 1), (1, 2), (1, 3), (1, 4), (2, 5), (2, 6), (2, 7), (2, 8)]
>>> smooth_path(free, path)
[(0, 0), (2, 8)]
>>> round(polyline_length(smooth_path(free, path)), 4)
8.2462
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numba import njit

from .grid import Cell

#: the farthest visible vertex is looked for until this many vertices in a row are hidden
MISSES = 32


@njit(cache=True)
def _sees(blocked, r0, c0, r1, c1, corner_cutting):  # pragma: no cover - compiled
    """True when every cell the segment between the two centres passes through is free."""
    h, w = blocked.shape
    dr, dc = r1 - r0, c1 - c0
    sr = 1 if dr >= 0 else -1
    sc = 1 if dc >= 0 else -1
    dr, dc = abs(dr), abs(dc)
    r, c = r0, c0
    if blocked[r, c]:
        return False
    if dc >= dr:
        err = prev = dc
        for _ in range(dc):
            c += sc
            err += 2 * dr
            if err > 2 * dc:
                r += sr
                err -= 2 * dc
                if err + prev < 2 * dc:
                    if blocked[r - sr, c]:
                        return False
                elif err + prev > 2 * dc:
                    if blocked[r, c - sc]:
                        return False
                elif not corner_cutting and (blocked[r - sr, c] or blocked[r, c - sc]):
                    return False
            if r < 0 or c < 0 or r >= h or c >= w or blocked[r, c]:
                return False
            prev = err
    else:
        err = prev = dr
        for _ in range(dr):
            r += sr
            err += 2 * dc
            if err > 2 * dr:
                c += sc
                err -= 2 * dr
                if err + prev < 2 * dr:
                    if blocked[r, c - sc]:
                        return False
                elif err + prev > 2 * dr:
                    if blocked[r - sr, c]:
                        return False
                elif not corner_cutting and (blocked[r - sr, c] or blocked[r, c - sc]):
                    return False
            if r < 0 or c < 0 or r >= h or c >= w or blocked[r, c]:
                return False
            prev = err
    return True


def line_of_sight(blocked: np.ndarray, a: Cell, b: Cell, corner_cutting: bool = False) -> bool:
    """Whether the straight segment between the centres of ``a`` and ``b`` crosses only free cells.

    Examples
    --------
    >>> import numpy as np
    >>> wall = np.zeros((3, 3), bool); wall[1, 1] = True
    >>> line_of_sight(wall, (0, 0), (2, 2)), line_of_sight(wall, (0, 0), (0, 2))
    (False, True)
    >>> corner = np.zeros((2, 2), bool); corner[0, 1] = True
    >>> line_of_sight(corner, (0, 0), (1, 1)), line_of_sight(corner, (0, 0), (1, 1), corner_cutting=True)
    (False, True)
    """
    return bool(_sees(np.ascontiguousarray(blocked, np.bool_), int(a[0]), int(a[1]), int(b[0]), int(b[1]),
                      bool(corner_cutting)))


def smooth_path(blocked: np.ndarray, path: Sequence[Cell], corner_cutting: bool = False) -> list[Cell]:
    """``path`` string-pulled by line of sight (see the module docstring); its ends are kept.

    Raises
    ------
    IndexError
        When a cell of the path lies outside ``blocked``.
    """
    pts = [(int(r), int(c)) for r, c in path]
    if len(pts) < 3:
        return pts
    grid = np.ascontiguousarray(blocked, np.bool_)
    out, i = [pts[0]], 0
    while i < len(pts) - 1:
        best, misses = i + 1, 0
        for j in range(i + 2, len(pts)):
            if _sees(grid, pts[i][0], pts[i][1], pts[j][0], pts[j][1], corner_cutting):
                best, misses = j, 0
            else:
                misses += 1
                if misses > MISSES:  # a wall in between: later points will not come into view soon
                    break
        out.append(pts[best])
        i = best
    return out


def polyline_length(path: Sequence[Cell]) -> float:
    """Euclidean length of the polyline through the cell centres, in cells.

    >>> polyline_length([(0, 0), (3, 4)])
    5.0
    """
    return float(sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(path[:-1], path[1:])))


def polyline_turns(path: Sequence[Cell]) -> int:
    """Vertices where the heading changes.

    >>> polyline_turns([(0, 0), (0, 2), (2, 4), (4, 6)])
    1
    """
    turns = 0
    for a, b, c in zip(path[:-2], path[1:-1], path[2:]):
        h0 = math.atan2(b[0] - a[0], b[1] - a[1])
        h1 = math.atan2(c[0] - b[0], c[1] - b[1])
        if abs((h1 - h0 + math.pi) % (2 * math.pi) - math.pi) > 1e-9:
            turns += 1
    return turns
