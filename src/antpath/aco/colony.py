"""The one colony loop every preset shares: construct -> evaporate -> deposit -> record.

:func:`run_colony` validates once, allocates every buffer once, then per iteration
lets the kernel walk all ants (reading tau**alpha * eta**beta as they go),
asks the evaporation schedule for rho and the deposit rule for the pheromone update,
and records the iteration's statistics.

Examples
--------
>>> import antpath
>>> from antpath.aco.colony import run_colony
>>> from antpath.aco.presets import PRESETS
>>> grid = antpath.load_map("demo20")
>>> r = run_colony(grid, (0, 0), (19, 19), PRESETS["tiaco"], seed=1, iterations=5)
>>> r.found, len(r.history["best_so_far"])
(True, 5)
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np

from ..errors import InvalidParameter
from ..grid import Cell, GridMap
from ..memory import budget_share, gib, require
from ..metrics import count_turns, octile, path_length
from ..result import PlanResult
from ..warmup import warm_once
from . import kernel
from .config import ColonyConfig
from .pheromone import Pheromone
from .rules import (
    ACSDeposit,
    AdaptiveEvaporation,
    AllAntsDeposit,
    BestWalk,
    FixedEvaporation,
    HighQualityDeposit,
    MaxMinDeposit,
    Walks,
)

#: peak bytes per cell of a run, walk buffers aside: tau and eta**beta (float64 x 8), the
#: neighbour table (int32 x 8), step costs (float64 x 8), visited stamps and epochs, and
#: the heuristic's temporaries while it is built (benchmarks/scaling.py measures them)
BYTES_PER_CELL = 850
#: bytes per walk slot: cell (int32) and move (int8), for every ant
BYTES_PER_WALK_SLOT = 5

def ensure_compiled() -> float:
    """Load (or compile) the kernels once per process; return the seconds it took."""
    return warm_once(__name__, _warm)


def _warm() -> None:
    """The warm-up: each kernel once on a tiny problem."""
    # pragma: no mutate start (a warm-up: what it runs changes only when the kernels compile, see docs/mutation.md)
    grid = GridMap(np.zeros((1, 2), dtype=bool))
    preset = ColonyConfig(ants=1, iterations=2, backtrack=True, q0=0.5, local_xi=0.1)
    for alpha in (1.0, 2.0):  # the walk has an alpha == 1 fast path: compile both types alike
        for deposit in ("all", "acs"):
            _run(grid, (0, 0), (0, 1), preset.with_overrides(alpha=alpha, deposit=deposit), 1, {})
    # pragma: no mutate end


def seed_state(seed: int) -> np.ndarray:
    """The kernel's one-word generator state for a seed (never zero)."""
    word = np.random.SeedSequence(seed).generate_state(1, dtype=np.uint64)
    if word[0] == 0:  # xorshift's one fixed point
        word[0] = np.uint64(0x9E3779B97F4A7C15)
    return word


def check_memory(n_cells: int, ants: int, max_steps: int) -> int:
    """Refuse up front a run that cannot fit in memory; return its bytes."""
    need = n_cells * BYTES_PER_CELL + ants * (max_steps + 1) * BYTES_PER_WALK_SLOT
    require(need, lambda need, budget: (
        f"this run needs about {gib(need)} ({n_cells} cells x {BYTES_PER_CELL} bytes "
        f"+ {ants} ants x {max_steps + 1} walk slots x {BYTES_PER_WALK_SLOT} bytes) but a run may use at most "
        f"{gib(budget)} ({budget_share()}); use a smaller map, fewer ants or a max_steps bound"))
    return need


def check_run_memory(grid: GridMap, config: ColonyConfig) -> int:
    """:func:`check_memory` for a run of ``config`` on ``grid`` (called before anything else)."""
    max_steps = config.max_steps or int((~grid.blocked).sum())
    return check_memory(grid.n_cells, config.ants, max_steps)


#: evaporation name (ColonyConfig.evaporation) -> the schedule it builds
EVAPORATION_RULES: dict[str, Callable[[ColonyConfig], Any]] = {
    "fixed": lambda c: FixedEvaporation(c.rho),
    "adaptive": lambda c: AdaptiveEvaporation(
        c.rho, c.n_ta, c.n_tb, c.iterations, c.stagnation_a, c.stagnation_b, c.stage2),
}

#: deposit name (ColonyConfig.deposit) -> the update rule it builds
DEPOSIT_RULES: dict[str, Callable[[ColonyConfig], Any]] = {
    "all": lambda c: AllAntsDeposit(c.q, c.tau_floor),
    "ranked": lambda c: HighQualityDeposit(c.q, c.lam, c.weakening, c.weaken_after or c.n_tb, c.tau_floor),
    "acs": lambda c: ACSDeposit(c.q, c.tau_floor),
    "mmas": lambda c: MaxMinDeposit(c.q, c.rho, c.p_best, c.tau_floor),
}


def _rules(config: ColonyConfig):
    """The evaporation schedule and deposit rule the config names (names checked by ColonyConfig)."""
    return EVAPORATION_RULES[config.evaporation](config), DEPOSIT_RULES[config.deposit](config)


def initial_pheromone(config: ColonyConfig, n_free: int, start: Cell, goal: Cell) -> float:
    """Table 1's tau_0, or for ``initial_pheromone=0`` the classic automatic value.

    ACS: tau_0 = Q / (n_free * L_est) (Dorigo and Gambardella's 1 / (n L_nn));
    MMAS: tau_max estimate Q / (rho * L_est). L_est is the octile distance start-goal,
    a bound that needs no search.
    """
    if config.initial_pheromone > 0:
        return config.initial_pheromone
    estimate = max(octile(start, goal), 1.0)
    if config.deposit == "mmas":
        return config.q / (config.rho * estimate)
    return config.q / (max(n_free, 1) * estimate)


def _already_there(grid, start, config, seed, seconds) -> PlanResult:
    """start == goal: every ant stands on the goal; no walk, no update (Q / 0 is undefined)."""
    n = config.iterations
    history = {"best": [0.0] * n, "best_so_far": [0.0] * n, "mean": [0.0] * n, "rho": [config.rho] * n,
               "arrived": [config.ants] * n, "deadlocked": [0] * n, "steps": [0] * n,
               "retreats": [0] * n}
    return PlanResult(config.label, True, [start], 0.0, 0, seconds, seed=seed, resolution=grid.resolution,
                      parameters=config.to_dict(), history=history, first_best_iteration=1)


class IterationView(NamedTuple):
    """What ``on_iteration`` sees after iteration ``n``'s update (read, do not keep)."""

    n: int
    pheromone: np.ndarray  # (cells x 8), current; the live array: copy it to keep it
    walk: list  # this iteration's best walk, (row, col) cells; [] if no ant arrived
    best: list  # the best walk so far, (row, col) cells; [] if none yet
    rho: float


def run_colony(
    grid: GridMap,
    start: Cell,
    goal: Cell,
    preset: ColonyConfig,
    *,
    seed: int,
    rule: dict[str, Any] | None = None,
    on_iteration: Callable[[IterationView], None] | None = None,
    **overrides: Any,
) -> PlanResult:
    """Run one colony from ``start`` to ``goal``; ``overrides`` change preset fields.

    ``rule`` holds the move rule (``connectivity``, ``corner_cutting``).
    ``on_iteration``, if given, is called after every iteration with an
    :class:`IterationView` (for animations); it does not change the run.
    """
    config = preset.with_overrides(**overrides) if overrides else preset
    # the default seed is drawn once, in antpath.plan(); a direct caller names one
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InvalidParameter(f"seed must be a non-negative whole number, got {seed!r}")
    seed = int(seed)
    compile_seconds = ensure_compiled()
    result = _run(grid, start, goal, config, seed, rule or {}, on_iteration)
    result.compile_seconds = compile_seconds
    return result


class _Colony(NamedTuple):
    """Everything one run allocates once: the map, pheromone, rules and walk buffers."""

    grid: GridMap
    config: ColonyConfig
    start: int
    goal: int
    walk_map: kernel.WalkMap
    walk_rule: kernel.WalkRule
    tau: Pheromone
    out: kernel.WalkBuffers
    rng_state: np.ndarray
    schedule: Any
    deposit_rule: Any


class _Record:
    """The run's per-iteration statistics and its best walk so far."""

    NAMES = ("best", "best_so_far", "mean", "rho", "arrived", "deadlocked", "steps", "retreats")

    def __init__(self) -> None:
        self.series = {name: [] for name in self.NAMES}
        self.best: BestWalk | None = None
        self.best_length = math.inf
        self.first_best: int | None = None
        self.stagnant = 0  # iterations since the best so far last improved


def _setup(grid: GridMap, start: Cell, goal: Cell, config: ColonyConfig, seed: int, rule: dict) -> _Colony:
    """Allocate the run: heuristic, pheromone, rules, walk buffers (once, before iterating)."""
    moves = grid.neighbours(rule.get("connectivity", 8), rule.get("corner_cutting", False)).cells
    n_cells = grid.n_cells
    n_free = int((~grid.blocked).sum())
    max_steps = config.max_steps or n_free
    check_memory(n_cells, config.ants, max_steps)
    g = grid.index(goal)
    eta_beta = np.empty((n_cells, 8))
    kernel.fill_eta_beta(moves, grid.width, g, config.beta, config.distance == "goal", config.directional,
                         config.direction_reading == "deviation", eta_beta)
    tau0 = initial_pheromone(config, n_free, start, goal)
    walk_rule = kernel.WalkRule(float(config.alpha), float(config.q0), bool(config.backtrack), float(config.local_xi),
                                float(tau0 if config.local_xi > 0 else 0.0), int(max_steps))
    ants = config.ants
    # np.empty: the kernel writes a walk before anything reads it, and pages no walk
    # reaches are never touched (a long bound costs address space, not memory)
    out = kernel.WalkBuffers(
        np.empty((ants, max_steps + 1), dtype=np.int32), np.empty((ants, max_steps + 1), dtype=np.int8),
        np.zeros(ants, dtype=np.int64), np.zeros(ants, dtype=np.int64), np.zeros(ants, dtype=np.int64),
        np.zeros(ants, dtype=np.int8), np.zeros(ants, dtype=np.int64), np.zeros(n_cells, dtype=np.int64),
    )
    schedule, deposit_rule = _rules(config)
    return _Colony(grid, config, grid.index(start), g, kernel.WalkMap(moves, eta_beta), walk_rule,
                   Pheromone(n_cells, config.iterations, tau0), out, seed_state(seed), schedule, deposit_rule)


def _iterate(colony: _Colony, n: int, stamp: int, record: _Record, lengths: np.ndarray,
             on_iteration: Callable[[IterationView], None] | None) -> int:
    """Iteration ``n``: construct, evaporate and deposit, record; returns the next ant stamp."""
    tau, out, config = colony.tau, colony.out, colony.config
    lazy = kernel.LazyTau(tau.tau, tau.epoch, tau.settles, tau.now)
    stamp = kernel.construct_walks(colony.walk_map, lazy, colony.walk_rule, colony.start, colony.goal,
                                   config.ants, colony.rng_state, out, stamp)
    arrived = np.flatnonzero(out.status == kernel.ARRIVED)
    # the same sum as metrics.path_length, so reported lengths match the path bit for bit
    np.add(out.n_straight, out.n_diagonal * kernel.SQRT2, out=lengths)
    lengths[out.status != kernel.ARRIVED] = np.inf
    iteration_best, k = math.inf, -1
    if len(arrived):
        k = int(arrived[np.argmin(lengths[arrived])])
        iteration_best = float(lengths[k])
    if iteration_best < record.best_length:
        m = int(out.length[k])
        record.best = BestWalk(out.cells[k, :m].copy(), out.moves[k, :m].copy(), m, iteration_best)
        record.best_length, record.first_best, record.stagnant = iteration_best, n, 0
    else:
        record.stagnant += 1
    worse = len(arrived) > 0 and iteration_best > record.best_length
    rho = colony.schedule.rho(n, record.stagnant, worse)
    walks = Walks(out.cells, out.moves, out.length, lengths, arrived)
    colony.deposit_rule.update(tau, walks, record.best, rho, n, worse)

    retreats = int(out.retreats.sum())
    for name, value in (
        ("best", iteration_best), ("best_so_far", record.best_length),
        ("mean", float(lengths[arrived].mean()) if len(arrived) else math.nan), ("rho", float(rho)),
        ("arrived", len(arrived)), ("deadlocked", int((out.status == kernel.DEADLOCKED).sum())),
        ("steps", int(out.length.sum()) - config.ants + 2 * retreats), ("retreats", retreats),
    ):
        record.series[name].append(value)
    if on_iteration is not None:
        # catching every cell up leaves the pheromone bit for bit as lazy settles would
        cell = colony.grid.cell
        walk = [cell(int(c)) for c in out.cells[k, : out.length[k]]] if k >= 0 else []
        so_far = [] if record.best is None else [cell(int(c)) for c in record.best.cells]
        on_iteration(IterationView(n, tau.current(), walk, so_far, rho))
    return stamp


def _result(colony: _Colony, record: _Record, seed: int, seconds: float) -> PlanResult:
    """The run's PlanResult: the best walk as cells, its length and turns, the history."""
    grid, config = colony.grid, colony.config
    path: list[Cell] = [] if record.best is None else [grid.cell(int(c)) for c in record.best.cells]
    result = PlanResult(
        algorithm=config.label,
        found=record.best is not None,
        path=path,
        length=path_length(path) if path else math.inf,
        turns=count_turns(path) if path else 0,
        seconds=seconds,
        seed=seed,
        resolution=grid.resolution,
        parameters=config.to_dict(),
        history={name: list(values) for name, values in record.series.items()},
        first_best_iteration=record.first_best,
    )
    result.pheromone = colony.tau.current()
    return result


def _run(grid: GridMap, start: Cell, goal: Cell, config: ColonyConfig, seed: int, rule: dict,
         on_iteration: Callable[[IterationView], None] | None = None) -> PlanResult:
    """The colony loop proper (arguments already validated): setup, iterate, result."""
    t0 = time.perf_counter()
    if grid.index(start) == grid.index(goal):
        check_memory(grid.n_cells, config.ants, config.max_steps or int((~grid.blocked).sum()))
        return _already_there(grid, start, config, seed, time.perf_counter() - t0)
    colony = _setup(grid, start, goal, config, seed, rule)
    record = _Record()
    lengths = np.empty(config.ants)
    stamp = 0
    for n in range(1, config.iterations + 1):
        stamp = _iterate(colony, n, stamp, record, lengths, on_iteration)
    return _result(colony, record, seed, time.perf_counter() - t0)
