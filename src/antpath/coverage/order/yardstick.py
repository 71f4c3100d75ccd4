"""The yardstick: the strongest ordering we can afford, against which the colony is measured.

- Up to :data:`~antpath.coverage.order.exact.MAX_CLUSTERS` clusters besides the dock:
  Held-Karp (:mod:`.exact`), the proven optimum.
- Larger: OR-tools' routing solver on the same matrix. It takes asymmetric costs as they
  are and solves the generalized TSP directly, one mandatory disjunction per cluster
  ("exactly one of these nodes"). fast-tsp, the other candidate, is symmetric-only with
  16-bit integer costs: it would need a Noon-Bean GTSP -> ATSP transform (with its large
  penalty constants) and then the 2n-node ATSP -> TSP construction, squeezing metres into
  0..65535 and losing precision; OR-tools needs neither.
- OR-tools works on integers: costs are rounded to millimetres (``SCALE``); the returned
  tour is re-costed in metres and polished with the float local search of :mod:`.nn2opt`.
  First solution: path cheapest arc; then guided local search, stopped by a solution limit
  (deterministic: the same instance gives the same tour on any machine speed) with a time
  limit as a safety net (only when it fires can the result depend on the machine).
- The result is the better of that and nn2opt, so the yardstick is never worse than the
  baseline.

Examples
--------
>>> from antpath.coverage.order.generate import coverage_instance
>>> from antpath.coverage.order.yardstick import solve_yardstick
>>> r = solve_yardstick(coverage_instance(seed=1, n_clusters=6, variants=4))
>>> r.method, r.optimal
('yardstick-exact', True)
"""

from __future__ import annotations

import time

import numpy as np

from .exact import MAX_CLUSTERS, MAX_TABLE_BYTES, solve_exact
from .instance import GTSPInstance, OrderResult
from .nn2opt import local_search, solve_nn2opt

#: integer cost units per metre given to OR-tools (millimetres)
SCALE = 1000
#: integer cost that stands for an impossible (infinite) transit
UNREACHABLE = 10**12
#: guided local search stops after this many solutions ...
SOLUTION_LIMIT = 500
#: ... or this many seconds, whichever comes first
TIME_LIMIT_S = 10.0


def exact_fits(instance: GTSPInstance) -> bool:
    """True when Held-Karp takes the instance (see :func:`.exact.check_size`).

    Examples
    --------
    >>> from antpath.coverage.order.generate import random_instance
    >>> exact_fits(random_instance(seed=0, n_clusters=5)), exact_fits(random_instance(seed=0, n_clusters=20))
    (True, False)
    """
    m = instance.n_clusters - 1
    return m <= MAX_CLUSTERS and (1 << m) * instance.n_nodes * 8 <= MAX_TABLE_BYTES


def integer_costs(cost: np.ndarray) -> np.ndarray:
    """Costs in whole millimetres (``SCALE``), infinite transits as ``UNREACHABLE``.

    Examples
    --------
    >>> import numpy as np
    >>> integer_costs(np.array([[0, 1.2344], [np.inf, 0]])).tolist()
    [[0, 1234], [1000000000000, 0]]
    """
    out = np.full(cost.shape, UNREACHABLE, dtype=np.int64)
    finite = np.isfinite(cost)
    out[finite] = np.rint(cost[finite] * SCALE).astype(np.int64)
    return out


def ortools_tour(instance: GTSPInstance, solution_limit: int = SOLUTION_LIMIT,
                 time_limit_s: float = TIME_LIMIT_S) -> list[int] | None:
    """OR-tools' GTSP tour (dock first), or None when it finds no solution.

    Examples
    --------
    >>> from antpath.coverage.order.generate import random_instance
    >>> tour = ortools_tour(random_instance(seed=2, n_clusters=4), solution_limit=100)
    >>> tour[0], len(tour)
    (0, 5)
    """
    from ortools.constraint_solver import pywrapcp, routing_enums_pb2

    n = instance.n_nodes
    manager = pywrapcp.RoutingIndexManager(n, 1, 0)
    routing = pywrapcp.RoutingModel(manager)
    # a matrix, not a Python callback: the search never calls back into Python
    routing.SetArcCostEvaluatorOfAllVehicles(routing.RegisterTransitMatrix(integer_costs(instance.cost).tolist()))
    for members in instance.members[1:]:
        # no penalty: exactly one node of the cluster is visited
        routing.AddDisjunction([manager.NodeToIndex(int(m)) for m in members])
    params = pywrapcp.DefaultRoutingSearchParameters()
    params.first_solution_strategy = routing_enums_pb2.FirstSolutionStrategy.PATH_CHEAPEST_ARC
    params.local_search_metaheuristic = routing_enums_pb2.LocalSearchMetaheuristic.GUIDED_LOCAL_SEARCH
    params.solution_limit = solution_limit
    params.time_limit.FromMilliseconds(int(time_limit_s * 1000))
    solution = routing.SolveWithParameters(params)
    if solution is None:
        return None
    tour, index = [], routing.Start(0)
    while not routing.IsEnd(index):
        tour.append(manager.IndexToNode(index))
        index = solution.Value(routing.NextVar(index))
    return tour


def solve_yardstick(instance: GTSPInstance, solution_limit: int = SOLUTION_LIMIT,
                    time_limit_s: float = TIME_LIMIT_S) -> OrderResult:
    """Exact when it fits, else the better of OR-tools (polished) and nn2opt.

    ``method`` says which: ``yardstick-exact``, ``yardstick-ortools`` or ``yardstick-nn2opt``
    (OR-tools did not beat the baseline).

    Raises
    ------
    NoPath
        When the exact solver finds no tour of finite cost.

    Examples
    --------
    >>> from antpath.coverage.order.generate import random_instance
    >>> r = solve_yardstick(random_instance(seed=3, n_clusters=15), solution_limit=200)
    >>> r.method in ("yardstick-ortools", "yardstick-nn2opt"), r.optimal
    (True, False)
    """
    if exact_fits(instance):
        result = solve_exact(instance)
        result.method = "yardstick-exact"
        return result
    baseline = solve_nn2opt(instance)
    t0 = time.perf_counter()
    tour = ortools_tour(instance, solution_limit, time_limit_s)
    parameters = {"solution_limit": solution_limit, "time_limit_s": time_limit_s, "scale": SCALE}
    method, cost = "yardstick-nn2opt", baseline.cost
    if tour is not None:
        tour = local_search(instance, tour)
        if instance.tour_cost(tour) < baseline.cost:
            method, cost = "yardstick-ortools", instance.tour_cost(tour)
    if method == "yardstick-nn2opt":
        tour = baseline.tour
    seconds = time.perf_counter() - t0 + baseline.seconds
    return OrderResult(method, tour, cost, seconds, compile_seconds=baseline.compile_seconds,
                       parameters=parameters)
