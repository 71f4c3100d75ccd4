"""Lanes: straight passes over what the wall passes left unswept, a tool width apart.

Work happens in the *lane frame* of a room (see :mod:`.decomposition`): lanes are columns.

Spacing. Lanes are ``tool width - lane overlap`` apart (:func:`lane_spacing`), in whole
cells: 6 cells for a 0.3 m tool at 0.05 m with the default overlap 0. On the raster a lane
of cell centres reaches every centre within r, ``2 floor(r) + 1`` columns, one more than a
tool width: neighbouring lanes already share that one column (half a cell each side), which
is the margin for the robot's localisation error; a larger ``lane_overlap_m`` buys more.

Placement, by what is still unswept. The cells the wall passes did not sweep (``unswept``)
are each assigned to one decomposition cell; in each cell, lanes are laid greedily across
its columns: the first column holding an unswept cell not yet within reach of a lane gets a
lane ``h = spacing - floor(r) - 1`` columns beyond it (so consecutive lanes are ``spacing``
apart where the unswept floor is continuous), clipped to the cell; where the cell widens past an obstacle and a
lane clipped to its own column's interval cannot reach the cells beside it, a short lane on
the column holding most of them takes them (``MIN_LEFT`` = 16 cells or more in it: fewer are
left to the mop-up, a short lane costs a reversal). Each lane runs only over
the rows of the unswept cells it is the first to reach (its ends trimmed to them), never
wall to wall, so lanes stop where the wall pass took over. No hooks, no joins along walls.

Connectors. Consecutive lanes of a cell are joined end to end by the two-leg octile path
(diagonal then straight, or straight then diagonal) when it stays on the room's reachable
cells, else by an exact shortest path on them.

Variants. A cell is swept in 4 ways: entering at its first or last lane x going down or up
along it. The entry is the first lane's start, the exit the last lane's end.

Examples
--------
>>> import numpy as np
>>> from antpath.coverage.lanes import lane_spacing
>>> lane_spacing(6.0, 0.0), lane_spacing(12.0, 1.0), lane_spacing(2.0, 0.0)
(6, 11, 2)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InvalidParameter
from .decomposition import BCell
from .transit import MaskGraph, _legs_free, write_legs


@dataclass(frozen=True)
class Lane:
    """One straight pass in the lane frame: column ``col``, rows ``top..bottom``."""

    col: int
    top: int
    bottom: int

    @property
    def cells(self) -> int:
        return self.bottom - self.top + 1


#: cells beside a lane's clipped end (in one column) that get a short lane of their own
MIN_LEFT = 16


@dataclass(frozen=True)
class Variant:
    """One way of sweeping a cell: from its last lane when ``reverse``, first going down when ``down``."""

    reverse: bool
    down: bool


VARIANTS = (Variant(False, True), Variant(False, False), Variant(True, True), Variant(True, False))


def lane_spacing(tool_width: float, lane_overlap: float = 0.0) -> int:
    """Lane spacing in whole cells: ``floor(tool_width - lane_overlap)``, at least 1 (both in cells).

    Raises
    ------
    InvalidParameter
        When the overlap is negative, not finite, or not less than the tool width.

    Examples
    --------
    >>> lane_spacing(6.0, 0.5)
    5
    """
    ok = isinstance(lane_overlap, (int, float)) and not isinstance(lane_overlap, bool) and math.isfinite(lane_overlap)
    if not ok or lane_overlap < 0 or (tool_width > 0 and lane_overlap >= tool_width):
        raise InvalidParameter(f"lane overlap must be at least 0 and less than the tool width ({tool_width:g} cells), "
                               f"got {lane_overlap!r}")
    return max(1, math.floor(tool_width - lane_overlap + 1e-9))


def place_lanes(cell: BCell, unswept: np.ndarray, radius: float, spacing: int) -> list[Lane]:
    """The lanes of one cell over its unswept cells (lane frame; see the module docstring).

    ``unswept`` holds only the unswept cells assigned to this cell.

    Raises
    ------
    InvalidParameter
        Never for a cell of a decomposition.

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.coverage.decomposition import boustrophedon
    >>> room = np.zeros((6, 16), bool); room[1:5, 1:15] = True
    >>> cell = boustrophedon(room).cells[0]
    >>> [(lane.col, lane.top, lane.bottom) for lane in place_lanes(cell, room, 1.0, 2)]
    [(1, 1, 4), (3, 1, 4), (5, 1, 4), (7, 1, 4), (9, 1, 4), (11, 1, 4), (13, 1, 4)]
    """
    reach = math.floor(radius + 1e-9)
    ahead = max(0, min(reach, spacing - reach - 1))
    left = unswept[:, cell.c0:cell.c1 + 1].copy()  # unswept cells no lane reaches yet
    n = cell.c1 - cell.c0 + 1
    has = left.any(axis=0)
    lanes: list[Lane] = []
    x = 0
    while True:
        cols = np.flatnonzero(has[x:])
        if not len(cols):
            break
        first = x + int(cols[0])
        k = min(first + ahead, n - 1)
        last = min(k + reach, n - 1)
        lanes.append(_lane(cell, left, k, first, last))
        x = last + 1
    for lane in lanes:
        _reached(left, lane, cell.c0, radius)
    # where the cell widens past an obstacle, a lane clipped to its own column's interval does
    # not reach the cells beside it: a short lane on the column holding most of them does
    for _ in range(n):
        counts = left.sum(axis=0)
        if counts.max(initial=0) < MIN_LEFT:
            break
        k = int(np.argmax(counts))
        lane = _lane(cell, left, k, k, k)
        before = int(left.sum())
        _reached(left, lane, cell.c0, radius)
        if int(left.sum()) == before:
            left[:, k] = False  # outside every interval of the cell: left to the mop-up
            continue
        lanes.append(lane)
    return sorted(lanes, key=lambda lane: lane.col)


def _lane(cell: BCell, left: np.ndarray, k: int, first: int, last: int) -> Lane:
    """The lane on cell column ``k`` over the rows of the cells left in columns first..last, within the cell."""
    rows = np.flatnonzero(left[:, first:last + 1].any(axis=1))
    col = cell.c0 + k
    lo, hi = cell.top(col), cell.bottom(col)
    return Lane(col, min(max(int(rows[0]), lo), hi), max(min(int(rows[-1]), hi), lo))


def _reached(left: np.ndarray, lane: Lane, c0: int, radius: float) -> None:
    """Clear the cells within ``radius`` of the lane (its centres, top to bottom) from ``left``."""
    reach = math.floor(radius + 1e-9)
    for dc in range(-reach, reach + 1):
        j = lane.col - c0 + dc
        if not 0 <= j < left.shape[1]:
            continue
        dr = math.floor(math.sqrt(max(0.0, radius * radius - dc * dc)) + 1e-9)
        left[max(0, lane.top - dr):lane.bottom + dr + 1, j] = False


class Connector:
    """Joins lane ends on a room's reachable cells (lane frame): two legs when free, else exact."""

    def __init__(self, frame: np.ndarray) -> None:
        self.frame = np.ascontiguousarray(frame, np.bool_)
        self._graph: MaskGraph | None = None

    def join(self, a: tuple[int, int], b: tuple[int, int]) -> np.ndarray:
        """Cells from ``a`` to ``b`` (both included)."""
        for diagonal_first in (True, False):
            if _legs_free(self.frame, a[0], a[1], b[0], b[1], diagonal_first):
                return two_legs(a, b, diagonal_first)
        if self._graph is None:
            self._graph = MaskGraph(self.frame)
        return self._graph.path(a, b)


def two_legs(a: tuple[int, int], b: tuple[int, int], diagonal_first: bool) -> np.ndarray:
    """The octile two-leg path from ``a`` to ``b`` (no check).

    Examples
    --------
    >>> two_legs((0, 0), (3, 1), True).tolist()
    [[0, 0], [1, 1], [2, 1], [3, 1]]
    """
    out = np.empty((max(abs(b[0] - a[0]), abs(b[1] - a[1])) + 1, 2), np.int64)
    write_legs(int(a[0]), int(a[1]), int(b[0]), int(b[1]), diagonal_first, out)
    return out


def sweep_path(lanes: list[Lane], variant: Variant, connector: Connector) -> tuple[np.ndarray, list]:
    """Lane-frame cells of one cell swept one way, and its pieces ``(kind, start, end)``.

    Raises
    ------
    NoPath
        Never for lanes of one cell (its cells are connected).

    Examples
    --------
    >>> import numpy as np
    >>> pts, pieces = sweep_path([Lane(0, 0, 2), Lane(2, 0, 2)], VARIANTS[0], Connector(np.ones((3, 3), bool)))
    >>> pts.tolist(), pieces
    ([[0, 0], [1, 0], [2, 0], [2, 1], [2, 2], [1, 2], [0, 2]], [('lane', 0, 2), ('transit', 2, 4), ('lane', 4, 6)])
    """
    order = lanes[::-1] if variant.reverse else lanes
    parts: list[tuple[str, np.ndarray]] = []
    down = variant.down
    for i, lane in enumerate(order):
        rows = np.arange(lane.top, lane.bottom + 1)
        if not down:
            rows = rows[::-1]
        pts = np.column_stack([rows, np.full(len(rows), lane.col)])
        if i:
            prev = parts[-1][1][-1]
            parts.append(("transit", connector.join((int(prev[0]), int(prev[1])), (int(pts[0, 0]), int(pts[0, 1])))))
        parts.append(("lane", pts))
        down = not down
    return join_parts(parts)


def join_parts(parts: list[tuple[str, np.ndarray]]) -> tuple[np.ndarray, list[tuple[str, int, int]]]:
    """Concatenate pieces that share their joint points; pieces as index ranges.

    Examples
    --------
    >>> import numpy as np
    >>> join_parts([("lane", np.array([[0, 0], [0, 1]])), ("transit", np.array([[0, 1], [1, 1]]))])[1]
    [('lane', 0, 1), ('transit', 1, 2)]
    """
    out, pieces, n = [], [], 0
    for kind, pts in parts:
        pts = np.asarray(pts, np.int64).reshape(-1, 2)
        if out and len(pts) and (pts[0] == out[-1][-1]).all():
            pts = pts[1:]
            start = n - 1
        else:
            start = n
        if not len(pts):
            continue
        out.append(pts)
        n += len(pts)
        if n - 1 > start or not pieces:
            pieces.append((kind, start, n - 1))
    return np.concatenate(out), pieces
