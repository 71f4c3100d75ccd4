"""The yardstick: the strongest ordering we can afford, against which the colony is measured.

- Whenever Held-Karp takes the instance (:func:`.exact.check_size`: up to 16 clusters
  besides the dock at 8 variants, 18 at 4, about a second and a half at most): the proven
  optimum.
- Larger: OR-tools' routing solver on the same matrix. It takes asymmetric costs as they
  are and solves the generalized TSP directly, one mandatory disjunction per cluster
  ("exactly one of these nodes"). fast-tsp, the other candidate, is symmetric-only with
  16-bit integer costs: it would need a Noon-Bean GTSP -> ATSP transform (with its large
  penalty constants) and then the 2n-node ATSP -> TSP construction, squeezing metres into
  0..65535 and losing precision; OR-tools needs neither.
- OR-tools works on integers: costs are rounded to millimetres (``SCALE``); the returned
  tour is re-costed in metres and polished with the float local search of :mod:`.nn2opt`.
  Two searches, one from OR-tools' path-cheapest-arc construction and one from the nn2opt
  tour (neither start wins on every instance), each guided local search stopped by a
  solution limit (deterministic: the same tour on any machine) or half the time limit,
  whichever comes first. On instances beyond ~30 clusters the time limit is what stops
  it, and then the result can depend on the machine's speed and load: not bit for bit.
- The result is the best of those and nn2opt, so the yardstick is never worse than the
  baseline. It is a strong heuristic, not a bound: the colony can beat it.
- **A time budget over a whole plan** (:func:`budget`; ``cover(yardstick_budget_s=...)``,
  default :data:`BUDGET_S`): inside the block every yardstick solve shares the budget. Each
  instance's OR-tools searches get at most an even share of what is left (the time left
  over the instances still to come, when the block knows how many), and once the budget is
  spent an instance gets its Held-Karp optimum only if it fits, else nn2opt alone
  (``parameters["budget_spent"]``). A Held-Karp solve that has started runs to its end
  (about 1.5 s at most), so the budget can be overrun by that much.

Examples
--------
>>> from antpath.coverage.order.generate import coverage_instance
>>> from antpath.coverage.order.yardstick import solve_yardstick
>>> r = solve_yardstick(coverage_instance(seed=1, n_clusters=6, variants=4))
>>> r.method, r.optimal
('yardstick-exact', True)
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass

import numpy as np

from ...errors import InstanceTooLarge
from .exact import check_size, solve_exact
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
#: default wall time the yardstick may take over one plan (``cover(yardstick_budget_s=...)``)
BUDGET_S = 10.0


@dataclass
class Budget:
    """The yardstick's time over one plan: the limit, what is used, what fell back to nn2opt."""

    seconds: float  # the limit (inf: none)
    expected: int | Callable[[], int | None] | None = None  # instances in all, when known (or who knows)
    used: float = 0.0  # seconds the yardstick's solves took so far
    solves: int = 0
    spent: int = 0  # instances solved after the budget ran out (exact if it fits, else nn2opt)

    def left(self) -> float:
        return self.seconds - self.used

    def share(self) -> float:
        """Seconds this instance's OR-tools searches may take: an even share of what is left."""
        expected = self.expected() if callable(self.expected) else self.expected
        to_come = max(1, expected - self.solves + 1) if expected else 1
        return max(self.left(), 0.0) / to_come


_BUDGET: ContextVar[Budget | None] = ContextVar("antpath_yardstick_budget", default=None)


@contextmanager
def budget(seconds: float | None, expected=None) -> Iterator[Budget]:
    """Within the block, every :func:`solve_yardstick` shares ``seconds`` of wall time (None: no limit).

    ``expected``: how many instances the block will solve (an int, or a function asked when
    an instance starts), so each gets an even share of what is left; by default an
    instance may use all of it.

    Raises
    ------
    Nothing of its own.

    Examples
    --------
    >>> from antpath.coverage.order.generate import random_instance
    >>> with budget(0.0) as b:
    ...     r = solve_yardstick(random_instance(seed=3, n_clusters=25))
    >>> r.method, r.parameters["budget_spent"], b.spent
    ('yardstick-nn2opt', True, 1)
    """
    b = Budget(math.inf if seconds is None else float(seconds), expected)
    token = _BUDGET.set(b)
    try:
        yield b
    finally:
        _BUDGET.reset(token)


def current_budget() -> Budget | None:
    """The budget of the enclosing :func:`budget` block (None outside one)."""
    return _BUDGET.get()


def exact_fits(instance: GTSPInstance) -> bool:
    """True when Held-Karp takes the instance (see :func:`.exact.check_size`).

    Raises
    ------
    Nothing of its own.

    Examples
    --------
    >>> from antpath.coverage.order.generate import random_instance
    >>> exact_fits(random_instance(seed=0, n_clusters=5)), exact_fits(random_instance(seed=0, n_clusters=25))
    (True, False)
    """
    try:
        check_size(instance)
    except InstanceTooLarge:
        return False
    return True


def integer_costs(cost: np.ndarray) -> np.ndarray:
    """Costs in whole millimetres (``SCALE``), infinite transits as ``UNREACHABLE``.

    Raises
    ------
    Nothing of its own.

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
                 time_limit_s: float = TIME_LIMIT_S, start: list[int] | None = None) -> list[int] | None:
    """OR-tools' GTSP tour (dock first), or None when it finds no solution.

    The search starts from ``start`` (a tour, dock first) when given, else from OR-tools'
    path-cheapest-arc construction.

    Raises
    ------
    ModuleNotFoundError
        When OR-tools (a dependency of antpath) is not installed.

    Examples
    --------
    >>> from antpath.coverage.order.generate import random_instance
    >>> tour = ortools_tour(random_instance(seed=2, n_clusters=4), solution_limit=100)
    >>> tour[0], len(tour)
    (0, 5)
    """
    from ortools.constraint_solver import pywrapcp, routing_enums_pb2

    manager = pywrapcp.RoutingIndexManager(instance.n_nodes, 1, 0)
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
    if start is None:
        solution = routing.SolveWithParameters(params)
    else:
        routing.CloseModelWithParameters(params)
        initial = routing.ReadAssignmentFromRoutes([[manager.NodeToIndex(int(t)) for t in start[1:]]], True)
        solution = routing.SolveFromAssignmentWithParameters(initial, params)
    if solution is None:
        return None
    tour, index = [], routing.Start(0)
    while not routing.IsEnd(index):
        tour.append(manager.IndexToNode(index))
        index = solution.Value(routing.NextVar(index))
    return tour


def solve_yardstick(instance: GTSPInstance, solution_limit: int = SOLUTION_LIMIT,
                    time_limit_s: float = TIME_LIMIT_S) -> OrderResult:
    """Exact when it fits, else the best of nn2opt and two polished OR-tools searches.

    The two searches start from OR-tools' own construction and from the nn2opt tour, each
    with ``solution_limit`` and half of ``time_limit_s`` (neither start wins everywhere).
    Inside a :func:`budget` block the time limit is at most this instance's share of it,
    and once the budget is used up OR-tools is not run at all.
    ``method`` says which tour won: ``yardstick-exact``, ``yardstick-ortools`` or
    ``yardstick-nn2opt`` (OR-tools did not beat the baseline).

    Raises
    ------
    NoPath
        When the exact solver finds no tour of finite cost.

    Examples
    --------
    >>> from antpath.coverage.order.generate import random_instance
    >>> r = solve_yardstick(random_instance(seed=3, n_clusters=25), solution_limit=200, time_limit_s=1.0)
    >>> r.method in ("yardstick-ortools", "yardstick-nn2opt"), r.optimal
    (True, False)
    """
    plan_budget, t_start = current_budget(), time.perf_counter()
    if plan_budget is None:
        return _solve_yardstick(instance, solution_limit, time_limit_s, False)
    spent = plan_budget.left() <= 0
    plan_budget.solves += 1
    plan_budget.spent += spent
    # OR-tools' limit (split over its two searches): an even share of the budget left
    try:
        return _solve_yardstick(instance, solution_limit, min(time_limit_s, plan_budget.share()), spent)
    finally:
        plan_budget.used += time.perf_counter() - t_start


def _solve_yardstick(instance: GTSPInstance, solution_limit: int, time_limit_s: float, spent: bool) -> OrderResult:
    if exact_fits(instance):
        result = solve_exact(instance)
        result.method = "yardstick-exact"
        result.parameters = {**(result.parameters or {}), "budget_spent": spent}
        return result
    baseline = solve_nn2opt(instance)
    t0 = time.perf_counter()
    method, tour, cost = "yardstick-nn2opt", baseline.tour, baseline.cost
    for start in (None, baseline.tour) if not spent else ():
        found = ortools_tour(instance, solution_limit, max(time_limit_s / 2, 0.01), start)
        if found is not None:
            found = local_search(instance, found)
            if instance.tour_cost(found) < cost - 1e-9:
                method, tour, cost = "yardstick-ortools", found, instance.tour_cost(found)
    seconds = time.perf_counter() - t0 + baseline.seconds
    parameters = {"solution_limit": solution_limit, "time_limit_s": time_limit_s, "scale": SCALE,
                  "budget_spent": spent}
    return OrderResult(method, tour, cost, seconds, compile_seconds=baseline.compile_seconds,
                       parameters=parameters)
