"""Exact transits on the reachable set: 8-connected moves, no corner cutting, lengths in cells.

A :class:`MaskGraph` holds the moves among the True cells of a mask as a neighbour table
over those cells only (so the search arrays are as small as the room), and the same graph
as a sparse matrix for ``scipy.sparse.csgraph``. Distances are exact Dijkstra lengths from
the needed sources only, computed by a compiled bucket-queue Dijkstra (Dial's algorithm):
every move costs 1 or sqrt(2), so with buckets one unit wide no node of the current bucket
can improve another of the same bucket and each bucket is final when reached; the search is
linear in the room's size, several times faster than a binary heap here. Shortest paths are
read back from its predecessors, the search stopping once the target is settled, then
straightened (:func:`straighten`): among the many shortest paths of an 8-connected grid the
search returns one that may zig-zag between straight and diagonal moves, each zig a 45
degree turn for the robot; straightening replaces runs of it by the two-leg octile path
(diagonal then straight, or straight then diagonal) wherever that is free, which has exactly
the same length and one turn.
``tests/test_coverage_plan.py`` holds it equal to ``scipy.sparse.csgraph.dijkstra``.

Examples
--------
>>> import numpy as np
>>> from antpath.coverage.transit import MaskGraph
>>> g = MaskGraph(np.ones((3, 3), bool))
>>> round(float(g.distances([(0, 0)], [(2, 2), (0, 2)])[0, 0]), 4)
2.8284
>>> g.path((0, 0), (2, 1)).tolist()
[[0, 0], [1, 1], [2, 1]]
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numba import njit, prange
from scipy.sparse import csr_matrix

from ..errors import NoPath
from ..grid import MOVES, SQRT2

MOVE_LENGTH = np.array([1.0 if dr == 0 or dc == 0 else SQRT2 for dr, dc in MOVES.tolist()])


@njit(cache=True)
def bucket_dijkstra(nbr, length, source, is_target, n_targets, dist, pred, settled, node, nxt):  # pragma: no cover
    """Distances from ``source``, stopping once ``n_targets`` cells with ``is_target`` are
    settled; fills dist and pred. They must come in reset (inf, -1, False); every cell
    touched is listed in ``node[:used]`` (``used`` is returned) so :func:`reset` can undo
    exactly those, not the whole map: a short transit on a large map stays cheap."""
    heads = np.full(3, -1, np.int64)  # moves are shorter than 2: a ring of 3 buckets suffices
    used = 0
    dist[source] = 0.0
    node[0], nxt[0], heads[0], used = source, -1, 0, 1
    k, empty_run = 0, 0
    while empty_run < 3:
        e = heads[k % 3]
        heads[k % 3] = -1
        empty_run = empty_run + 1 if e < 0 else 0
        while e >= 0:
            u = node[e]
            e = nxt[e]
            if settled[u] or int(dist[u]) != k:
                continue  # a stale entry: u was improved into an earlier bucket
            settled[u] = True
            if is_target[u]:
                n_targets -= 1
                if n_targets == 0:
                    return used
            for d in range(8):
                v = nbr[u, d]
                if v < 0 or settled[v]:
                    continue
                nd = dist[u] + length[d]
                if nd < dist[v] - 1e-12:
                    dist[v] = nd
                    pred[v] = u
                    b = int(nd) % 3
                    node[used], nxt[used] = v, heads[b]
                    heads[b] = used
                    used += 1
        k += 1
    return used


@njit(cache=True)
def _legs_free(mask, a_r, a_c, b_r, b_c, diagonal_first):
    """True when the two-leg octile path a -> b (diagonal first or last) stays on the mask, no corner cut."""
    dr, dc = b_r - a_r, b_c - a_c
    sr, sc = (dr > 0) - (dr < 0), (dc > 0) - (dc < 0)
    n_diag = min(abs(dr), abs(dc))
    n_straight = max(abs(dr), abs(dc)) - n_diag
    # the straight leg moves along the longer axis
    tr, tc = (sr, 0) if abs(dr) > abs(dc) else (0, sc)
    r, c = a_r, a_c
    for leg in range(2):
        diagonal = (leg == 0) == diagonal_first
        steps = n_diag if diagonal else n_straight
        for _ in range(steps):
            if diagonal:
                if not (mask[r + sr, c] and mask[r, c + sc] and mask[r + sr, c + sc]):
                    return False
                r, c = r + sr, c + sc
            else:
                r, c = r + tr, c + tc
                if not mask[r, c]:
                    return False
    return True


@njit(cache=True)
def write_legs(a_r, a_c, b_r, b_c, diagonal_first, out):
    """Write the two-leg octile path a -> b (both ends) into ``out``; return its point count."""
    dr, dc = b_r - a_r, b_c - a_c
    sr, sc = (dr > 0) - (dr < 0), (dc > 0) - (dc < 0)
    n_diag = min(abs(dr), abs(dc))
    n_straight = max(abs(dr), abs(dc)) - n_diag
    tr, tc = (sr, 0) if abs(dr) > abs(dc) else (0, sc)
    r, c = a_r, a_c
    out[0, 0], out[0, 1] = r, c
    n = 1
    for leg in range(2):
        diagonal = (leg == 0) == diagonal_first
        for _ in range(n_diag if diagonal else n_straight):
            if diagonal:
                r, c = r + sr, c + sc
            else:
                r, c = r + tr, c + tc
            out[n, 0], out[n, 1] = r, c
            n += 1
    return n


@njit(cache=True)
def _straighten(points, mask, out):
    """Greedy string pulling under the octile metric (see :func:`straighten`); returns the count in ``out``."""
    m = points.shape[0]
    n = 0
    i = 0
    while i < m - 1:
        best, best_first, misses = i + 1, True, 0
        for j in range(i + 2, m):
            ok_first = _legs_free(mask, points[i, 0], points[i, 1], points[j, 0], points[j, 1], True)
            if ok_first or _legs_free(mask, points[i, 0], points[i, 1], points[j, 0], points[j, 1], False):
                best, best_first, misses = j, ok_first, 0
            else:
                misses += 1
                if misses > 16:  # the wall is between us: a later point will not come free again soon
                    break
        n += write_legs(points[i, 0], points[i, 1], points[best, 0], points[best, 1], best_first, out[n:]) - 1
        # points[best] starts the next run
        i = best
    out[n, 0], out[n, 1] = points[m - 1, 0], points[m - 1, 1]
    return n + 1


def straighten(points: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """A shortest path with the same length and fewer turns: zig-zags pulled into two-leg octile runs.

    ``points`` is a shortest 8-connected path on ``mask`` (no corner cutting); every run of it
    from a point ``p`` to a later point ``q`` is replaced by the two-leg path ``p -> q`` (all
    diagonal moves, then all straight, or the other way round) when that path is free. A
    sub-path of a shortest path is shortest, and the two-leg path is as short as any, so the
    length is unchanged (the same numbers of straight and diagonal moves). The result never
    turns more, in total, than ``points``.

    Examples
    --------
    >>> import numpy as np
    >>> zigzag = np.array([[0, 0], [1, 1], [1, 2], [2, 3], [2, 4]])
    >>> straighten(zigzag, np.ones((3, 5), bool)).tolist()
    [[0, 0], [1, 1], [2, 2], [2, 3], [2, 4]]
    """
    pts = np.ascontiguousarray(points, np.int64).reshape(-1, 2)
    if len(pts) < 3:
        return pts
    out = np.empty((2 * len(pts) + 2, 2), np.int64)
    n = _straighten(pts, np.ascontiguousarray(mask, np.bool_), out)
    # the greedy pull can add a turn where a leg meets the rest: keep whichever turns less
    return out[:n].copy() if _turning(out[:n]) <= _turning(pts) else pts


def _turning(points: np.ndarray) -> float:
    """Sum of |turn| at the vertices of a cell path, radians."""
    step = np.diff(points, axis=0)
    heading = np.arctan2(step[:, 0], step[:, 1])
    turn = np.abs((np.diff(heading) + np.pi) % (2 * np.pi) - np.pi)
    return float(turn.sum())


@njit(cache=True)
def reset(node, used, dist, pred, settled):  # pragma: no cover - compiled
    for e in range(used):
        v = node[e]
        dist[v] = np.inf
        pred[v] = -1
        settled[v] = False


@njit(cache=True)
def many_sources(nbr, length, sources, targets, out, dist, pred, settled, node, nxt):  # pragma: no cover
    """out[i, j] = distance from sources[i] to targets[j]."""
    n = nbr.shape[0]
    is_target = np.zeros(n, np.bool_)
    for j in range(targets.shape[0]):
        is_target[targets[j]] = True
    n_targets = int(is_target.sum())
    for i in range(sources.shape[0]):
        # the search stops once every target is settled: transits to a nearby room are cheap
        used = bucket_dijkstra(nbr, length, sources[i], is_target, n_targets, dist, pred, settled, node, nxt)
        for j in range(targets.shape[0]):
            out[i, j] = dist[targets[j]]
        reset(node, used, dist, pred, settled)


@njit(cache=True, parallel=True)
def many_sources_parallel(nbr, length, sources, targets, out, n_chunks):  # pragma: no cover - compiled
    """:func:`many_sources` with the sources split in ``n_chunks`` searched on numba's threads.

    Each chunk has its own search arrays; every source's distances are the same whatever the
    chunking (the searches are independent), so the result does not depend on the threads.
    """
    n = nbr.shape[0]
    is_target = np.zeros(n, np.bool_)
    for j in range(targets.shape[0]):
        is_target[targets[j]] = True
    n_targets = int(is_target.sum())
    m = sources.shape[0]
    for t in prange(n_chunks):
        dist = np.full(n, np.inf)
        pred = np.full(n, -1, np.int64)
        settled = np.zeros(n, np.bool_)
        node = np.empty(8 * n + 8, np.int64)
        nxt = np.empty(8 * n + 8, np.int64)
        for i in range(t * m // n_chunks, (t + 1) * m // n_chunks):
            used = bucket_dijkstra(nbr, length, sources[i], is_target, n_targets, dist, pred, settled, node, nxt)
            for j in range(targets.shape[0]):
                out[i, j] = dist[targets[j]]
            reset(node, used, dist, pred, settled)


#: sources from which a distance query runs on every thread (fewer: one thread, no set-up)
PARALLEL_SOURCES = 8


class MaskGraph:
    """The 8-connected, no-corner-cutting move graph of a mask's True cells.

    ``offset`` shifts the mask's cells to map coordinates (a room's crop).

    Raises
    ------
    NoPath
        From :meth:`path` when no transit joins the two cells.
    """

    def __init__(self, mask: np.ndarray, offset: tuple[int, int] = (0, 0)) -> None:
        self.mask = np.asarray(mask, bool)
        self.offset = (int(offset[0]), int(offset[1]))
        h, w = self.mask.shape
        self.index = np.full(self.mask.shape, -1, np.int64)
        rows, cols = np.nonzero(self.mask)
        self.cells = np.column_stack([rows, cols])
        self.index[rows, cols] = np.arange(len(rows))
        padded = np.pad(self.mask, 1)
        self.nbr = np.full((len(rows), 8), -1, np.int64)
        for d, (dr, dc) in enumerate(MOVES.tolist()):
            ok = padded[1 + dr:1 + dr + h, 1 + dc:1 + dc + w] & self.mask
            if dr and dc:  # a diagonal needs both orthogonal cells (no corner cutting)
                ok &= padded[1 + dr:1 + dr + h, 1:1 + w] & padded[1:1 + h, 1 + dc:1 + dc + w]
            r, c = np.nonzero(ok)
            self.nbr[self.index[r, c], d] = self.index[r + dr, c + dc]
        self._graph = None
        self._workspace = None

    @property
    def graph(self) -> csr_matrix:
        """The same moves as a sparse matrix (for ``scipy.sparse.csgraph``), built on demand."""
        if self._graph is None:
            src, move = np.nonzero(self.nbr >= 0)
            n = self.n_nodes
            self._graph = csr_matrix((MOVE_LENGTH[move], (src, self.nbr[src, move])), shape=(n, n))
        return self._graph

    @property
    def n_nodes(self) -> int:
        return int(self.cells.shape[0])

    def node(self, cells) -> np.ndarray:
        """Node ids of map cells (-1 where a cell is not in the graph)."""
        cells = np.asarray(cells, np.int64).reshape(-1, 2) - self.offset
        inside = (cells >= 0).all(1) & (cells[:, 0] < self.mask.shape[0]) & (cells[:, 1] < self.mask.shape[1])
        out = np.full(len(cells), -1, np.int64)
        out[inside] = self.index[cells[inside, 0], cells[inside, 1]]
        return out

    def distances(self, sources, targets) -> np.ndarray:
        """(n_sources, n_targets) exact lengths in cells (inf where unreachable)."""
        src = self.node(sources)
        dst = self.node(targets)
        out = np.full((len(src), len(dst)), np.inf)
        ok_src = np.flatnonzero(src >= 0)
        ok_dst = np.flatnonzero(dst >= 0)
        if len(ok_src) and len(ok_dst):
            block = np.empty((len(ok_src), len(ok_dst)))
            threads = numba.get_num_threads()
            if threads > 1 and len(ok_src) >= PARALLEL_SOURCES:
                many_sources_parallel(self.nbr, MOVE_LENGTH, src[ok_src], dst[ok_dst], block, threads)
            else:
                many_sources(self.nbr, MOVE_LENGTH, src[ok_src], dst[ok_dst], block, *self._work())
            out[np.ix_(ok_src, ok_dst)] = block
        return out

    def path(self, a, b, length: float | None = None) -> np.ndarray:
        """A shortest path from map cell ``a`` to ``b`` (both included), (m, 2) map cells.

        ``length`` is accepted for callers that know it; the search stops at ``b`` anyway.
        """
        na, nb = (int(x) for x in self.node([a, b]))
        if na < 0 or nb < 0:
            raise NoPath(f"no transit from {tuple(a)} to {tuple(b)}: a cell is outside this part of the map")
        if na == nb:
            return np.array([a], np.int64).reshape(1, 2)
        work = self._work()
        dist, pred = work[0], work[1]
        is_target = np.zeros(self.n_nodes, np.bool_)
        is_target[nb] = True
        used = bucket_dijkstra(self.nbr, MOVE_LENGTH, na, is_target, 1, *work)
        found = math.isfinite(dist[nb])
        chain = [nb]
        while found and chain[-1] != na:
            chain.append(int(pred[chain[-1]]))
        reset(work[3], used, dist, pred, work[2])
        if not found:
            raise NoPath(f"no transit from {tuple(a)} to {tuple(b)} on the reachable cells")
        return straighten(self.cells[chain[::-1]], self.mask) + self.offset

    def _work(self) -> tuple:
        """Search arrays kept between searches (reset after each one, cell by cell)."""
        if self._workspace is None:
            n = self.n_nodes
            cap = 8 * n + 8  # a cell is pushed at most once per neighbour settling
            self._workspace = (np.full(n, np.inf), np.full(n, -1, np.int64), np.zeros(n, np.bool_),
                               np.empty(cap, np.int64), np.empty(cap, np.int64))
        return self._workspace
