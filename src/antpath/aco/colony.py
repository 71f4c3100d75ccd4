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
from ..memory import MEMORY_FRACTION, gib, require
from ..metrics import count_turns, octile, path_length
from ..result import PlanResult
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

_compiled = False


def ensure_compiled() -> float:
    """Load (or compile) the kernels once per process; return the seconds it took."""
    global _compiled
    if _compiled:
        return 0.0
    t0 = time.perf_counter()
    grid = GridMap(np.zeros((1, 2), dtype=bool))
    preset = ColonyConfig(ants=1, iterations=2, backtrack=True, q0=0.5, local_xi=0.1)
    for alpha in (1.0, 2.0):  # the walk has an alpha == 1 fast path: compile both types alike
        for deposit in ("all", "acs"):
            _run(grid, (0, 0), (0, 1), preset.with_overrides(alpha=alpha, deposit=deposit), 1, {})
    _compiled = True
    return time.perf_counter() - t0


def _readonly(a: np.ndarray) -> np.ndarray:
    b = a.view()
    b.setflags(write=False)
    return b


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
        f"+ {ants} ants x {max_steps + 1} walk slots x {BYTES_PER_WALK_SLOT} bytes) but the machine "
        f"has {gib(budget / MEMORY_FRACTION)}; use a smaller map, fewer ants or a max_steps bound"))
    return need


def check_run_memory(grid: GridMap, config: ColonyConfig) -> int:
    """:func:`check_memory` for a run of ``config`` on ``grid`` (called before anything else)."""
    max_steps = config.max_steps or int((~grid.blocked).sum())
    return check_memory(grid.n_cells, config.ants, max_steps)


def _rules(config: ColonyConfig, weaken_after: int):
    if config.evaporation == "adaptive":
        schedule = AdaptiveEvaporation(
            config.rho, config.n_ta, config.n_tb, config.iterations,
            config.stagnation_a, config.stagnation_b, config.stage2,
        )
    else:
        schedule = FixedEvaporation(config.rho)
    if config.deposit == "ranked":
        rule = HighQualityDeposit(config.q, config.lam, config.weakening, weaken_after, config.tau_floor)
    elif config.deposit == "acs":
        rule = ACSDeposit(config.q, config.tau_floor)
    elif config.deposit == "mmas":
        rule = MaxMinDeposit(config.q, config.rho, config.p_best, config.tau_floor)
    else:
        rule = AllAntsDeposit(config.q, config.tau_floor)
    return schedule, rule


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
    seed: int | None = None,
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
    if seed is None:
        seed = int(np.random.SeedSequence().entropy % (2**63))
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InvalidParameter(f"seed must be a non-negative whole number, got {seed!r}")
    seed = int(seed)
    compile_seconds = ensure_compiled()
    result = _run(grid, start, goal, config, seed, rule or {}, on_iteration)
    result.compile_seconds = compile_seconds
    return result


def _run(grid: GridMap, start: Cell, goal: Cell, config: ColonyConfig, seed: int, rule: dict,
         on_iteration: Callable[[IterationView], None] | None = None) -> PlanResult:
    """The colony loop proper (arguments already validated)."""
    t0 = time.perf_counter()
    table = grid.neighbours(rule.get("connectivity", 8), rule.get("corner_cutting", False))
    moves = table.cells
    n_cells = grid.n_cells
    n_free = int((~grid.blocked).sum())
    max_steps = config.max_steps or n_free
    check_memory(n_cells, config.ants, max_steps)
    s, g = grid.index(start), grid.index(goal)
    if s == g:
        return _already_there(grid, start, config, seed, time.perf_counter() - t0)

    eta_beta = np.empty((n_cells, 8))
    kernel.fill_eta_beta(moves, grid.width, g, config.beta, config.distance == "goal", config.directional,
                         config.direction_reading == "deviation", eta_beta)
    tau0 = initial_pheromone(config, n_free, start, goal)
    tau = Pheromone(n_cells, config.iterations, tau0)
    local_tau0 = tau0 if config.local_xi > 0 else 0.0

    ants, iterations = config.ants, config.iterations
    # np.empty: the kernel writes a walk before anything reads it, and pages no walk
    # reaches are never touched (a long bound costs address space, not memory)
    path_cells = np.empty((ants, max_steps + 1), dtype=np.int32)
    path_moves = np.empty((ants, max_steps + 1), dtype=np.int8)
    path_len = np.zeros(ants, dtype=np.int64)
    n_straight = np.zeros(ants, dtype=np.int64)
    n_diagonal = np.zeros(ants, dtype=np.int64)
    status = np.zeros(ants, dtype=np.int8)
    retreats = np.zeros(ants, dtype=np.int64)
    visited = np.zeros(n_cells, dtype=np.int64)
    rng_state = seed_state(seed)
    stamp = 0

    weaken_after = config.weaken_after or config.n_tb
    schedule, deposit_rule = _rules(config, weaken_after)
    history = {name: np.full(iterations, np.nan) for name in ("best", "best_so_far", "mean", "rho")}
    arrived_count = np.zeros(iterations, dtype=np.int64)
    deadlocked_count = np.zeros(iterations, dtype=np.int64)
    step_count = np.zeros(iterations, dtype=np.int64)
    retreat_count = np.zeros(iterations, dtype=np.int64)

    best: BestWalk | None = None
    best_length = math.inf
    first_best = None
    stagnant = 0
    lengths = np.empty(ants)
    for n in range(1, iterations + 1):
        stamp = kernel.construct_walks(
            moves, tau.tau, eta_beta, config.alpha, tau.epoch, tau.settles, tau.now,
            s, g, ants, max_steps, config.q0, config.backtrack, config.local_xi, local_tau0,
            rng_state, visited, stamp,
            path_cells, path_moves, path_len, n_straight, n_diagonal, status, retreats,
        )
        arrived = np.flatnonzero(status == kernel.ARRIVED)
        # the same sum as metrics.path_length, so reported lengths match the path bit for bit
        np.add(n_straight, n_diagonal * kernel.SQRT2, out=lengths)
        lengths[status != kernel.ARRIVED] = np.inf
        iteration_best = math.inf
        if len(arrived):
            k = int(arrived[np.argmin(lengths[arrived])])
            iteration_best = float(lengths[k])
            if iteration_best < best_length:
                m = int(path_len[k])
                best = BestWalk(path_cells[k, :m].copy(), path_moves[k, :m].copy(), m, iteration_best)
                best_length = iteration_best
                first_best = n
                stagnant = 0
            else:
                stagnant += 1
        else:
            stagnant += 1
        worse = len(arrived) > 0 and iteration_best > best_length
        rho = schedule.rho(n, stagnant, worse)
        walks = Walks(path_cells, path_moves, path_len, lengths, arrived)
        deposit_rule.update(tau, walks, best, rho, n, worse)

        i = n - 1
        history["best"][i] = iteration_best
        history["best_so_far"][i] = best_length
        history["mean"][i] = lengths[arrived].mean() if len(arrived) else math.nan
        history["rho"][i] = rho
        arrived_count[i] = len(arrived)
        deadlocked_count[i] = int((status == kernel.DEADLOCKED).sum())
        step_count[i] = int(path_len.sum()) - ants + 2 * int(retreats.sum())
        retreat_count[i] = int(retreats.sum())
        if on_iteration is not None:
            # catching every cell up leaves the pheromone bit for bit as lazy settles would
            walk = []
            if len(arrived):
                k = int(arrived[np.argmin(lengths[arrived])])
                walk = [grid.cell(int(c)) for c in path_cells[k, : path_len[k]]]
            so_far = [] if best is None else [grid.cell(int(c)) for c in best.cells]
            on_iteration(IterationView(n, tau.current(), walk, so_far, rho))
    seconds = time.perf_counter() - t0

    if best is None:
        path: list[Cell] = []
        length, turns = math.inf, 0
    else:
        path = [grid.cell(int(c)) for c in best.cells]
        length = path_length(path)
        turns = count_turns(path)
    result_history = {name: values.tolist() for name, values in history.items()}
    result_history["arrived"] = arrived_count.tolist()
    result_history["deadlocked"] = deadlocked_count.tolist()
    result_history["steps"] = step_count.tolist()
    result_history["retreats"] = retreat_count.tolist()
    result = PlanResult(
        algorithm=config.label,
        found=best is not None,
        path=path,
        length=length,
        turns=turns,
        seconds=seconds,
        seed=seed,
        resolution=grid.resolution,
        parameters=config.to_dict(),
        history=result_history,
        first_best_iteration=first_best,
    )
    result.pheromone = tau.current()
    return result
