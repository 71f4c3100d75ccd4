"""Exact transits on the reachable set: 8-connected moves, no corner cutting, lengths in cells.

A :class:`MaskGraph` holds the moves among the True cells of a mask as a sparse matrix over
those cells only (so Dijkstra's arrays are as small as the room). Distances come from
``scipy.sparse.csgraph.dijkstra`` run from the needed sources only (``indices=``), in
batches so memory stays bounded; shortest paths are read back from its predecessors, with
the search cut off just beyond the known length (``limit=``) so a transit explores only the
ball it needs.

Examples
--------
>>> import numpy as np
>>> from antpath.coverage.transit import MaskGraph
>>> g = MaskGraph(np.ones((3, 3), bool))
>>> round(float(g.distances([(0, 0)], [(2, 2), (0, 2)])[0, 0]), 4)
2.8284
>>> g.path((0, 0), (2, 1)).tolist()
[[0, 0], [1, 0], [2, 1]]
"""

from __future__ import annotations

import math

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from ..errors import NoPath
from ..grid import MOVES, SQRT2

#: entries of one Dijkstra batch (sources x nodes) kept in memory at once
BATCH_ENTRIES = 8_000_000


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
        src, dst, cost = [], [], []
        for dr, dc in MOVES.tolist():
            ok = padded[1 + dr:1 + dr + h, 1 + dc:1 + dc + w] & self.mask
            if dr and dc:  # a diagonal needs both orthogonal cells (no corner cutting)
                ok &= padded[1 + dr:1 + dr + h, 1:1 + w] & padded[1:1 + h, 1 + dc:1 + dc + w]
            r, c = np.nonzero(ok)
            src.append(self.index[r, c])
            dst.append(self.index[r + dr, c + dc])
            cost.append(np.full(len(r), SQRT2 if dr and dc else 1.0))
        n = len(rows)
        self.graph = csr_matrix((np.concatenate(cost), (np.concatenate(src), np.concatenate(dst))), shape=(n, n))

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
        batch = max(1, BATCH_ENTRIES // max(1, self.n_nodes))
        for k in range(0, len(ok_src), batch):
            rows = ok_src[k:k + batch]
            d = dijkstra(self.graph, directed=True, indices=src[rows])
            out[np.ix_(rows, ok_dst)] = d[:, dst[ok_dst]]
        return out

    def path(self, a, b, length: float | None = None) -> np.ndarray:
        """A shortest path from map cell ``a`` to ``b`` (both included), (m, 2) map cells.

        ``length``, when known, bounds the search just beyond it.
        """
        na, nb = self.node([a, b])
        if na < 0 or nb < 0:
            raise NoPath(f"no transit from {tuple(a)} to {tuple(b)}: a cell is outside this part of the map")
        if na == nb:
            return np.array([a], np.int64).reshape(1, 2)
        limit = np.inf if length is None or not math.isfinite(length) else length + 1e-6
        dist, pred = dijkstra(self.graph, directed=True, indices=int(na), return_predecessors=True, limit=limit)
        if not math.isfinite(dist[nb]):
            raise NoPath(f"no transit from {tuple(a)} to {tuple(b)} on the reachable cells")
        chain = [int(nb)]
        while chain[-1] != na:
            chain.append(int(pred[chain[-1]]))
        return self.cells[chain[::-1]] + self.offset
