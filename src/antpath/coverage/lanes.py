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
non-reachable cell borders the boundary there, and only as far as they pay. The hook next
to a lane leaves or joins it on a diagonal where the cell allows and no strip cell beside
the skipped lane end is lost: a half turn instead of two right angles and a reversal.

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
    hooks: bool = True  # False: no hooks (faster to drive, the strips across the lanes half missed)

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


#: a hook goes out only as far as each step brings this many strip cells within reach (on
#: average, counted from the lane end)
HOOK_GAIN = 1.0

#: a wall facing a cell mid-column gets its own lane when it is this many swaths long
FACE_TOOL_WIDTHS = 2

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
                sweepable: np.ndarray | None = None, hooks: bool = True) -> CellLanes:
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
            first = last = cell.c0
        elif not right_shared:
            first = last = cell.c1
        else:
            first = last = (cell.c0 + cell.c1) // 2
    fixed = sorted({first, last, *(c for c in _faces(cell, reach, sweepable, inset) if first < c < last)})
    cols: set[int] = set()
    for a, b in zip(fixed, fixed[1:] + fixed[-1:]):
        n = max(1, math.ceil((b - a) / spacing)) + 1
        cols.update(int(round(x)) for x in np.linspace(a, b, n))
    return CellLanes(cell, tuple(sorted(cols)), reach, sweepable, float(radius), bool(hooks))


def _faces(cell: BCell, reach: np.ndarray, sweepable: np.ndarray | None, inset: int) -> list[int]:
    """Columns where a wall faces the cell away from its lane ends (an obstacle's side that the
    continuing cell meets at a split or merge): only a lane on that very column reaches the
    strip beside it, so one is placed there. Walls at a column's ends are walked by the joins
    and hooks instead."""
    if sweepable is None:
        return []
    min_face = FACE_TOOL_WIDTHS * (2 * inset + 1)
    out = []
    for col in range(cell.c0, cell.c1 + 1):
        top, bottom = cell.top(col), cell.bottom(col)
        if bottom - top < 2:
            continue
        for beside in (col - 1, col + 1):
            if not 0 <= beside < reach.shape[1]:
                continue
            inner = slice(top + 1, bottom)
            # a wall block strictly inside the interval, with sweepable strip behind it
            wall = ~reach[inner, beside]
            if not wall.any():
                continue
            runs = np.flatnonzero(np.diff(np.concatenate([[0], wall.astype(np.int8), [0]])))
            starts, stops = runs[::2], runs[1::2]
            strip = sweepable[inner, beside]
            touching_top = reach[top, beside]
            touching_bottom = reach[bottom, beside]
            for a, b in zip(starts, stops):
                at_end = (a == 0 and not touching_top) or (b == len(wall) and not touching_bottom)
                if not at_end and b - a >= min_face and strip[a:b].any():
                    out.append(col)
                    break
            if out and out[-1] == col:
                break
    return out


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
    >>> points.tolist()   # a hook along the top wall, back diagonally, lane, join, lane
    [[0, 0], [0, 1], [1, 0], [2, 0], [2, 1], [2, 2], [1, 2], [0, 2]]
    >>> pieces
    [('transit', 0, 2), ('lane', 2, 3), ('transit', 3, 5), ('lane', 5, 7)]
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
        end_side = "bottom" if down else "top"
        before = [prev_mid, next_mid] if i == 0 else [next_mid]
        after = [prev_mid, next_mid] if i == n - 1 else [prev_mid]
        _lane_with_hooks(parts, lanes, col, down, before, after)
        if i < n - 1:
            parts.append(("transit", _join_lanes(lanes, end_side, col, cols[i + 1])))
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
    out = _hook_walk(lanes, side, col, to_col)
    if out is not None:
        parts.append(("transit", np.concatenate([out, out[-2::-1]])))


def _hook_walk(lanes: CellLanes, side: str, col: int, to_col: int) -> np.ndarray | None:
    """The boundary walk a hook from lane ``col`` toward ``to_col`` needs (trimmed), or None."""
    if to_col == col or not lanes.hooks:
        return None
    cell = lanes.cell
    lo, hi = sorted((col, to_col))
    cols = np.arange(lo, hi + 1)
    rows = (cell.lo if side == "top" else cell.hi)[cols - cell.c0]
    # no wall beyond the boundary there (reachable cells of another room): nothing to clean
    beyond = rows - 1 if side == "top" else rows + 1
    inside = (beyond >= 0) & (beyond < lanes.reach.shape[0])
    walled = ~inside | ~lanes.reach[np.clip(beyond, 0, lanes.reach.shape[0] - 1), cols]
    if not walled.any():
        return None
    out = boundary_walk(cell, side, col, to_col)
    out = out[:_hook_reach(lanes, col, out) + 1]
    return out if len(out) > 1 else None


def _diagonal(cell: BCell, start, tip) -> np.ndarray | None:
    """From lane cell ``start`` diagonally toward ``tip``'s column, then along it to ``tip``:
    8-connected, inside the cell, no corner cut; None when the cell's shape does not allow it."""
    (r, c), (tr, tc) = (int(start[0]), int(start[1])), (int(tip[0]), int(tip[1]))
    dr, dc = (1 if tr > r else -1), (1 if tc > c else -1)

    def inside(row: int, col: int) -> bool:
        return cell.c0 <= col <= cell.c1 and cell.top(col) <= row <= cell.bottom(col)

    out = [(r, c)]
    while c != tc:
        if r == tr or not (inside(r + dr, c + dc) and inside(r + dr, c) and inside(r, c + dc)):
            return None
        r, c = r + dr, c + dc
        out.append((r, c))
    out.extend((row, c) for row in _between(r, tr))
    return np.array(out, dtype=np.int64)


def _keeps_strip(lanes: CellLanes, skipped: np.ndarray, new: np.ndarray) -> bool:
    """True when every sweepable, non-reachable cell within r of the ``skipped`` lane cells is
    within r of the ``new`` path piece (a lane beside a wall must not skip the cells next to it)."""
    if lanes.sweepable is None:
        return True
    reach = math.floor(lanes.radius + 1e-9)
    h, w = lanes.sweepable.shape
    r0, r1 = max(0, skipped[:, 0].min() - reach), min(h, skipped[:, 0].max() + reach + 1)
    c0, c1 = max(0, skipped[:, 1].min() - reach), min(w, skipped[:, 1].max() + reach + 1)
    # the strip beyond the reachable cells; reachable ones are the neighbouring lanes' and joins'
    qr, qc = np.nonzero(lanes.sweepable[r0:r1, c0:c1] & ~lanes.reach[r0:r1, c0:c1])
    q = np.column_stack([qr + r0, qc + c0])
    r2 = lanes.radius ** 2 + 1e-9
    near_skipped = (((q[:, None, :] - skipped[None, :, :]) ** 2).sum(-1) <= r2).any(1)
    near_new = (((q[:, None, :] - new[None, :, :]) ** 2).sum(-1) <= r2).any(1)
    return bool(near_new[near_skipped].all())


def _lane_with_hooks(parts: list, lanes: CellLanes, col: int, down: bool,
                     before: list[int], after: list[int]) -> None:
    """A lane and the hooks at its ends: ``before`` toward columns at its start, ``after`` at
    its end. The hook next to the lane is joined to it by a diagonal where the cell allows
    (a half turn instead of a reversal and two right angles); the others go out and back."""
    cell = lanes.cell
    start_side, end_side = ("top", "bottom") if down else ("bottom", "top")
    a, b = (cell.top(col), cell.bottom(col)) if down else (cell.bottom(col), cell.top(col))
    rows = np.arange(a, b + (1 if b >= a else -1), 1 if b >= a else -1)
    lane = np.column_stack([rows, np.full(len(rows), col)])
    walks_in = [w for w in (_hook_walk(lanes, start_side, col, t) for t in before) if w is not None]
    walks_out = [w for w in (_hook_walk(lanes, end_side, col, t) for t in after) if w is not None]
    for w in walks_in[:-1]:
        parts.append(("transit", np.concatenate([w, w[-2::-1]])))
    head = 0
    if walks_in:
        w = walks_in[-1]
        h = min(len(w) - 1, len(lane) - 1)
        diag = _diagonal(cell, lane[h], w[-1]) if h > 0 else None
        if diag is not None and not _keeps_strip(lanes, lane[:h], np.concatenate([w, diag])):
            diag = None
        if diag is None:
            parts.append(("transit", np.concatenate([w, w[-2::-1]])))
        else:
            parts.append(("transit", np.concatenate([w, diag[::-1][1:]])))
            head = h
    tail = len(lane)
    diag_out = None
    if walks_out:
        w = walks_out[0]
        h = min(len(w) - 1, len(lane) - 1 - head)
        diag_out = _diagonal(cell, lane[len(lane) - 1 - h], w[-1]) if h > 0 else None
        if diag_out is not None and not _keeps_strip(lanes, lane[len(lane) - h:], np.concatenate([diag_out, w])):
            diag_out = None
        if diag_out is not None:
            tail = len(lane) - h
    parts.append(("lane", lane[head:tail]))
    if walks_out:
        w = walks_out[0]
        if diag_out is None:
            parts.append(("transit", np.concatenate([w, w[-2::-1]])))
        else:
            parts.append(("transit", np.concatenate([diag_out[1:], w[::-1][1:]])))
    for w in walks_out[1:]:
        parts.append(("transit", np.concatenate([w, w[-2::-1]])))


def _hook_reach(lanes: CellLanes, col: int, walk: np.ndarray) -> int:
    """How far along ``walk`` the hook must go: every sweepable, non-reachable cell within r
    of the whole walk but not within r of the lane itself must come within r of the part
    walked (so the strip beside a wall across the lanes, or beside a step of the boundary,
    is cleaned, and the hook stops where nothing is left)."""
    if lanes.sweepable is None:
        return len(walk) - 1
    reach = math.floor(lanes.radius + 1e-9)
    h, w = lanes.sweepable.shape
    r0, r1 = max(0, walk[:, 0].min() - reach), min(h, walk[:, 0].max() + reach + 1)
    c0, c1 = max(0, walk[:, 1].min() - reach), min(w, walk[:, 1].max() + reach + 1)
    strip = lanes.sweepable[r0:r1, c0:c1] & ~lanes.reach[r0:r1, c0:c1]
    qr, qc = np.nonzero(strip)
    if not len(qr):
        return 0
    q = np.column_stack([qr + r0, qc + c0])
    r2 = lanes.radius ** 2 + 1e-9
    near = ((q[:, None, :] - walk[None, :, :]) ** 2).sum(-1) <= r2
    cell = lanes.cell
    top, bottom = cell.top(col), cell.bottom(col)
    on_lane = (q[:, 1] - col) ** 2 + (np.clip(q[:, 0], top, bottom) - q[:, 0]) ** 2 <= r2
    need = near.any(1) & ~on_lane
    if not need.any():
        return 0
    first = near[need].argmax(1)  # the first walk point reaching each needed cell
    # the shortest hook that still pays: each step out must bring HOOK_GAIN strip cells
    order = np.sort(first)
    gained = np.arange(1, len(order) + 1)
    pays = gained >= HOOK_GAIN * order
    return int(order[np.flatnonzero(pays)[-1]]) if pays.any() else 0


def _join_lanes(lanes: CellLanes, side: str, a: int, b: int) -> np.ndarray:
    """From the end of lane ``a`` to the start of lane ``b``: along the boundary, unless a
    direct walk (keeping its row as long as the cell allows) reaches every sweepable cell
    the boundary walk would, lanes ``a`` and ``b`` aside: then the direct one."""
    walk = boundary_walk(lanes.cell, side, a, b)
    if lanes.sweepable is None or len(walk) <= abs(b - a) + 1:
        return walk
    direct = direct_walk(lanes.cell, walk[0], walk[-1])
    if len(direct) >= len(walk):
        return walk
    reach = math.floor(lanes.radius + 1e-9)
    h, w = lanes.sweepable.shape
    r0, r1 = max(0, walk[:, 0].min() - reach), min(h, walk[:, 0].max() + reach + 1)
    c0, c1 = max(0, min(a, b) - reach), min(w, max(a, b) + reach + 1)
    qr, qc = np.nonzero(lanes.sweepable[r0:r1, c0:c1])
    q = np.column_stack([qr + r0, qc + c0])
    r2 = lanes.radius ** 2 + 1e-9

    def near(points: np.ndarray) -> np.ndarray:
        return (((q[:, None, :] - points[None, :, :]) ** 2).sum(-1) <= r2).any(1)

    cell = lanes.cell
    on_lanes = np.zeros(len(q), bool)
    for col in (a, b):
        top, bottom = cell.top(col), cell.bottom(col)
        on_lanes |= (q[:, 1] - col) ** 2 + (np.clip(q[:, 0], top, bottom) - q[:, 0]) ** 2 <= r2
    need = near(walk) & ~on_lanes
    return direct if not need.any() or near(direct)[need].all() else walk


def direct_walk(cell: BCell, start, end) -> np.ndarray:
    """A 4-connected walk inside ``cell`` from ``start`` to ``end`` (row, col) that keeps its
    row while the next column allows, then moves to the end's row.

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.coverage.decomposition import BCell
    >>> cell = BCell(1, 0, 2, np.array([0, 2, 0]), np.array([3, 3, 3]))
    >>> direct_walk(cell, (3, 0), (3, 2)).tolist()
    [[3, 0], [3, 1], [3, 2]]
    """
    row, col = int(start[0]), int(start[1])
    to_col, target = int(end[1]), int(end[0])
    step = 1 if to_col >= col else -1
    out = [(row, col)]
    for c in range(col, to_col, step):
        k, k2 = c - cell.c0, c + step - cell.c0
        low = max(int(cell.lo[k]), int(cell.lo[k2]))
        high = min(int(cell.hi[k]), int(cell.hi[k2]))
        cross = min(max(row, low), high)
        out.extend((r, c) for r in _between(row, cross))
        out.append((cross, c + step))
        row = cross
    out.extend((r, to_col) for r in _between(row, target))
    return np.array(out, dtype=np.int64).reshape(-1, 2)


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
