"""The one colony loop every preset shares: construct -> evaporate -> deposit -> record.

:func:`run_colony` validates once, allocates every buffer once, then per iteration
lets the kernel walk all ants (reading tau**alpha * eta**beta as they go),
asks the evaporation schedule for rho and the deposit rule for the pheromone update,
and records the iteration's statistics.

Set-up costs what the ants walk, not the size of the map: the buffers are allocated
zeroed (:func:`.buffers.lazy_zeros`: a big map's memory is mapped only where a walk writes), the heuristic and the
pheromone of a cell are formed the first time an ant stands on it (:mod:`.kernel`), and
what depends on the map alone (the neighbour table, the free cells) is built once per
map and kept for every later run on it.

``threads`` walks the ants of an iteration on that many numba threads. Each ant draws
from its own stream (seed, iteration, ant), and the pheromone update runs after all walks
in ant order, so a seed gives the same result, bit for bit, for any thread count. Threads
start only after an iteration whose walks entered :data:`PARALLEL_MIN_CELLS` cells (less
walking than that does not pay for starting and joining them). ACS's local update
(``local_xi > 0``) changes the pheromone between one ant and the next, so those colonies
always walk their ants one at a time.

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

import contextlib
import math
import os
import time
import weakref
from collections.abc import Callable, Iterator
from typing import Any, NamedTuple

import numba
import numpy as np

from ..errors import InvalidParameter
from ..grid import Cell, GridMap
from ..memory import budget_share, gib, require
from ..metrics import count_turns, octile, path_length
from ..result import PlanResult
from ..warmup import warm_once
from . import kernel
from .buffers import lazy_zeros
from .config import ColonyConfig, check_threads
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

#: bytes per cell of a run at most, walk buffers aside: tau and eta**beta (float64 x 8), the
#: neighbour table (int32 x 8), step costs (float64 x 8), epochs, heuristic flags and one
#: walker's taboo stamps; a bound, touched only where ants walk (benchmarks/scaling.py)
BYTES_PER_CELL = 850
#: bytes per cell for each walker (thread) beyond the first: its taboo stamps (int32)
BYTES_PER_WALKER_CELL = 4
#: bytes per walk slot: cell (int32) and move (int8), for every ant
BYTES_PER_WALK_SLOT = 5
#: an iteration walks its ants on threads only after one that entered this many cells:
#: about 1 ms of walking, against 20-50 us to start and join the threads each iteration
PARALLEL_MIN_CELLS = 20_000


def ensure_compiled(parallel: bool = False) -> float:
    """Load (or compile) the kernels once per process; return the seconds it took.

    ``parallel`` also loads the threaded walk kernel (compiled only for runs that use it).
    """
    seconds = warm_once(__name__, _warm)
    if parallel:
        seconds += warm_once(__name__ + ".parallel", _warm_parallel)
    return seconds


def _warm() -> None:
    """The warm-up: each kernel once on a tiny problem."""
    # pragma: no mutate start (a warm-up: what it runs changes only when the kernels compile, see docs/mutation.md)
    grid = GridMap(np.zeros((1, 2), dtype=bool))
    preset = ColonyConfig(ants=2, iterations=2, backtrack=True, q0=0.5, local_xi=0.1)
    for alpha in (1.0, 2.0):  # the walk has an alpha == 1 fast path: compile both types alike
        for deposit in ("all", "acs"):
            _run(grid, (0, 0), (0, 1), preset.with_overrides(alpha=alpha, deposit=deposit), 1, {})
    # pragma: no mutate end


def _warm_parallel() -> None:
    """The threaded walk kernel once, on two ants (called directly: so short a run would not start threads)."""
    # pragma: no mutate start (a warm-up, as _warm)
    # under GNU OpenMP (NUMBA_THREADING_LAYER=omp; antpath._threads picks a fork-safe layer
    # otherwise) threads that spin while they wait for the next iteration take a core from the
    # main thread's updates and from everyone else on a shared machine (twice the CPU, half the
    # speed measured here): threads that sleep instead, unless the environment says otherwise.
    # Read once, when the threads first start: now.
    os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
    grid = GridMap(np.zeros((1, 2), dtype=bool))
    colony = _setup(grid, (0, 0), (0, 1), ColonyConfig(ants=2, iterations=2), 1, {}, threads=2)
    kernel.construct_walks_parallel(colony.walk_map, colony.tau.lazy(), colony.walk_rule, colony.start, colony.goal,
                                    2, colony.seed_word, 1, colony.out)
    # pragma: no mutate end


def resolve_threads(threads: Any) -> int:
    """The number of threads a run may walk its ants on: ``threads``, or every core for 0.

    Every core is numba's thread pool (``NUMBA_NUM_THREADS``, the machine's cores by
    default); more threads than that are allowed (chunks of ants share the pool) and
    change nothing but speed.

    Examples
    --------
    >>> resolve_threads(1), resolve_threads(0) >= 1
    (1, True)

    Raises
    ------
    InvalidParameter
        When ``threads`` is not a whole number >= 0.
    """
    return check_threads(threads) or int(numba.config.NUMBA_NUM_THREADS)


def walkers(config: ColonyConfig, threads: int) -> int:
    """How many ants walk at once: ``threads`` (at most one per ant), 1 under ACS's local update."""
    if config.local_xi > 0:  # the next ant must see the previous ant's local update
        return 1
    return max(1, min(int(threads), config.ants))


@contextlib.contextmanager
def numba_threads(n: int) -> Iterator[None]:
    """numba's thread count set to ``n`` (within its pool) for the calling thread, then restored."""
    if n <= 1:
        yield
        return
    before = numba.get_num_threads()
    numba.set_num_threads(min(n, numba.config.NUMBA_NUM_THREADS))
    try:
        yield
    finally:
        numba.set_num_threads(before)


#: free cells per map, counted once per map (maps are immutable)
_FREE_CELLS: weakref.WeakKeyDictionary[GridMap, int] = weakref.WeakKeyDictionary()


def free_cells(grid: GridMap) -> int:
    """The number of free cells of ``grid``, counted on its first run and kept."""
    n = _FREE_CELLS.get(grid)
    if n is None:
        n = _FREE_CELLS[grid] = int((~grid.blocked).sum())
    return n


def seed_state(seed: int) -> np.ndarray:
    """The kernel's one-word generator state for a seed (never zero)."""
    word = np.random.SeedSequence(seed).generate_state(1, dtype=np.uint64)
    if word[0] == 0:  # xorshift's one fixed point
        word[0] = np.uint64(0x9E3779B97F4A7C15)
    return word


def check_memory(n_cells: int, ants: int, max_steps: int, walkers: int = 1) -> int:
    """Refuse up front a run that cannot fit in memory; return its bytes."""
    per_cell = BYTES_PER_CELL + (walkers - 1) * BYTES_PER_WALKER_CELL
    need = n_cells * per_cell + ants * (max_steps + 1) * BYTES_PER_WALK_SLOT
    require(need, lambda need, budget: (
        f"this run needs about {gib(need)} ({n_cells} cells x {per_cell} bytes "
        f"+ {ants} ants x {max_steps + 1} walk slots x {BYTES_PER_WALK_SLOT} bytes) but a run may use at most "
        f"{gib(budget)} ({budget_share()}); use a smaller map, fewer ants or a max_steps bound"))
    return need


def check_run_memory(grid: GridMap, config: ColonyConfig, threads: int = 1) -> int:
    """:func:`check_memory` for a run of ``config`` on ``grid`` (called before anything else)."""
    max_steps = config.max_steps or free_cells(grid)
    return check_memory(grid.n_cells, config.ants, max_steps, walkers(config, threads))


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
    threads: int = 1,
    **overrides: Any,
) -> PlanResult:
    """Run one colony from ``start`` to ``goal``; ``overrides`` change preset fields.

    ``rule`` holds the move rule (``connectivity``, ``corner_cutting``).
    ``on_iteration``, if given, is called after every iteration with an
    :class:`IterationView` (for animations); it does not change the run.
    ``threads`` walks each iteration's ants on that many threads (0: every core); the
    result is the same for any number.
    """
    config = preset.with_overrides(**overrides) if overrides else preset
    # the default seed is drawn once, in antpath.plan(); a direct caller names one
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InvalidParameter(f"seed must be a non-negative whole number, got {seed!r}")
    seed = int(seed)
    threads = resolve_threads(threads)
    compile_seconds = ensure_compiled(parallel=walkers(config, threads) > 1)
    result = _run(grid, start, goal, config, seed, rule or {}, on_iteration, threads)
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
    seed_word: np.uint64
    schedule: Any
    deposit_rule: Any
    walkers: int  # ants walked at once when an iteration is long enough (PARALLEL_MIN_CELLS)


class _Record:
    """The run's per-iteration statistics and its best walk so far."""

    NAMES = ("best", "best_so_far", "mean", "rho", "arrived", "deadlocked", "steps", "retreats")

    def __init__(self) -> None:
        self.series = {name: [] for name in self.NAMES}
        self.best: BestWalk | None = None
        self.best_length = math.inf
        self.first_best: int | None = None
        self.stagnant = 0  # iterations since the best so far last improved
        self.last_cells = 0  # cells the last iteration's walks entered (the threads' threshold)


def _setup(grid: GridMap, start: Cell, goal: Cell, config: ColonyConfig, seed: int, rule: dict,
           threads: int = 1, eager: bool = False) -> _Colony:
    """Allocate the run: heuristic, pheromone, rules, walk buffers (once, before iterating).

    Nothing here is O(cells) but what is kept per map: the buffers are zeroed lazily by the
    system and filled where ants walk. ``eager`` fills the heuristic and pheromone of every
    cell up front instead (the tests hold the two equal).
    """
    moves = grid.neighbours(rule.get("connectivity", 8), rule.get("corner_cutting", False)).cells
    n_cells = grid.n_cells
    n_free = free_cells(grid)
    max_steps = config.max_steps or n_free
    n_walkers = walkers(config, threads)
    check_memory(n_cells, config.ants, max_steps, n_walkers)
    g = grid.index(goal)
    heuristic = kernel.Heuristic(grid.width, g, float(config.beta), config.distance == "goal",
                                 bool(config.directional), config.direction_reading == "deviation")
    walk_map = kernel.WalkMap(moves, lazy_zeros((n_cells, 8)), lazy_zeros(n_cells, np.uint8), heuristic)
    tau0 = initial_pheromone(config, n_free, start, goal)
    tau = Pheromone(n_cells, config.iterations, tau0)
    if eager:
        kernel.fill_eta_beta(moves, heuristic, walk_map.eta_beta)
        walk_map.ready[:] = 1
        tau.touch_all()
    walk_rule = kernel.WalkRule(float(config.alpha), float(config.q0), bool(config.backtrack), float(config.local_xi),
                                float(tau0 if config.local_xi > 0 else 0.0), int(max_steps))
    ants = config.ants
    # lazy_zeros: pages no walk reaches are never touched (a long bound costs address space,
    # not memory), and each ant's row is its own (threads never write one cache line)
    out = kernel.WalkBuffers(
        lazy_zeros((ants, max_steps + 1), np.int32), lazy_zeros((ants, max_steps + 1), np.int8),
        np.zeros(ants, dtype=np.int64), np.zeros(ants, dtype=np.int64), np.zeros(ants, dtype=np.int64),
        np.zeros(ants, dtype=np.int8), np.zeros(ants, dtype=np.int64), lazy_zeros((n_walkers, n_cells), np.int32),
        np.empty(ants), np.empty(ants, dtype=np.int64),
    )
    schedule, deposit_rule = _rules(config)
    return _Colony(grid, config, grid.index(start), g, walk_map, walk_rule, tau, out, seed_state(seed)[0],
                   schedule, deposit_rule, n_walkers)


def _walk_kernel(colony: _Colony, last_cells: int) -> Callable[..., tuple[int, int, int, int, int]]:
    """Threads for this iteration's walks only if the last one walked enough to pay for them.

    Both kernels give the same walks, so the choice changes the time, never the result.
    """
    if colony.walkers > 1 and last_cells >= PARALLEL_MIN_CELLS:
        return kernel.construct_walks_parallel
    return kernel.construct_walks


def _iterate(colony: _Colony, n: int, record: _Record, on_iteration: Callable[[IterationView], None] | None) -> None:
    """Iteration ``n``: construct, evaporate and deposit, record."""
    tau, out, config = colony.tau, colony.out, colony.config
    construct = _walk_kernel(colony, record.last_cells)
    n_arrived, deadlocked, cells, retreats, k = construct(
        colony.walk_map, tau.lazy(), colony.walk_rule, colony.start, colony.goal, config.ants, colony.seed_word, n, out)
    record.last_cells = cells
    arrived = out.arrived[:n_arrived]
    lengths = out.metric  # inf where the ant did not arrive
    iteration_best = float(lengths[k]) if k >= 0 else math.inf
    if iteration_best < record.best_length:
        m = int(out.length[k])
        record.best = BestWalk(out.cells[k, :m].copy(), out.moves[k, :m].copy(), m, iteration_best)
        record.best_length, record.first_best, record.stagnant = iteration_best, n, 0
    else:
        record.stagnant += 1
    worse = n_arrived > 0 and iteration_best > record.best_length
    rho = colony.schedule.rho(n, record.stagnant, worse)
    walks = Walks(out.cells, out.moves, out.length, lengths, arrived)
    colony.deposit_rule.update(tau, walks, record.best, rho, n, worse)

    for name, value in (
        ("best", iteration_best), ("best_so_far", record.best_length),
        ("mean", float(lengths[arrived].mean()) if n_arrived else math.nan), ("rho", float(rho)),
        ("arrived", n_arrived), ("deadlocked", deadlocked),
        ("steps", cells - config.ants + 2 * retreats), ("retreats", retreats),
    ):
        record.series[name].append(value)
    if on_iteration is not None:
        # catching every cell up leaves the pheromone bit for bit as lazy settles would
        cell = colony.grid.cell
        walk = [cell(int(c)) for c in out.cells[k, : out.length[k]]] if k >= 0 else []
        so_far = [] if record.best is None else [cell(int(c)) for c in record.best.cells]
        on_iteration(IterationView(n, tau.current(), walk, so_far, rho))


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
    # the run's own lazy store: np.asarray(result.pheromone) brings every cell up to date when asked
    result.pheromone = colony.tau
    return result


def _run(grid: GridMap, start: Cell, goal: Cell, config: ColonyConfig, seed: int, rule: dict,
         on_iteration: Callable[[IterationView], None] | None = None, threads: int = 1,
         eager: bool = False) -> PlanResult:
    """The colony loop proper (arguments already validated): setup, iterate, result."""
    t0 = time.perf_counter()
    if grid.index(start) == grid.index(goal):
        check_run_memory(grid, config, threads)
        return _already_there(grid, start, config, seed, time.perf_counter() - t0)
    colony = _setup(grid, start, goal, config, seed, rule, threads, eager)
    record = _Record()
    with numba_threads(colony.walkers):
        for n in range(1, config.iterations + 1):
            _iterate(colony, n, record, on_iteration)
    return _result(colony, record, seed, time.perf_counter() - t0)
