"""The ordering colony: an ant colony for the GTSP of a coverage plan, with the paper's rules.

Base (always on): Max-Min Ant System on a dense (node -> node) pheromone matrix. An ant
leaves the dock and repeatedly picks a node among the nodes of clusters it has not visited,
with probability proportional to tau**alpha * eta**beta, eta = 1 / (cost + 0.01 m) (with
probability ``q0`` it takes the best instead: ACS's pseudo-random proportional rule; off
by default). The update has the convex form of the paper's formula 7,
tau <- (1 - rho) tau + rho * dtau, so an edge fed every iteration settles at dtau whatever
rho is; the base deposit is the iteration-best ant's Q / L, and pheromone is kept inside
MMAS's bounds [tau_min, tau_max], tau_max = Q / L_best (that fixed point), tau_min from
``p_best`` (Stuetzle and Hoos 2000). tau starts at Q / L of the nearest-neighbour tour.

Rules with ablation switches, each changing exactly one thing (defaults: adaptive_rho off,
high_quality on, weakening on, local_search on: the best measured, see docs/ordering.md;
formula 6's printed stage 2, rho0**n, all but stops evaporation and deposit for the middle
of the run, which costs quality when no local search repairs the tours, and is neutral with
it):

- ``adaptive_rho``: rho follows formula 6 (the project's
  :class:`antpath.aco.rules.AdaptiveEvaporation`, printed stage-2 reading, rho0 = ``rho``)
  instead of the fixed ``rho``.
- ``high_quality``: the deposit is the paper's rank-weighted update of all ants (formulas
  7-8, dtau_k = (N_k / N_max)**lambda * Q / L_k, N = 1 for the longest) with the weakening
  of formula 9 once n > ``weaken_after`` or the iteration's best is worse than the best so
  far (longer-than-mean tours get negative amounts, the best tour so far is reinforced with
  weight 1), computed by :class:`antpath.aco.rules.HighQualityDeposit`; instead of the base
  iteration-best deposit. ``weakening`` switches formula 9 alone.
- ``local_search``: the iteration's best ant is improved by the nn2opt local search
  (:mod:`.nn2opt`) before it counts and deposits. On by default: it is what makes colonies
  competitive on TSPs; the benchmark reports the colony without it too.

Examples
--------
>>> from antpath.coverage.order.generate import coverage_instance
>>> from antpath.coverage.order.colony import solve_aco
>>> r = solve_aco(coverage_instance(seed=2, n_clusters=10, variants=4), seed=3, iterations=20)
>>> r.method, len(r.history), r.history[-1]["best_so_far"] == r.cost
('aco', 20, True)
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass

import numpy as np

from ...aco.colony import seed_state
from ...aco.rules import AdaptiveEvaporation, FixedEvaporation, HighQualityDeposit
from ...errors import InvalidParameter
from ...memory import gib, require
from ...warmup import warm_once
from . import kernel
from .checks import check_range, check_seed
from .instance import GTSPInstance, OrderResult
from .nn2opt import LocalSearch, nearest_neighbour
from .nn2opt import ensure_compiled as ensure_nn2opt_compiled


@dataclass(frozen=True)
class ColonyParams:
    """Every parameter of the ordering colony, with its default (see the module docstring).

    Build it with :func:`make_params`, which validates; the class itself does not.

    Raises
    ------
    Nothing of its own (see :func:`make_params`).

    Examples
    --------
    >>> p = ColonyParams(iterations=40).resolved()
    >>> p.n_ta, p.n_tb, p.weaken_after, p.adaptive_rho, p.high_quality, p.local_search
    (10, 30, 30, False, True, True)
    """

    ants: int = 20
    iterations: int = 100
    alpha: float = 1.0
    beta: float = 1.0  # 3 is as good on random instances, 1 better on coverage plans (benchmarks/coverage.py --ablation)
    rho: float = 0.2  # fixed rho, or rho0 of formula 6
    q0: float = 0.0
    q: float = 1.0
    lam: float = 0.7  # lambda of formulas 8-9
    p_best: float = 0.05  # MMAS: chance of building the best tour at convergence -> tau_min
    n_ta: int = 0  # formula 6's nTa; 0 = iterations / 4 (Table 1's 20 of 80)
    n_tb: int = 0  # nTb; 0 = 3 iterations / 4 (Table 1's 60 of 80)
    stagnation_a: int = 3
    stagnation_b: int = 3
    weaken_after: int = 0  # formula 9 after this iteration; 0 = nTb
    adaptive_rho: bool = False  # formula 6: off by default, see the module docstring
    high_quality: bool = True
    weakening: bool = True
    local_search: bool = True
    ls_ants: int = 1  # how many of the iteration's best ants the local search polishes
    stage2: str = "printed"  # formula 6's stage-2 reading: printed rho0**n, n_over_ntb, ntb_over_n

    def resolved(self) -> ColonyParams:
        """The same with the 0 = automatic fields filled in."""
        n_ta = self.n_ta or max(1, self.iterations // 4)
        n_tb = self.n_tb or max(n_ta, (3 * self.iterations) // 4)
        fields = asdict(self) | {"n_ta": n_ta, "n_tb": n_tb, "weaken_after": self.weaken_after or n_tb}
        return ColonyParams(**fields)


#: parameter -> (kind, lowest, highest)
RANGES = {
    "ants": ("int", 1, 10000), "iterations": ("int", 1, 1000000), "alpha": ("float", 0.0, 10.0),
    "beta": ("float", 0.0, 20.0), "rho": ("float", 1e-6, 0.999999), "q0": ("float", 0.0, 1.0),
    "q": ("float", 1e-9, 1e9), "lam": ("float", 1e-6, 1.0), "p_best": ("float", 1e-6, 0.999999),
    "n_ta": ("int", 0, 1000000), "n_tb": ("int", 0, 1000000), "stagnation_a": ("int", 1, 1000000),
    "stagnation_b": ("int", 1, 1000000), "weaken_after": ("int", 0, 1000000), "ls_ants": ("int", 1, 10000),
}
#: metres: the shortest tour length the deposits divide by
LENGTH_FLOOR = 1e-9
SWITCHES = ("adaptive_rho", "high_quality", "weakening", "local_search")
#: the readings of formula 6's stage 2 (docs/paper.md; antpath.aco.rules.AdaptiveEvaporation)
STAGE2_READINGS = ("printed", "n_over_ntb", "ntb_over_n")


def make_params(**params) -> ColonyParams:
    """Validated :class:`ColonyParams` from keyword overrides.

    Raises
    ------
    InvalidParameter
        For an unknown name, a value out of its range (the message names both), a switch
        that is not a bool, or n_ta > n_tb.

    Examples
    --------
    >>> make_params(ants=5).resolved().n_tb
    75
    >>> make_params(rho=1.5)
    Traceback (most recent call last):
    ...
    antpath.errors.InvalidParameter: rho must be a number in [1e-06, 0.999999], got 1.5
    """

    out = {}
    for name, value in params.items():
        if name in SWITCHES:
            if not isinstance(value, (bool, np.bool_)):
                raise InvalidParameter(f"{name} must be True or False, got {value!r}")
            out[name] = bool(value)
        elif name == "stage2":
            if value not in STAGE2_READINGS:
                raise InvalidParameter(f"stage2 must be one of {', '.join(STAGE2_READINGS)}, got {value!r}")
            out[name] = value
        elif name in RANGES:
            out[name] = check_range(name, value, *RANGES[name])
        else:
            raise InvalidParameter(f"aco takes no parameter {name!r} (its parameters: "
                                   f"{', '.join(sorted([*RANGES, *SWITCHES, 'stage2']))})")
    p = ColonyParams(**out).resolved()
    if p.n_ta > p.n_tb:
        raise InvalidParameter(f"n_ta must be <= n_tb, got n_ta={p.n_ta}, n_tb={p.n_tb}")
    return p


def check_memory(instance: GTSPInstance, p: ColonyParams) -> None:
    """Refuse up front a run whose three dense n x n matrices (tau, eta**beta, choice) do not fit.

    Raises
    ------
    MapTooLarge
        When they would exceed the memory budget of :mod:`antpath.memory`.

    Examples
    --------
    >>> from antpath.coverage.order.generate import random_instance
    >>> check_memory(random_instance(seed=0, n_clusters=4), make_params())  # fits: nothing happens
    """
    n = instance.n_nodes
    need = 3 * n * n * 8 + p.ants * instance.n_clusters * 8
    require(need, lambda need, budget: (
        f"the ordering colony needs about {gib(need)} for {n} nodes (three {n} x {n} float64 matrices) "
        f"but may use {gib(budget)}; use fewer sweep variants per cell"))


def tau_bounds(q: float, best_length: float, p_best: float, k: int, n_nodes: int) -> tuple[float, float]:
    """MMAS's [tau_min, tau_max] for the convex update: tau_max = Q / L_best.

    tau_min = tau_max (1 - p**(1/k)) / ((avg - 1) p**(1/k)) with k decisions per tour and
    avg = n_nodes / 2 candidates per decision (Stuetzle and Hoos 2000, section 3.3).

    Raises
    ------
    Nothing of its own.

    Examples
    --------
    >>> [round(x, 6) for x in tau_bounds(1.0, 10.0, 0.05, 5, 20)]
    [0.012386, 0.1]
    """
    tau_max = q / best_length if best_length > 0 else q
    root = p_best ** (1.0 / max(k - 1, 1))
    avg = max(n_nodes / 2.0, 2.0)
    return tau_max * (1.0 - root) / ((avg - 1.0) * root), tau_max


class ColonyRun:
    """One colony run's state and buffers (allocated once) and its two per-iteration steps.

    :func:`solve_aco` calls ``best = run.construct()`` then ``run.update(n, best)`` for
    n = 1..iterations; the tests drive the steps themselves to watch the pheromone ``tau``.

    Raises
    ------
    Nothing of its own: the parameters come validated from :func:`make_params`.

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.coverage.order.instance import GTSPInstance
    >>> run = ColonyRun(GTSPInstance(cost=np.ones((3, 3)), cluster=np.arange(3)), make_params(ants=2), seed=1)
    >>> round(run.update(1, run.construct()), 3), run.best_length
    (0.2, 3.0)
    """

    def __init__(self, instance: GTSPInstance, p: ColonyParams, seed: int):
        self.instance, self.p = instance, p
        n, self.k = instance.n_nodes, instance.n_clusters
        with np.errstate(divide="ignore"):
            self.eta_beta = (1.0 / (instance.cost + kernel.ETA_OFFSET)) ** p.beta
        nn_length = instance.tour_cost(nearest_neighbour(instance))
        self.tau = np.full((n, n), p.q / nn_length if 0 < nn_length < math.inf else p.q)
        self.choice = np.empty((n, n))
        self.tours = np.zeros((p.ants, self.k), dtype=np.int64)
        self.lengths = np.empty(p.ants)
        self.mark = np.zeros(self.k, dtype=np.int64)
        self.stamp = 0
        self.rng = seed_state(seed)
        self.search = LocalSearch(instance) if p.local_search else None
        if p.adaptive_rho:
            self.schedule = AdaptiveEvaporation(p.rho, p.n_ta, p.n_tb, p.iterations, p.stagnation_a, p.stagnation_b,
                                                p.stage2)
        else:
            self.schedule = FixedEvaporation(p.rho)
        # tau_floor only matters to the grid colony's own update; here MMAS's bounds clamp
        self.ranked = HighQualityDeposit(p.q, p.lam, p.weakening, p.weaken_after, floor=0.0)
        self.best_tour = None
        self.best_length = math.inf
        self.stagnant = 0

    def construct(self) -> int:
        """Walk every ant; polish the iteration's best (local_search); return its index."""
        p = self.p
        kernel.fill_choice(self.tau, self.eta_beta, p.alpha, self.choice)
        self.stamp = kernel.construct_tours(self.choice, self.instance.cost, self.instance.cluster, self.k, p.ants,
                                            p.q0, self.rng, self.mark, self.stamp, self.tours, self.lengths)
        if self.search is not None:
            # the ls_ants shortest tours, shortest first (stable: ties keep the ants' order)
            for a in np.argsort(self.lengths, kind="stable")[: p.ls_ants]:
                self.lengths[a] = self.search.run(self.tours[a])
        return int(np.argmin(self.lengths))

    def update(self, n: int, best: int) -> float:
        """Record the best, choose rho, evaporate, deposit and clamp; return rho."""
        p = self.p
        iteration_best = float(self.lengths[best])
        if self.best_tour is None or iteration_best < self.best_length:  # the first, even at inf
            self.best_length, self.best_tour, self.stagnant = iteration_best, self.tours[best].copy(), 0
        else:
            self.stagnant += 1
        worse = iteration_best > self.best_length
        rho = self.schedule.rho(n, self.stagnant, worse)
        self.tau *= 1.0 - rho
        # Q / L with L floored: a tour of zero transits (cells end where the next begins) is fine
        lengths = np.maximum(self.lengths, LENGTH_FLOOR)
        best_length = max(self.best_length, LENGTH_FLOOR)
        if p.high_quality:
            weaken = p.weakening and (n > p.weaken_after or worse)
            dtau = self.ranked.amounts(lengths, weaken)
            for a in range(p.ants):
                kernel.deposit_tour(self.tau, self.tours[a], self.k, rho * dtau[a])
            if weaken:
                kernel.deposit_tour(self.tau, self.best_tour, self.k, rho * p.q / best_length)
        else:
            kernel.deposit_tour(self.tau, self.tours[best], self.k, rho * p.q / lengths[best])
        low, high = tau_bounds(p.q, best_length, p.p_best, self.k, self.instance.n_nodes)
        kernel.settle(self.tau, low, high)
        return rho


def solve_aco(instance: GTSPInstance, seed: int | None = None, **params) -> OrderResult:
    """Order ``instance`` with the colony; ``params`` override :class:`ColonyParams` fields.

    Raises
    ------
    InvalidParameter
        For a bad seed or parameter (see :func:`make_params`).
    MapTooLarge
        When the dense matrices would not fit in memory (see :func:`check_memory`).

    Examples
    --------
    >>> from antpath.coverage.order.generate import random_instance
    >>> inst = random_instance(seed=5, n_clusters=5)
    >>> solve_aco(inst, seed=1).tour == solve_aco(inst, seed=1).tour
    True
    """

    p = make_params(**params)
    seed = check_seed(seed)
    if seed is None:
        seed = int(np.random.SeedSequence().entropy % (2**63))
    check_memory(instance, p)
    if instance.n_clusters == 1:  # the dock alone: no ant has a choice to make
        return OrderResult("aco", [0], instance.tour_cost([0]), 0.0, seed=seed, parameters=asdict(p))
    compile_seconds = ensure_compiled()
    t0 = time.perf_counter()
    run = ColonyRun(instance, p, seed)
    history = []
    for n in range(1, p.iterations + 1):
        best = run.construct()
        rho = run.update(n, best)
        history.append({"iteration": n, "best": float(run.lengths[best]), "best_so_far": run.best_length,
                        "rho": rho})
    seconds = time.perf_counter() - t0
    tour = run.best_tour.tolist()
    return OrderResult("aco", tour, instance.tour_cost(tour), seconds, seed=seed,
                       compile_seconds=compile_seconds, history=history, parameters=asdict(p))


def ensure_compiled() -> float:
    """Load (or compile) the colony's and the local search's kernels once; return the seconds.

    Raises
    ------
    Nothing of its own (numba's errors if the kernels cannot compile).

    Examples
    --------
    >>> from antpath.coverage.order.colony import ensure_compiled
    >>> ensure_compiled() >= 0.0
    True
    """
    return warm_once(__name__, _warm)


def _warm() -> None:
    """The warm-up: each kernel once on a tiny problem."""
    ensure_nn2opt_compiled()
    inst = GTSPInstance(cost=np.ones((3, 3)), cluster=np.array([0, 1, 2]))
    for alpha, q0 in ((1.0, 0.0), (2.0, 0.5)):
        p = make_params(ants=2, iterations=2, alpha=alpha, q0=q0)
        run = ColonyRun(inst, p, 1)
        run.update(1, run.construct())
        run.p = make_params(ants=2, iterations=2, high_quality=False)
        run.update(2, run.construct())
