"""Exact ordering: Held-Karp dynamic programming over clusters, for small instances.

State: (set S of visited clusters besides the dock, last node j), value = the cheapest walk
from the dock through one node of every cluster of S ending at j. With m clusters besides
the dock and n nodes it takes 2**m x n values (float64) and about 2**m x n**2 steps, so it
is refused above ``MAX_CLUSTERS`` clusters, ``MAX_TABLE_BYTES`` of table or ``MAX_STEPS``
steps (about a second and a half), with :class:`~antpath.errors.InstanceTooLarge`. Measured:
16 clusters x 8 variants 0.55 s, 17 x 4 0.42 s, 18 x 4 1.5 s (admitted); 19 x 4 4 s
(refused). The tour is read back from the table by finding, at each step, the predecessor
whose value plus transit equals the stored value (the same floating-point sum, so equality is
exact): no predecessor table is needed.

Examples
--------
>>> import numpy as np
>>> from antpath.coverage.order.instance import GTSPInstance
>>> from antpath.coverage.order.exact import solve_exact
>>> c = np.array([[0, 1, 5, 2], [5, 0, 1, 9], [1, 5, 0, 9], [9, 9, 1, 0.]])
>>> r = solve_exact(GTSPInstance(cost=c, cluster=np.array([0, 1, 2, 2])))
>>> r.tour, r.cost, r.optimal
([0, 1, 2], 3.0, True)
"""

from __future__ import annotations

import time

import numpy as np
from numba import njit

from ...errors import InstanceTooLarge, NoPath
from ...warmup import warm_once
from .instance import GTSPInstance, OrderResult
from .nn2opt import cluster_arrays

#: the most clusters besides the dock the exact solver ever takes (the step bound binds first
#: at 4 or more nodes per cluster)
MAX_CLUSTERS = 20
#: the largest dynamic-programming table it allocates
MAX_TABLE_BYTES = 512 * 2**20
#: the most 2**m x n**2 steps it takes on (about 1.5 s; measured 0.5-1 s per 10**9)
MAX_STEPS = 1.5e9


@njit(cache=True)
def _held_karp_table(cost, offsets, nodes, cluster, dp):
    """Fill ``dp[mask, node]`` (pre-set to inf) for every subset of the clusters 1..m."""
    m = offsets.shape[0] - 2
    for a in range(offsets[1], offsets[m + 1]):
        j = nodes[a]
        dp[1 << (cluster[j] - 1), j] = cost[0, j]
    for mask in range(1, 1 << m):
        for c in range(m):
            if not (mask >> c) & 1:
                continue
            for a in range(offsets[c + 1], offsets[c + 2]):
                j = nodes[a]
                v = dp[mask, j]
                if v == np.inf:
                    continue
                for c2 in range(m):
                    if (mask >> c2) & 1:
                        continue
                    nxt = mask | (1 << c2)
                    for b in range(offsets[c2 + 1], offsets[c2 + 2]):
                        i = nodes[b]
                        w = v + cost[j, i]
                        if w < dp[nxt, i]:
                            dp[nxt, i] = w


@njit(cache=True)
def _held_karp_tour(cost, offsets, nodes, cluster, dp, tour):
    """Read the optimal tour out of a filled table into ``tour``; return its cost (inf if none)."""
    m = offsets.shape[0] - 2
    full = (1 << m) - 1
    best = np.inf
    last = -1
    for a in range(offsets[1], offsets[m + 1]):
        j = nodes[a]
        if dp[full, j] + cost[j, 0] < best:
            best = dp[full, j] + cost[j, 0]
            last = j
    if last < 0:
        return np.inf
    tour[0] = 0
    mask = full
    for p in range(m, 0, -1):
        tour[p] = last
        prev = mask ^ (1 << (cluster[last] - 1))
        if prev == 0:
            break
        target = dp[mask, last]
        for c in range(m):
            if not (prev >> c) & 1:
                continue
            found = False
            for a in range(offsets[c + 1], offsets[c + 2]):
                i = nodes[a]
                if dp[prev, i] + cost[i, last] == target:
                    last = i
                    found = True
                    break
            if found:
                break
        mask = prev
    return best


def check_size(instance: GTSPInstance, max_clusters: int = MAX_CLUSTERS) -> None:
    """Refuse an instance too large for Held-Karp, naming its size and the limits.

    Raises
    ------
    InstanceTooLarge
        With more than ``max_clusters`` clusters besides the dock, a table above
        ``MAX_TABLE_BYTES`` or more than ``MAX_STEPS`` steps.

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.coverage.order.instance import GTSPInstance
    >>> check_size(GTSPInstance(cost=np.zeros((22, 22)), cluster=np.arange(22)))
    Traceback (most recent call last):
    ...
    antpath.errors.InstanceTooLarge: the exact ordering takes at most 20 clusters besides the dock, ...
    """
    m = instance.n_clusters - 1
    if m > max_clusters:
        raise InstanceTooLarge(
            f"the exact ordering takes at most {max_clusters} clusters besides the dock, this instance has {m}; "
            "use the yardstick (OR-tools) or the colony")
    need = (1 << m) * instance.n_nodes * 8
    if need > MAX_TABLE_BYTES:
        raise InstanceTooLarge(
            f"the exact ordering would need a {need / 2**20:.0f} MiB table (2**{m} subsets x "
            f"{instance.n_nodes} nodes x 8 bytes), more than {MAX_TABLE_BYTES // 2**20} MiB; use the yardstick")
    steps = (1 << m) * instance.n_nodes ** 2
    if steps > MAX_STEPS:
        raise InstanceTooLarge(
            f"the exact ordering would take about {steps:.1e} steps (2**{m} subsets x {instance.n_nodes}**2 nodes), "
            f"more than {MAX_STEPS:.1e} (about a second and a half); use the yardstick")


def solve_exact(instance: GTSPInstance, max_clusters: int = MAX_CLUSTERS) -> OrderResult:
    """The optimal tour by Held-Karp (``optimal=True``).

    Raises
    ------
    InstanceTooLarge
        When the instance is too large (see :func:`check_size`).
    NoPath
        When no tour has a finite cost (every way round uses an impossible transit).

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.coverage.order.instance import GTSPInstance
    >>> solve_exact(GTSPInstance(cost=np.array([[0, 2.], [3, 0]]), cluster=np.array([0, 1]))).cost
    5.0
    """
    check_size(instance, max_clusters)
    compile_seconds = ensure_compiled()
    t0 = time.perf_counter()
    m = instance.n_clusters - 1
    if m == 0:
        return OrderResult("exact", [0], 0.0, time.perf_counter() - t0, optimal=True)
    offsets, nodes = cluster_arrays(instance)
    dp = np.full((1 << m, instance.n_nodes), np.inf)
    _held_karp_table(instance.cost, offsets, nodes, instance.cluster, dp)
    tour = np.zeros(m + 1, dtype=np.int64)
    best = _held_karp_tour(instance.cost, offsets, nodes, instance.cluster, dp, tour)
    if not np.isfinite(best):
        raise NoPath("no ordering has a finite transit cost: some cluster cannot be reached or left")
    seconds = time.perf_counter() - t0
    tour_list = tour.tolist()
    return OrderResult("exact", tour_list, instance.tour_cost(tour_list), seconds,
                       compile_seconds=compile_seconds, optimal=True, parameters={"max_clusters": max_clusters})


def ensure_compiled() -> float:
    """Load (or compile) the kernels once per process; return the seconds it took.

    Raises
    ------
    Nothing of its own (numba's errors if the kernels cannot compile).

    Examples
    --------
    >>> from antpath.coverage.order.exact import ensure_compiled
    >>> ensure_compiled() >= 0.0
    True
    """
    return warm_once(__name__, _warm)


def _warm() -> None:
    """The warm-up: each kernel once on a tiny problem."""
    inst = GTSPInstance(cost=np.ones((3, 3)), cluster=np.array([0, 1, 2]))
    offsets, nodes = cluster_arrays(inst)
    dp = np.full((4, 3), np.inf)
    _held_karp_table(inst.cost, offsets, nodes, inst.cluster, dp)
    _held_karp_tour(inst.cost, offsets, nodes, inst.cluster, dp, np.zeros(3, dtype=np.int64))
