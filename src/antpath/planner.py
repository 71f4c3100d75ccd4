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
from collections.abc import Callable
from typing import Any

import numpy as np

from . import exact
from .aco.config import ColonyConfig
from .aco.presets import PRESETS
from .errors import InvalidParameter, NoPath
from .grid import Cell, GridMap
from .result import PlanResult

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


def plan(
    grid: GridMap,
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
    **parameters: Any,
) -> PlanResult:
    """Plan a path from ``start`` to ``goal`` (default: top-left to bottom-right corner).

    Parameters
    ----------
    grid : GridMap
        The map (see :func:`antpath.load_map`).
    algorithm : str
        ``dijkstra``, ``astar`` or a colony preset (``aco``, ``tiaco``, ``acs``, ``mmas``, ...).
    seed : int
        Seed of the colony's random generator (ignored by exact planners). The same seed
        gives the same result, bit for bit; without one a fresh seed is drawn and returned
        in ``result.seed``.
    robot_radius, robot_radius_m : float
        Inflate obstacles by this radius in cells or metres before planning.
    raise_on_no_path : bool
        Raise :class:`antpath.errors.NoPath` instead of returning ``found=False``.
    on_iteration : callable
        Colony planners only: called after every iteration with an
        :class:`antpath.aco.colony.IterationView` (pheromone, walks, rho), for animations.
    **parameters
        Colony parameters (``ants``, ``iterations``, ``alpha``, ``beta``, ``rho``, ...).

    Returns
    -------
    PlanResult
        With ``optimal_length``, the exact optimum under the same move rule, always filled.

    Raises
    ------
    OutsideMap, StartOccupied, GoalOccupied
        When start or goal lies outside the map or in an obstacle (after inflation).
    InvalidParameter
        For an unknown algorithm, a bad seed or colony parameter, colony parameters given to
        an exact planner, or a robot radius given both in cells and metres.
    MapTooLarge
        When the run or the exact optimum would not fit in memory (checked before either).
    NoPath
        Only with ``raise_on_no_path=True``, when no path joins start and goal.
    """
    if robot_radius is not None or robot_radius_m is not None:
        grid = grid.inflate(robot_radius, robot_radius_m=robot_radius_m)
    default_start, default_goal = grid.corners
    start = default_start if start is None else _cell(start, "start")
    goal = default_goal if goal is None else _cell(goal, "goal")
    grid.check_endpoints(start, goal)
    rule = dict(connectivity=connectivity, corner_cutting=corner_cutting)
    name, config = _planner(algorithm, parameters, on_iteration)
    if config is not None:
        from .aco.colony import check_run_memory

        check_run_memory(grid, config)  # before the truth: refuse what cannot run at all
    exact.check_memory(grid.n_cells)
    truth = exact.dijkstra(grid, start, goal, **rule)
    if config is None:
        result = truth if name == "dijkstra" else EXACT_PLANNERS[name](grid, start, goal, **rule)
    else:
        from .aco.colony import run_colony

        result = run_colony(grid, start, goal, config, seed=resolve_seed(seed), rule=rule, on_iteration=on_iteration)
    result.optimal_length = truth.length if truth.found else None
    if not truth.found and raise_on_no_path:
        raise NoPath(f"no path joins start {start} and goal {goal} on this map")
    if result.found and not math.isfinite(result.length):  # pragma: no cover - guard
        raise AssertionError("planner reported a path of infinite length")
    return result
