"""Nearest neighbour + local search for the ordering GTSP (the simple baseline).

:func:`nearest_neighbour` leaves the dock and always goes to the nearest node of a cluster
not yet visited (ties: the lowest node index). :func:`local_search` then repeats three
moves until none improves the tour:

- **2-opt for asymmetric costs**: reversing the tour between positions i and j turns every
  transit inside the segment round, so the segment's cost is recomputed from the reversed
  directions (prefix sums of the forward and the backward costs make each move O(1)). A
  mirrored variant also swaps each node of the segment for its mirror (:func:`mirrors`: the
  same cell swept from the other end): the move that matters on coverage instances, where
  a run of cells visited backwards should also be swept backwards.
- **or-opt**: move a run of 1-3 consecutive clusters elsewhere, orientation kept.
- **node re-selection**: for the current cluster order, choose the node of every cluster
  by a shortest path through the layers of the order (dock -> cluster 1 -> ... -> dock),
  the best choice for that order, which includes "pick the best node of each position given
  its neighbours".

2-opt and or-opt sweep the tour and apply each improving move as soon as they find it
(first improvement); a move counts only when it saves more than ``EPS`` metres, so the
search ends, and the sweep order is fixed, so it is deterministic. The numba
kernels here are shared by the colony, which polishes its iteration-best ant with them.

Examples
--------
>>> import numpy as np
>>> from antpath.coverage.order.instance import GTSPInstance
>>> from antpath.coverage.order.nn2opt import solve_nn2opt
>>> rng = np.random.default_rng(0)
>>> inst = GTSPInstance(cost=rng.uniform(1, 9, (7, 7)), cluster=np.array([0, 1, 1, 2, 2, 3, 3]))
>>> r = solve_nn2opt(inst)
>>> r.method, r.tour[0], len(r.tour), r.cost == inst.tour_cost(r.tour)
('nn2opt', 0, 4, True)
"""

from __future__ import annotations

import time

import numpy as np
from numba import njit

from ...warmup import warm_once
from .instance import GTSPInstance, OrderResult

#: smallest saving (metres) a move must bring to be applied
EPS = 1e-9
#: the longest run of clusters or-opt moves
OR_OPT_MAX = 3


def cluster_arrays(instance: GTSPInstance) -> tuple[np.ndarray, np.ndarray]:
    """The clusters' nodes as flat arrays: nodes of cluster c are ``nodes[offsets[c]:offsets[c+1]]``.

    Raises
    ------
    Nothing of its own (the instance validated itself).

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.coverage.order.instance import GTSPInstance
    >>> inst = GTSPInstance(cost=np.ones((4, 4)), cluster=np.array([0, 2, 1, 2]))
    >>> [a.tolist() for a in cluster_arrays(inst)]
    [[0, 1, 2, 4], [0, 2, 1, 3]]
    """
    offsets = np.zeros(instance.n_clusters + 1, dtype=np.int64)
    offsets[1:] = np.cumsum([len(m) for m in instance.members])
    nodes = np.concatenate(instance.members).astype(np.int64)
    return offsets, nodes


def mirrors(instance: GTSPInstance) -> np.ndarray:
    """Each node's mirror: the node of its cluster that sweeps the cell the other way round.

    Read from the matrix alone: the mirror m of b minimises cost[b, m] + cost[m, b] over the
    other nodes of b's cluster (0 when m enters where b leaves and leaves where b enters;
    transits inside one cluster are never part of a tour, so they are free to tell this).
    A node alone in its cluster is its own mirror. Ties: the lowest node.

    Raises
    ------
    Nothing of its own (the instance validated itself).

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.coverage.order.instance import GTSPInstance
    >>> c = np.array([[0, 1, 1, 1], [1, 0, 3, 0], [1, 3, 0, 4], [1, 0, 4, 0.]])
    >>> mirrors(GTSPInstance(cost=c, cluster=np.array([0, 1, 1, 1]))).tolist()
    [0, 3, 1, 1]
    """
    out = np.arange(instance.n_nodes)
    for members in instance.members:
        if len(members) < 2:
            continue
        sub = instance.cost[np.ix_(members, members)]
        both = sub + sub.T
        np.fill_diagonal(both, np.inf)
        out[members] = members[np.argmin(both, axis=1)]
    return out


@njit(cache=True)
def _tour_length(cost, tour, k):
    """Cost of the closed tour ``tour[:k]`` (back to ``tour[0]``)."""
    total = 0.0
    for p in range(k - 1):
        total += cost[tour[p], tour[p + 1]]
    return total + cost[tour[k - 1], tour[0]]


@njit(cache=True)
def _nearest_neighbour_kernel(cost, cluster, n_clusters, tour, seen):
    """Greedy tour from node 0 into ``tour`` (length n_clusters); ``seen`` is scratch."""
    n = cost.shape[0]
    seen[:] = False
    seen[0] = True
    tour[0] = 0
    for p in range(1, n_clusters):
        i = tour[p - 1]
        best_j = -1
        best_c = np.inf
        for j in range(n):
            if not seen[cluster[j]] and (best_j < 0 or cost[i, j] < best_c):
                best_j = j
                best_c = cost[i, j]
        tour[p] = best_j
        seen[cluster[best_j]] = True


@njit(cache=True)
def _prefix(cost, tour, k, mirror, pre):
    """Running costs of tour[0..p]: pre[0] forwards, pre[1] every edge walked backwards,
    pre[2] backwards through the mirrored nodes (see :func:`mirrors`)."""
    pre[0, 0] = 0.0
    pre[1, 0] = 0.0
    pre[2, 0] = 0.0
    for p in range(1, k):
        pre[0, p] = pre[0, p - 1] + cost[tour[p - 1], tour[p]]
        pre[1, p] = pre[1, p - 1] + cost[tour[p], tour[p - 1]]
        pre[2, p] = pre[2, p - 1] + cost[mirror[tour[p]], mirror[tour[p - 1]]]


@njit(cache=True)
def _reverse(tour, lo, hi, mirror, mirrored):
    """Reverse tour[lo..hi] in place, replacing each node by its mirror when ``mirrored``."""
    while lo <= hi:
        t = tour[lo]
        u = tour[hi]
        tour[lo] = mirror[u] if mirrored else u
        tour[hi] = mirror[t] if mirrored else t
        lo += 1
        hi -= 1


@njit(cache=True)
def _two_opt_pass(cost, tour, k, mirror, pre):
    """One sweep of asymmetric 2-opt, each improving move applied when found; return the saving.

    Reversing positions i..j (1 <= i < j < k) walks every transit inside the segment the
    other way: its cost is re-read from the reversed directions (``pre[1]``). The mirrored
    variant also swaps every node of the segment for its mirror (the way of sweeping the same
    cell from the other end), so a cell swept backwards keeps cheap transits (``pre[2]``).
    """
    _prefix(cost, tour, k, mirror, pre)
    total = 0.0
    for i in range(1, k - 1):
        for j in range(i + 1, k):
            a = tour[i - 1]
            b = tour[i]
            c = tour[j]
            d = tour[(j + 1) % k]
            old = cost[a, b] + (pre[0, j] - pre[0, i]) + cost[c, d]
            plain = cost[a, c] + (pre[1, j] - pre[1, i]) + cost[b, d]
            flipped = cost[a, mirror[c]] + (pre[2, j] - pre[2, i]) + cost[mirror[b], d]
            if old - min(plain, flipped) > EPS:
                total += old - min(plain, flipped)
                _reverse(tour, i, j, mirror, flipped < plain)
                _prefix(cost, tour, k, mirror, pre)
    return total


@njit(cache=True)
def _move_run(tour, k, s, length, x, tmp):
    """Move the run tour[s:s+length] to just after position x (outside the run), in place."""
    q = 0
    for p in range(k):
        if s <= p < s + length:
            continue
        tmp[q] = tour[p]
        q += 1
        if p == x:
            for r in range(s, s + length):
                tmp[q] = tour[r]
                q += 1
    tour[:k] = tmp[:k]


@njit(cache=True)
def _or_opt_pass(cost, tour, k, tmp):
    """One sweep of or-opt: a run of 1..OR_OPT_MAX clusters moved elsewhere, orientation kept,
    each improving move applied when found (first improvement); return the total saving."""
    total = 0.0
    for length in range(1, OR_OPT_MAX + 1):
        for s in range(1, k - length + 1):
            h = tour[s]
            t = tour[s + length - 1]
            prev = tour[s - 1]
            nxt = tour[(s + length) % k]
            removed = cost[prev, h] + cost[t, nxt] - cost[prev, nxt]
            for x in range(k):
                if s - 1 <= x <= s + length - 1:
                    continue
                u = tour[x]
                v = tour[(x + 1) % k]
                gain = removed - (cost[u, h] + cost[t, v] - cost[u, v])
                if gain > EPS:
                    total += gain
                    _move_run(tour, k, s, length, x, tmp)
                    break
    return total


@njit(cache=True)
def _reselect_nodes(cost, offsets, nodes, cluster, tour, k, dist, pred):
    """Best node of every cluster for the tour's cluster order (layered shortest path); return the saving."""
    if k <= 1:  # the dock alone: nothing to choose
        return 0.0
    old = _tour_length(cost, tour, k)
    for p in range(1, k):
        c = cluster[tour[p]]
        for a in range(offsets[c], offsets[c + 1]):
            m = nodes[a]
            if p == 1:
                dist[m] = cost[0, m]
                pred[m] = 0
                continue
            cp = cluster[tour[p - 1]]
            dist[m] = np.inf
            pred[m] = nodes[offsets[cp]]
            for b in range(offsets[cp], offsets[cp + 1]):
                q = nodes[b]
                if dist[q] + cost[q, m] < dist[m]:
                    dist[m] = dist[q] + cost[q, m]
                    pred[m] = q
    c = cluster[tour[k - 1]]
    last = nodes[offsets[c]]
    new = np.inf
    for a in range(offsets[c], offsets[c + 1]):
        m = nodes[a]
        if dist[m] + cost[m, 0] < new:
            new = dist[m] + cost[m, 0]
            last = m
    if not old - new > EPS:
        return 0.0
    for p in range(k - 1, 0, -1):
        tour[p] = last
        last = pred[last]
    return old - new


@njit(cache=True)
def _local_search_kernel(cost, offsets, nodes, cluster, mirror, tour, k, pre, tmp, dist, pred):
    """2-opt, or-opt and node re-selection on ``tour[:k]`` until none improves; return the cost."""
    if k <= 2:
        _reselect_nodes(cost, offsets, nodes, cluster, tour, k, dist, pred)
        return _tour_length(cost, tour, k)
    while True:
        gain = 0.0
        g = _two_opt_pass(cost, tour, k, mirror, pre)
        while g > 0.0:
            gain += g
            g = _two_opt_pass(cost, tour, k, mirror, pre)
        g = _or_opt_pass(cost, tour, k, tmp)
        while g > 0.0:
            gain += g
            g = _or_opt_pass(cost, tour, k, tmp)
        gain += _reselect_nodes(cost, offsets, nodes, cluster, tour, k, dist, pred)
        if gain <= 0.0:
            return _tour_length(cost, tour, k)


class LocalSearch:
    """The buffers of :func:`_local_search_kernel` for one instance, allocated once.

    Raises
    ------
    Nothing: :meth:`run` trusts its tour (use :func:`local_search` to have it checked).

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.coverage.order.instance import GTSPInstance
    >>> inst = GTSPInstance(cost=np.array([[0, 1, 5], [5, 0, 1], [1, 5, 0.]]), cluster=np.arange(3))
    >>> tour = np.array([0, 2, 1])
    >>> LocalSearch(inst).run(tour), tour.tolist()
    (3.0, [0, 1, 2])
    """

    def __init__(self, instance: GTSPInstance):
        self.cost = instance.cost
        self.cluster = instance.cluster
        self.offsets, self.nodes = cluster_arrays(instance)
        k, n = instance.n_clusters, instance.n_nodes
        self.k = k
        self.mirror = mirrors(instance)
        self.pre = np.empty((3, k))
        self.tmp = np.empty(k, dtype=np.int64)
        self.dist, self.pred = np.empty(n), np.empty(n, dtype=np.int64)

    def run(self, tour: np.ndarray) -> float:
        """Improve ``tour`` (int64, length k, starting at 0) in place; return its cost."""
        return float(_local_search_kernel(self.cost, self.offsets, self.nodes, self.cluster, self.mirror, tour,
                                         self.k, self.pre, self.tmp, self.dist, self.pred))


def nearest_neighbour(instance: GTSPInstance) -> list[int]:
    """The nearest-neighbour tour: from the dock, always the nearest node of an unvisited cluster.

    Raises
    ------
    Nothing of its own (the instance validated itself).

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.coverage.order.instance import GTSPInstance
    >>> c = np.array([[0, 2, 1, 9], [1, 0, 9, 1], [9, 9, 0, 3], [1, 1, 1, 0.]])
    >>> nearest_neighbour(GTSPInstance(cost=c, cluster=np.array([0, 1, 1, 2])))
    [0, 2, 3]
    """
    tour = np.empty(instance.n_clusters, dtype=np.int64)
    seen = np.empty(instance.n_clusters, dtype=np.bool_)
    _nearest_neighbour_kernel(instance.cost, instance.cluster, instance.n_clusters, tour, seen)
    return tour.tolist()


def local_search(instance: GTSPInstance, tour) -> list[int]:
    """``tour`` improved by 2-opt, or-opt and node re-selection until no move helps.

    Raises
    ------
    InvalidParameter
        When ``tour`` does not start at the dock or does not visit every cluster once.

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.coverage.order.instance import GTSPInstance
    >>> c = np.array([[0, 1, 5], [5, 0, 1], [1, 5, 0.]])
    >>> local_search(GTSPInstance(cost=c, cluster=np.arange(3)), [0, 2, 1])
    [0, 1, 2]
    """
    instance.tour_cost(tour)  # validates
    work = np.array(tour, dtype=np.int64)
    LocalSearch(instance).run(work)
    return work.tolist()


def solve_nn2opt(instance: GTSPInstance) -> OrderResult:
    """Nearest neighbour, then :func:`local_search`: deterministic, no parameters.

    Raises
    ------
    InvalidParameter
        Never for a valid :class:`GTSPInstance` (the instance validated itself).

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.coverage.order.instance import GTSPInstance
    >>> c = np.array([[0, 1, 5], [5, 0, 1], [1, 5, 0.]])
    >>> solve_nn2opt(GTSPInstance(cost=c, cluster=np.arange(3))).cost
    3.0
    """
    compile_seconds = ensure_compiled()
    t0 = time.perf_counter()
    tour = np.array(nearest_neighbour(instance), dtype=np.int64)
    LocalSearch(instance).run(tour)
    seconds = time.perf_counter() - t0
    tour_list = tour.tolist()
    return OrderResult("nn2opt", tour_list, instance.tour_cost(tour_list), seconds,
                       compile_seconds=compile_seconds, parameters={})


def ensure_compiled() -> float:
    """Load (or compile) this module's kernels once per process; return the seconds it took.

    Raises
    ------
    Nothing of its own (numba's errors if the kernels cannot compile).

    Examples
    --------
    >>> from antpath.coverage.order.nn2opt import ensure_compiled
    >>> ensure_compiled() >= 0.0
    True
    """
    return warm_once(__name__, _warm)


def _warm() -> None:
    """The warm-up: each kernel once on a tiny problem."""
    c = np.array([[0.0, 1.0, 2.0, 2.0], [1.0, 0.0, 1.0, 3.0], [2.0, 1.0, 0.0, 1.0], [2.0, 3.0, 1.0, 0.0]])
    inst = GTSPInstance(cost=c, cluster=np.array([0, 1, 2, 3]))
    tour = np.array(nearest_neighbour(inst), dtype=np.int64)
    LocalSearch(inst).run(tour)
