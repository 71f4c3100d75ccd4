"""Boustrophedon cell decomposition (Choset and Pignon) of a room on the raster.

A slice (here: a column of the lane frame) sweeps across the room. Each column cuts the
room's reachable cells into intervals (maximal vertical runs). An interval continues the
cell of the interval before it when the two overlap one-to-one; where one interval
overlaps two (a *split*: an obstacle begins) or two overlap one (a *merge*: an obstacle
ends), or an interval appears or ends, the cells close and new ones open. Every cell is
then monotone across the sweep: each of its columns is one interval, so straight lanes
along the columns never leave it.

For vertical lanes (sweep angle 90 degrees) the frame is the map itself; for horizontal
lanes (0 degrees) the mask is transposed first, and ``Decomposition.transposed`` says so.

Examples
--------
>>> import numpy as np
>>> from antpath.coverage.decomposition import boustrophedon
>>> room = np.ones((5, 7), bool); room[2, 3] = False        # one pillar in the middle
>>> d = boustrophedon(room)
>>> len(d.cells), [(c.c0, c.c1) for c in d.cells]   # the cell goes on past the pillar's top side
(2, [(0, 6), (3, 3)])
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: a cell goes on into the next column's interval only if they share this part of the longer
#: one (0: any mutual-best overlap; walls facing the cell mid-column get lanes instead, see
#: :func:`antpath.coverage.lanes.place_lanes`; 0.5 doubles the cells on aws_small_house)
CONTINUE_FRACTION = 0.0


@dataclass(frozen=True, eq=False)
class BCell:
    """One decomposition cell in the lane frame: columns ``c0..c1``, rows ``lo[k]..hi[k]`` in column ``c0 + k``."""

    id: int  # 1-based, as in the label array
    c0: int
    c1: int
    lo: np.ndarray
    hi: np.ndarray

    @property
    def n_columns(self) -> int:
        return self.c1 - self.c0 + 1

    @property
    def area(self) -> int:
        return int((self.hi - self.lo + 1).sum())

    def top(self, col: int) -> int:
        return int(self.lo[col - self.c0])

    def bottom(self, col: int) -> int:
        return int(self.hi[col - self.c0])


@dataclass(frozen=True, eq=False)
class Decomposition:
    """Cells of one room for one lane orientation.

    ``labels`` has the map's (or the crop's) shape, not the frame's: cell ids 1..k, 0 = none.
    """

    cells: list[BCell]
    labels: np.ndarray
    transposed: bool


def column_intervals(frame: np.ndarray) -> list[list[tuple[int, int]]]:
    """Per column of ``frame``, its runs of True as (top, bottom) rows, inclusive, top to bottom.

    Examples
    --------
    >>> import numpy as np
    >>> column_intervals(np.array([[1, 0], [0, 0], [1, 1]], bool))
    [[(0, 0), (2, 2)], [(2, 2)]]
    """
    columns = np.ascontiguousarray(frame.T).astype(np.int8)
    edges = np.diff(np.pad(columns, ((0, 0), (1, 1))), axis=1)
    # row-major nonzero walks each column in order, tops and bottoms alike
    col_s, row_s = np.nonzero(edges == 1)
    _, row_e = np.nonzero(edges == -1)
    out: list[list[tuple[int, int]]] = [[] for _ in range(frame.shape[1])]
    for c, lo, hi in zip(col_s.tolist(), row_s.tolist(), (row_e - 1).tolist()):
        out[c].append((lo, hi))
    return out


def boustrophedon(mask: np.ndarray, transposed: bool = False) -> Decomposition:
    """Decompose the True cells of ``mask`` into boustrophedon cells.

    Parameters
    ----------
    mask : bool array
        The room's reachable cells.
    transposed : bool
        Sweep across rows instead (horizontal lanes).

    Raises
    ------
    ValueError
        Never for a 2-D boolean array (an empty mask gives no cells).

    Examples
    --------
    >>> import numpy as np
    >>> d = boustrophedon(np.ones((3, 4), bool), transposed=True)
    >>> [(c.c0, c.c1, c.lo.tolist(), c.hi.tolist()) for c in d.cells]
    [(0, 2, [0, 0, 0], [3, 3, 3])]
    """
    frame = mask.T if transposed else mask
    intervals = column_intervals(frame)
    spans: list[list] = []  # per cell: [c0, [lo...], [hi...]]
    prev: list[tuple[int, int, int]] = []  # (lo, hi, cell index) of the previous column
    for c, current in enumerate(intervals):
        owner = _continuations(prev, current)
        now = []
        for j, (lo, hi) in enumerate(current):
            k = owner[j]
            if k < 0:
                k = len(spans)
                spans.append([c, [], []])
            spans[k][1].append(lo)
            spans[k][2].append(hi)
            now.append((lo, hi, k))
        prev = now
    cells = [BCell(i + 1, c0, c0 + len(lo) - 1, np.array(lo), np.array(hi)) for i, (c0, lo, hi) in enumerate(spans)]
    labels = np.zeros(frame.shape, np.int64)
    for cell in cells:
        for k, (lo, hi) in enumerate(zip(cell.lo.tolist(), cell.hi.tolist())):
            labels[lo:hi + 1, cell.c0 + k] = cell.id
    return Decomposition(cells, labels.T if transposed else labels, transposed)


def _continuations(prev: list[tuple[int, int, int]], current: list[tuple[int, int]]) -> list[int]:
    """For each current interval, the cell it continues, or -1 to open a new cell.

    Plain boustrophedon continues a cell only through a one-to-one overlap. Here, at a split
    or merge, the cell also continues into the branch it overlaps most when that branch
    overlaps it most too (mutual best); the other branches open new cells. Every cell stays
    one interval per column with consecutive intervals overlapping, so lanes along the
    columns and joins between them stay inside it, and far fewer, wider cells result. A
    continuation also needs the overlap to be at least half the longer interval.
    """
    n_prev, n_cur = len(prev), len(current)
    best_prev = [(-1, 0)] * n_cur  # (prev index, overlap) with the largest overlap
    best_cur = [(-1, 0)] * n_prev
    i = j = 0
    # both lists are sorted top to bottom: a two-pointer sweep finds every overlap
    while i < n_prev and j < n_cur:
        plo, phi, _ = prev[i]
        clo, chi = current[j]
        shared = min(phi, chi) - max(plo, clo) + 1
        if shared > 0:
            if shared > best_prev[j][1]:
                best_prev[j] = (i, shared)
            if shared > best_cur[i][1]:
                best_cur[i] = (j, shared)
        if phi < chi:
            i += 1
        else:
            j += 1
    out = []
    for j in range(n_cur):
        i = best_prev[j][0]
        ok = i >= 0 and best_cur[i][0] == j
        if ok:
            # an abrupt change (a corridor opening into a room, a sofa's side) opens a new
            # cell: its first lane then runs along the new wall, where the strip needs it
            longest = max(prev[i][1] - prev[i][0], current[j][1] - current[j][0]) + 1
            ok = best_prev[j][1] >= CONTINUE_FRACTION * longest
        out.append(prev[i][2] if ok else -1)
    return out
