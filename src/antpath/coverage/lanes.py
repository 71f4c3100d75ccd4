"""Lanes: each boustrophedon cell swept in straight passes, and its sweep variants.

Work happens in the *lane frame* of a room (see :mod:`.decomposition`): lanes are columns.

Spacing. On the raster a tool of width ``w`` centred on a lane of cell centres sweeps
``2 floor(w / 2) + 1`` cell rows (every centre within ``w / 2``). Lanes are spaced by that
swath less ``lane_overlap`` (default 10 %), rounded down to whole cells, at least 1: for
``r = 3`` cells (0.15 m at 0.05 m) and ``w = 2 r`` the swath is 7 cells and lanes are
6 cells apart, for ``r = 6`` 13 and 11.

Placement. A lane runs over a whole column of its cell (top to bottom), so the walls at its
ends are reached. The first lane lies on the cell's first column when a wall (anything not
reachable) borders that side, so the strip of sweepable cells beside the wall is within
``r``; when the side is shared with reachable cells (another cell) it lies ``floor(r)``
inside. The last lane likewise; lanes in between are spread evenly, no farther apart than
the spacing.

Walls across the lanes. Two consecutive lanes are joined along the boundary on the side
where the first ends, following the boundary cell of every column between them, so notches
and the strip beside that wall are cleaned. The other side of that gap is walked by short
*hooks*: out along the boundary to the middle of the gap and back, at the lane ends that
border it (and out to the cell's edge beyond the first and last lanes), only where a
non-reachable cell borders the boundary there.

Variants. A cell is swept in 4 ways: entering at its first or last lane x going down or up
along it. The entry is the first lane's start, the exit the last lane's end.

Examples
--------
>>> import numpy as np
>>> from antpath.coverage.lanes import lane_spacing
>>> lane_spacing(3.0, 6.0, 0.1), lane_spacing(6.0, 12.0, 0.1), lane_spacing(1.0, 2.0, 0.1)
(6, 11, 2)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InvalidParameter
from .decomposition import BCell


@dataclass(frozen=True, eq=False)
class CellLanes:
    """A cell and the columns of its lanes (lane frame), plus what its hooks need."""

    cell: BCell
    columns: tuple[int, ...]
    reach: np.ndarray  # reachable cells in the lane frame (the whole crop)
    sweepable: np.ndarray | None = None  # sweepable cells in the lane frame (trims the hooks)
    radius: float = 0.0

    @property
    def n_lanes(self) -> int:
        return len(self.columns)

    def lane_cells(self) -> int:
        return int(sum(self.cell.bottom(c) - self.cell.top(c) + 1 for c in self.columns))


@dataclass(frozen=True)
class Variant:
    """One way of sweeping a cell: from its last lane when ``reverse``, first going down when ``down``."""

    reverse: bool
    down: bool


VARIANTS = (Variant(False, True), Variant(False, False), Variant(True, True), Variant(True, False))


def lane_spacing(radius: float, tool_width: float, lane_overlap: float = 0.1) -> int:
    """Lane spacing in whole cells for a tool of ``tool_width`` cells (see the module docstring).

    Raises
    ------
    InvalidParameter
        When ``lane_overlap`` is outside [0, 1).

    Examples
    --------
    >>> lane_spacing(3.0, 6.0, 0.0)
    7
    """
    if not (isinstance(lane_overlap, (int, float)) and 0 <= lane_overlap < 1):
        raise InvalidParameter(f"lane_overlap must be a fraction in [0, 1), got {lane_overlap!r}")
    swath = 2 * math.floor(tool_width / 2 + 1e-9) + 1
    return max(1, math.floor(swath * (1 - lane_overlap) + 1e-9))


def place_lanes(cell: BCell, reach: np.ndarray, radius: float, spacing: int,
                sweepable: np.ndarray | None = None) -> CellLanes:
    """The lane columns of one cell (see the module docstring).

    Raises
    ------
    InvalidParameter
        Never for a cell of a decomposition of ``reach``.

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.coverage.decomposition import boustrophedon
    >>> room = np.zeros((6, 16), bool); room[1:5, 1:15] = True
    >>> cell = boustrophedon(room).cells[0]
    >>> place_lanes(cell, room, 3.0, 6).columns
    (1, 5, 10, 14)
    """
    inset = math.floor(radius + 1e-9)
    left_shared = _shared(cell, reach, cell.c0, cell.c0 - 1)
    right_shared = _shared(cell, reach, cell.c1, cell.c1 + 1)
    first = cell.c0 + (inset if left_shared else 0)
    last = cell.c1 - (inset if right_shared else 0)
    if first > last:
        if not left_shared:
            cols = [cell.c0]
        elif not right_shared:
            cols = [cell.c1]
        else:
            cols = [(cell.c0 + cell.c1) // 2]
    else:
        n = math.ceil((last - first) / spacing) + 1
        cols = sorted({int(round(x)) for x in np.linspace(first, last, n)})
    return CellLanes(cell, tuple(cols), reach, sweepable, float(radius))


def _shared(cell: BCell, reach: np.ndarray, col: int, beside: int) -> bool:
    """True when every cell beside column ``col`` of the cell (in column ``beside``) is reachable."""
    if beside < 0 or beside >= reach.shape[1]:
        return False
    return bool(reach[cell.top(col):cell.bottom(col) + 1, beside].all())


def entry_exit(lanes: CellLanes, variant: Variant) -> tuple[tuple[int, int], tuple[int, int]]:
    """Entry and exit cells (lane frame) of a variant, without building its path.

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.coverage.decomposition import boustrophedon
    >>> room = np.ones((4, 3), bool)
    >>> lanes = place_lanes(boustrophedon(room).cells[0], room, 1.0, 2)
    >>> entry_exit(lanes, VARIANTS[0])
    ((0, 0), (0, 2))
    """
    cols = lanes.columns[::-1] if variant.reverse else lanes.columns
    cell = lanes.cell
    first_down = variant.down
    last_down = first_down if len(cols) % 2 == 1 else not first_down
    entry = (cell.top(cols[0]) if first_down else cell.bottom(cols[0]), cols[0])
    exit_ = (cell.bottom(cols[-1]) if last_down else cell.top(cols[-1]), cols[-1])
    return entry, exit_


def sweep_path(lanes: CellLanes, variant: Variant) -> tuple[np.ndarray, list[tuple[str, int, int]]]:
    """The variant's path inside its cell (lane frame, 4-connected) and its pieces.

    Returns ``(points, pieces)``: points (m, 2) from entry to exit, and ``(kind, start, end)``
    index ranges, kind ``"lane"`` for a straight pass or ``"transit"`` for a join or hook.

    Raises
    ------
    InvalidParameter
        Never for the lanes of a decomposition.

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.coverage.decomposition import boustrophedon
    >>> room = np.ones((3, 3), bool)
    >>> lanes = place_lanes(boustrophedon(room).cells[0], room, 1.0, 2)
    >>> points, pieces = sweep_path(lanes, VARIANTS[0])
    >>> points.tolist()   # hooks along the top wall, lane, join, lane, hook
    [[0, 0], [0, 1], [0, 0], [1, 0], [2, 0], [2, 1], [2, 2], [1, 2], [0, 2]]
    >>> pieces
    [('transit', 0, 2), ('lane', 2, 4), ('transit', 4, 6), ('lane', 6, 8)]
    """
    cell = lanes.cell
    cols = lanes.columns[::-1] if variant.reverse else lanes.columns
    step = -1 if variant.reverse else 1
    edge_before = cell.c1 if variant.reverse else cell.c0
    edge_after = cell.c0 if variant.reverse else cell.c1
    parts: list[tuple[str, np.ndarray]] = []
    down = variant.down
    n = len(cols)
    for i, col in enumerate(cols):
        prev_mid = edge_before if i == 0 else _mid(cols[i - 1], col, step, toward_prev=True)
        next_mid = edge_after if i == n - 1 else _mid(col, cols[i + 1], step, toward_prev=False)
        start_side, end_side = ("top", "bottom") if down else ("bottom", "top")
        if i == 0:
            _hook(parts, lanes, start_side, col, prev_mid)
        _hook(parts, lanes, start_side, col, next_mid)
        a, b = (cell.top(col), cell.bottom(col)) if down else (cell.bottom(col), cell.top(col))
        rows = np.arange(a, b + (1 if b >= a else -1), 1 if b >= a else -1)
        parts.append(("lane", np.column_stack([rows, np.full(len(rows), col)])))
        _hook(parts, lanes, end_side, col, prev_mid)
        if i == n - 1:
            _hook(parts, lanes, end_side, col, next_mid)
        else:
            parts.append(("transit", boundary_walk(cell, end_side, col, cols[i + 1])))
        down = not down
    return _join(parts)


def _mid(a: int, b: int, step: int, toward_prev: bool) -> int:
    """How far a lane's hook goes into the gap between lanes ``a`` and ``b``: the lane on the
    low side walks up to the middle column, the lane on the high side down to the column after
    it, so the two hooks share no column."""
    lo, hi = sorted((a, b))
    mid = (lo + hi) // 2
    at_low = (step == 1) != toward_prev
    return mid if at_low else min(mid + 1, hi)


def _hook(parts: list, lanes: CellLanes, side: str, col: int, to_col: int) -> None:
    """Out along the boundary from ``col`` to ``to_col`` and back, when a wall borders it there."""
    if to_col == col:
        return
    cell = lanes.cell
    lo, hi = sorted((col, to_col))
    cols = np.arange(lo, hi + 1)
    rows = (cell.lo if side == "top" else cell.hi)[cols - cell.c0]
    beyond = rows - 1 if side == "top" else rows + 1
    inside = (beyond >= 0) & (beyond < lanes.reach.shape[0])
    walled = ~inside | ~lanes.reach[np.clip(beyond, 0, lanes.reach.shape[0] - 1), cols]
    if not walled.any():
        return
    out = boundary_walk(cell, side, col, to_col)
    out = out[:_hook_reach(lanes, side, out, cols, rows) + 1]
    if len(out) > 1:
        parts.append(("transit", np.concatenate([out, out[-2::-1]])))


def _hook_reach(lanes: CellLanes, side: str, walk: np.ndarray, cols: np.ndarray, rows: np.ndarray) -> int:
    """How far along ``walk`` the hook must go so every sweepable cell beyond the boundary in
    its columns lies within r of it (the cells its lane end already reaches need nothing)."""
    if lanes.sweepable is None:
        return len(walk) - 1
    depth = math.floor(lanes.radius + 1e-9)
    sign = -1 if side == "top" else 1
    j = np.arange(1, depth + 1)
    qr = (rows[:, None] + sign * j[None, :]).ravel()
    qc = np.repeat(cols, depth)
    h, w = lanes.sweepable.shape
    ok = (qr >= 0) & (qr < h)
    qr, qc = qr[ok], qc[ok]
    keep = lanes.sweepable[qr, qc] & ~lanes.reach[qr, qc]
    if not keep.any():
        return 0
    q = np.column_stack([qr[keep], qc[keep]])
    d2 = ((q[:, None, :] - walk[None, :, :]) ** 2).sum(-1)
    near = d2 <= lanes.radius ** 2 + 1e-9
    # first walk point reaching each strip cell (the last one when none does)
    first = np.where(near.any(1), near.argmax(1), len(walk) - 1)
    return int(first.max())


def boundary_walk(cell: BCell, side: str, from_col: int, to_col: int) -> np.ndarray:
    """A 4-connected walk inside ``cell`` through the top (or bottom) cell of every column between.

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.coverage.decomposition import BCell
    >>> cell = BCell(1, 0, 2, np.array([0, 1, 0]), np.array([3, 3, 3]))
    >>> boundary_walk(cell, "top", 0, 2).tolist()
    [[0, 0], [1, 0], [1, 1], [1, 2], [0, 2]]
    """
    bound = cell.lo if side == "top" else cell.hi
    step = 1 if to_col >= from_col else -1
    row = int(bound[from_col - cell.c0])
    out = [(row, from_col)]
    for c in range(from_col, to_col, step):
        k, k2 = c - cell.c0, c + step - cell.c0
        low = max(int(cell.lo[k]), int(cell.lo[k2]))
        high = min(int(cell.hi[k]), int(cell.hi[k2]))
        target = int(bound[k2])
        cross = min(max(target, low), high)
        out.extend((r, c) for r in _between(row, cross))
        out.append((cross, c + step))
        out.extend((r, c + step) for r in _between(cross, target))
        row = target
    return np.array(out, dtype=np.int64).reshape(-1, 2)


def _between(a: int, b: int) -> range:
    """Rows after ``a`` up to and including ``b``."""
    return range(a + 1, b + 1) if b > a else range(a - 1, b - 1, -1)


def _join(parts: list[tuple[str, np.ndarray]]) -> tuple[np.ndarray, list[tuple[str, int, int]]]:
    points: list[np.ndarray] = []
    pieces: list[tuple[str, int, int]] = []
    n = 0
    for kind, pts in parts:
        if n and len(pts) and (pts[0] == points[-1][-1]).all():
            pts = pts[1:]  # the joint is shared with the part before
        if not len(pts):
            continue
        start = n - 1 if n else 0
        points.append(pts)
        n += len(pts)
        if pieces and pieces[-1][0] == kind:
            pieces[-1] = (kind, pieces[-1][1], n - 1)
        else:
            pieces.append((kind, start, n - 1))
    return np.concatenate(points), pieces
