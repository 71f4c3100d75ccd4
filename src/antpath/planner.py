"""`plan`: the one entry point that picks a planner by name and puts the truth beside it.

Examples
--------
>>> import antpath
>>> grid = antpath.load_map("demo20")
>>> r = antpath.plan(grid, algorithm="astar")
>>> r.found, round(r.length, 4) == round(r.optimal_length, 4)
(True, True)
"""

from __future__ import annotations

import math
import secrets
import time
import warnings
from collections.abc import Callable
from typing import Any

import numpy as np
from scipy import ndimage

from . import exact
from .aco.config import ColonyConfig, check_threads
from .aco.presets import PRESETS
from .errors import AntpathWarning, GoalOccupied, InvalidParameter, NoPath, StartOccupied
from .grid import Cell, GridMap, as_grid
from .result import PlanResult
from .smoothing import polyline_length, polyline_turns, smooth_path

#: exact planners by name; colony presets are added from :mod:`antpath.aco.presets`
EXACT_PLANNERS: dict[str, Callable[..., PlanResult]] = {
    "dijkstra": exact.dijkstra,
    "astar": exact.astar,
}


def colony_presets() -> dict[str, ColonyConfig]:
    """Colony presets by name (``aco``, ``tiaco``, ...), as :mod:`antpath.aco.presets` defines them."""
    return PRESETS


def algorithm_names() -> list[str]:
    return list(EXACT_PLANNERS) + list(colony_presets())


def resolve_seed(seed: Any) -> int:
    """The run's seed: ``seed`` checked, or a fresh one drawn once here when it is None.

    >>> resolve_seed(7)
    7

    Raises
    ------
    InvalidParameter
        When the seed is not a non-negative whole number.
    """
    if seed is None:
        return secrets.randbelow(2**31)  # printed and kept in result.seed, so the run can be repeated
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InvalidParameter(f"seed must be a non-negative whole number, got {seed!r}")
    return int(seed)


def _cell(value: Any, what: str) -> Cell:
    try:
        r, c = value
        if int(r) != r or int(c) != c:
            raise ValueError
        return int(r), int(c)
    except (TypeError, ValueError, OverflowError):
        raise InvalidParameter(f"{what} must be a (row, col) pair of integers, got {value!r}") from None


def _planner(algorithm: Any, parameters: dict[str, Any], on_iteration: Any) -> tuple[str, ColonyConfig | None]:
    """The planner's name and, for a colony, its configuration; every mismatch refused by name."""
    if not isinstance(algorithm, str):
        raise InvalidParameter(f"algorithm must be a name ({', '.join(algorithm_names())}), got {algorithm!r}")
    name = algorithm.lower()
    if name in EXACT_PLANNERS:
        if on_iteration is not None:
            raise InvalidParameter(f"{name} is exact: it has no iterations to report (on_iteration)")
        if parameters:
            raise InvalidParameter(f"{name} is exact and takes no colony parameters (got {', '.join(sorted(parameters))})")
        return name, None
    if name not in PRESETS:
        raise InvalidParameter(f"unknown algorithm {algorithm!r}; choose one of {', '.join(algorithm_names())}")
    return name, PRESETS[name].with_overrides(**parameters)


def _occupied_message(original: GridMap, grid: GridMap, what: str, cell: Cell, given: bool) -> str | None:
    """Why a blocked start or goal is blocked, and the nearest cell that is not (None: the plain message)."""
    free = ~grid.blocked
    nearest = ""
    if free.any():
        _, (rows, cols) = ndimage.distance_transform_edt(grid.blocked, return_indices=True)
        nearest = f"{int(rows[cell])},{int(cols[cell])}"
    r, c = cell
    if not original.blocked[r, c]:
        fix = f"the nearest cell clear of it is {nearest}" if nearest else "no cell is clear of it; use a smaller radius"
        return f"{what} {r},{c} is free but within the robot radius of an obstacle; {fix}"
    if not given:
        corner = "top-left" if what == "start" else "bottom-right"
        hint = f", e.g. the nearest free cell --{what} {nearest}" if nearest else ""
        return (f"the default {what} {r},{c} (the map's {corner} corner, used when no {what} is given) is inside "
                f"an obstacle; choose a free {what} with --{what} ROW,COL ({what}=(row, col) in Python){hint}")
    return None


def _endpoints(original: GridMap, grid: GridMap, start: Any, goal: Any) -> tuple[Cell, Cell]:
    """Start and goal (the corners by default), checked on the map the plan runs on."""
    default_start, default_goal = grid.corners
    given = {"start": start is not None, "goal": goal is not None}
    start = default_start if start is None else _cell(start, "start")
    goal = default_goal if goal is None else _cell(goal, "goal")
    try:
        grid.check_endpoints(start, goal)
    except (StartOccupied, GoalOccupied) as exc:
        what, cell = ("start", start) if isinstance(exc, StartOccupied) else ("goal", goal)
        message = _occupied_message(original, grid, what, cell, given[what])
        if message is None:
            raise
        raise type(exc)(message) from None
    return start, goal


def _map_and_endpoints(grid: Any, start: Any, goal: Any, robot_radius: Any, robot_radius_m: Any,
                       ) -> tuple[GridMap, Cell, Cell]:
    """The map the plan runs on (inflated by the radius, if any) and its checked start and goal."""
    original = grid = as_grid(grid)
    if robot_radius is not None or robot_radius_m is not None:
        grid = original.inflate(robot_radius, robot_radius_m=robot_radius_m)
    return (grid, *_endpoints(original, grid, start, goal))


CORNER_CUTTING_WITHOUT_DIAGONALS = ("corner cutting concerns diagonal moves, and connectivity 4 has none; "
                                    "drop --corner-cutting (corner_cutting=) or use connectivity 8")


def _rule(connectivity: Any, corner_cutting: Any) -> dict[str, Any]:
    if connectivity not in (4, 8) or isinstance(connectivity, bool):
        raise InvalidParameter(f"connectivity must be 4 or 8, got {connectivity!r}")
    if connectivity == 4 and corner_cutting:  # the command refuses it; a program iterating over rules is told
        warnings.warn(CORNER_CUTTING_WITHOUT_DIAGONALS, AntpathWarning, stacklevel=3)
    return dict(connectivity=int(connectivity), corner_cutting=bool(corner_cutting))


def _yardstick(grid: GridMap, start: Cell, goal: Cell, rule: dict[str, Any], result: PlanResult) -> bool:
    """Put the exact optimum beside a colony's result (one A*); return whether a path exists.

    A goal in another component is found out first by labelling the free cells (without
    corner cutting an 8-connected move rule reaches what straight moves reach), so A*
    never explores a whole map only to find nothing.
    """
    t0 = time.perf_counter()
    eight = rule["connectivity"] == 8 and rule["corner_cutting"]
    labels, _ = ndimage.label(~grid.blocked, structure=np.ones((3, 3)) if eight else None)
    if labels[start] != labels[goal]:
        result.optimal_length = None
        result.optimum_seconds = time.perf_counter() - t0
        return False
    truth = exact.astar(grid, start, goal, **rule)
    result.optimal_length = truth.length if truth.found else None
    result.optimum_seconds = time.perf_counter() - t0
    return truth.found


def _exact(grid: GridMap, start: Cell, goal: Cell, rule: dict[str, Any], name: str) -> tuple[PlanResult, bool]:
    """An exact planner's run, its own optimum; (result, whether a path exists)."""
    exact.check_memory(grid.n_cells, name)
    result = EXACT_PLANNERS[name](grid, start, goal, **rule)
    result.optimal_length = result.length if result.found else None
    return result, result.found


def _colony(grid: GridMap, start: Cell, goal: Cell, rule: dict[str, Any], config: ColonyConfig, seed: int,
            on_iteration: Any, optimum: bool, look: bool, threads: int = 1) -> tuple[PlanResult, bool | None]:
    """A colony run and, with ``optimum``, its yardstick; (result, whether a path exists).

    Without ``optimum`` a failed run leaves the answer unknown (None) unless ``look``
    asks for it (one A*, for ``raise_on_no_path``).
    """
    from .aco.colony import check_run_memory, run_colony

    check_run_memory(grid, config, threads)  # before anything runs: refuse what cannot run at all
    if optimum:
        exact.check_memory(grid.n_cells, "astar")
    result = run_colony(grid, start, goal, config, seed=seed, rule=rule, on_iteration=on_iteration, threads=threads)
    if not optimum:
        if result.found or not look:
            return result, True if result.found else None
        return result, exact.astar(grid, start, goal, **rule).found
    return result, _yardstick(grid, start, goal, rule, result)


def _smooth(result: PlanResult, grid: GridMap, rule: dict[str, Any], smooth: Any) -> None:
    """With ``smooth``, put the path shortened by line of sight beside the grid path."""
    if not isinstance(smooth, bool):
        raise InvalidParameter(f"smooth must be True or False, got {smooth!r}")
    if smooth and result.found:
        result.smoothed_path = smooth_path(grid.blocked, result.path, corner_cutting=rule["corner_cutting"])
        result.smoothed_length = polyline_length(result.smoothed_path)
        result.smoothed_turns = polyline_turns(result.smoothed_path)


def plan(
    grid: GridMap | Any,
    start: Cell | None = None,
    goal: Cell | None = None,
    *,
    algorithm: str = "astar",
    seed: int | None = None,
    connectivity: int = 8,
    corner_cutting: bool = False,
    robot_radius: float | None = None,
    robot_radius_m: float | None = None,
    raise_on_no_path: bool = False,
    on_iteration: Callable[..., None] | None = None,
    optimum: bool = True,
    threads: int = 1,
    smooth: bool = False,
    **parameters: Any,
) -> PlanResult:
    """Plan a path from ``start`` to ``goal`` (default: top-left to bottom-right corner).

    Parameters
    ----------
    grid : GridMap or array-like (a 2-D array or list of lists: True / nonzero = obstacle)
    algorithm : str
        ``dijkstra``, ``astar`` or a colony preset (``aco``, ``tiaco``, ``acs``, ``mmas``, ...).
    seed : int
        Colonies' seed (the same seed, the same result; default: drawn, in ``result.seed``).
    robot_radius, robot_radius_m : float
        Inflate obstacles by this radius in cells or metres before planning.
    raise_on_no_path : bool
        Raise :class:`antpath.errors.NoPath` instead of returning ``found=False``.
    on_iteration : callable
        Colonies: called with an :class:`antpath.aco.colony.IterationView` after each iteration.
    optimum : bool
        Colonies: the exact optimum beside the result (one A*, ``result.optimum_seconds``).
    threads : int
        Colonies: ants walked on this many threads (0: every core); the same result for any number.
    smooth : bool
        Also the path shortened by line of sight (:mod:`antpath.smoothing`): ``smoothed_path``,
        ``smoothed_length`` and ``smoothed_turns`` beside ``path``, ``length`` and ``turns``.
    **parameters
        Colony parameters (``ants``, ``iterations``, ``alpha``, ``beta``, ``rho``, ...).

    Returns
    -------
    PlanResult
        ``optimal_length``: the exact optimum (None: no path, or ``optimum=False``).

    Examples
    --------
    >>> r = plan([[0, 0, 0], [1, 1, 0], [0, 0, 0]], algorithm="dijkstra")
    >>> r.found, r.length == r.optimal_length, r.optimum_seconds
    (True, True, None)

    Raises
    ------
    OutsideMap, StartOccupied, GoalOccupied
        Start or goal outside the map or blocked (after inflation: with the nearest clear cell).
    InvalidParameter
        An unknown algorithm, a bad seed, thread count or colony parameter, colony parameters for an exact planner,
        a radius in cells and metres (or in metres without a resolution), corner cutting under connectivity 4.
    InvalidMap, MapTooLarge
        An array that is not a 2-D grid; a run or optimum that would not fit in memory (checked first).
    NoPath
        Only with ``raise_on_no_path=True``, when no path joins start and goal.
    """
    grid, start, goal = _map_and_endpoints(grid, start, goal, robot_radius, robot_radius_m)
    rule = _rule(connectivity, corner_cutting)
    name, config = _planner(algorithm, parameters, on_iteration)
    if config is None:
        result, exists = _exact(grid, start, goal, rule, name)
    else:  # threads: checked here, 0 (every core) resolved by the colony
        result, exists = _colony(grid, start, goal, rule, config, resolve_seed(seed), on_iteration, optimum,
                                 look=raise_on_no_path, threads=check_threads(threads))
    if not exists and raise_on_no_path:
        raise NoPath(f"no path joins start {start} and goal {goal} on this map")
    _smooth(result, grid, rule, smooth)
    if result.found and not math.isfinite(result.length):  # pragma: no cover - guard
        raise AssertionError("planner reported a path of infinite length")
    return result
