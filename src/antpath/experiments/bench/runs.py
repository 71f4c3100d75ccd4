"""The benchmark's runs: one :class:`~antpath.experiments.campaign.RunSpec` per problem, variant and seed.

A *variant* is a planner under a label: ``astar``, ``tiaco``, or ``tiaco+backtrack``
(the same preset with ``backtrack=True``, the remedy for ants that deadlock in mazes and
rooms, which the paper's tabu rule simply drops). Asking for ``remedy="both"`` puts the
paper's plain rule and the remedy side by side for every colony preset.

Every spec is tagged with its scenario (``scen``, ``scen_index``, ``bucket``) and the
published optimum, so :func:`bench_row` can put the published number beside the exact
one computed here and the report can be drawn from the CSV alone.

A per-run time budget cannot stop a colony mid-run, so it caps the iterations instead:
the spec runs a short probe (:data:`PROBE_ITERATIONS` iterations), :func:`bench_row`
times it, and runs again with as many iterations as fit the budget
(:func:`budget_iterations`); the row records the iterations actually run.

Examples
--------
>>> [v.label for v in variants(["astar", "tiaco"], remedy="both")]
['astar', 'tiaco', 'tiaco+backtrack']
>>> budget_iterations(0.01, budget_seconds=0.5, max_iterations=80)
50
>>> published_agrees(3.0, 3.00000001, decimals=8), published_agrees(3.1, 3.0, decimals=8)
(True, False)
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from typing import Any, NamedTuple

from ...errors import InvalidParameter
from ...planner import algorithm_names, colony_presets
from ...result import PlanResult
from ..campaign import RunSpec, plan_spec, result_row
from .scenarios import BenchScenario

#: iterations of the timing probe behind --budget-seconds: enough to time a few hundred
#: walks, few enough to cost little beside the run it sizes
PROBE_ITERATIONS = 2
#: a published optimum printed with 8 decimals must match ours to this (absolute) ...
ABSOLUTE_TOLERANCE = 1e-4
#: ... and one printed with fewer (HOG2 2011 files: 6 significant digits) to this, relative
RELATIVE_TOLERANCE = 1e-5
#: the suffix of a colony variant run with the backtracking remedy
BACKTRACK_SUFFIX = "+backtrack"
REMEDIES = ("plain", "backtrack", "both")

#: the columns bench.csv leads with; the runner's own columns (colony parameters,
#: convergence, path) follow
LEADING_COLUMNS = (
    "key", "scen", "scen_index", "map", "map_name", "size", "bucket", "start", "goal",
    "algorithm", "label", "seed", "published_optimum", "optimal_length", "published_agrees",
    "found", "length", "gap", "seconds", "deadlock_share", "iterations", "iterations_run",
    "budget_seconds", "probe_seconds",
)


class BenchVariant(NamedTuple):
    """A planner under its report label, with the parameter overrides that make it."""

    label: str
    algorithm: str
    params: Mapping[str, Any]


def variants(
    algorithms: Sequence[str],
    remedy: str | None = None,
    colony_params: Mapping[str, Any] | None = None,
) -> list[BenchVariant]:
    """The variants for ``algorithms``; colony presets run plain, remedied or both.

    ``remedy=None`` runs each colony with ``colony_params`` as given (so
    ``backtrack=True`` there labels it ``+backtrack``); ``"plain"`` and ``"backtrack"``
    force the rule; ``"both"`` gives two variants per colony. Exact planners take no
    colony parameters and appear once.
    """
    colony_params = dict(colony_params or {})
    known = algorithm_names()
    colonies = colony_presets()
    if remedy is not None and remedy not in REMEDIES:
        raise InvalidParameter(f"--remedy must be one of {', '.join(REMEDIES)}, got {remedy!r}")
    if remedy is not None and "backtrack" in colony_params:
        raise InvalidParameter("give either --remedy or --backtrack/--no-backtrack, not both")
    out: list[BenchVariant] = []
    for name in dict.fromkeys(a.strip().lower() for a in algorithms if a.strip()):
        if name not in known:
            raise InvalidParameter(f"unknown algorithm {name!r}; choose from {', '.join(known)}")
        if name not in colonies:
            out.append(BenchVariant(name, name, {}))
            continue
        rules = {None: [colony_params.get("backtrack", False)], "plain": [False],
                 "backtrack": [True], "both": [False, True]}[remedy]
        for backtrack in rules:
            params = {k: v for k, v in colony_params.items() if k != "backtrack"}
            if backtrack:
                params["backtrack"] = True
            elif "backtrack" in colony_params or remedy is not None:
                # say it in the spec (and so the key) when it was asked for explicitly
                params["backtrack"] = False
            out.append(BenchVariant(name + (BACKTRACK_SUFFIX if backtrack else ""), name, params))
    if not out:
        raise InvalidParameter("--algorithms names no planner")
    return out


def budget_iterations(per_iteration_seconds: float, budget_seconds: float, max_iterations: int) -> int:
    """How many iterations fit the budget at the probed pace: at least 1, at most the cap.

    The probe's time per iteration includes the run's setup (heuristic, buffers), so
    the estimate errs long and the run fits; one iteration is always run, so a map whose
    single iteration outlasts the budget overruns it.
    """
    if budget_seconds <= 0:
        raise InvalidParameter(f"--budget-seconds must be > 0, got {budget_seconds}")
    if per_iteration_seconds <= 0 or not math.isfinite(per_iteration_seconds):
        return max_iterations
    fit = math.floor(budget_seconds / per_iteration_seconds)
    return max(1, min(max_iterations, fit))


def published_agrees(published: float, exact: float | None, decimals: int) -> bool:
    """Whether a published optimum matches ours within the file's print precision.

    Current MovingAI files print 8 decimals and match exact Dijkstra to ~1e-7, so
    anything past :data:`ABSOLUTE_TOLERANCE` is a real disagreement; older files print 6
    significant digits (an error of ~5e-4 on a length of 100), hence a relative
    tolerance for them. No path at all (``exact`` None) always disagrees.
    """
    if exact is None:
        return False
    tolerance = ABSOLUTE_TOLERANCE
    if decimals < 8:
        tolerance = max(tolerance, RELATIVE_TOLERANCE * abs(exact))
    return abs(published - exact) <= tolerance


def bench_specs(
    problems: Sequence[BenchScenario],
    bench_variants: Sequence[BenchVariant],
    seeds: Sequence[int],
    budget_seconds: float | None = None,
) -> list[RunSpec]:
    """One spec per problem, variant and seed (exact planners too: timing over seeds).

    Every spec carries the same tag names (empty where they do not apply), because
    every row of a campaign CSV must have the columns of the first.
    """
    if budget_seconds is not None and not (math.isfinite(budget_seconds) and budget_seconds > 0):
        # nan <= 0 is False: a NaN budget used to pass here and fail after rows were written
        raise InvalidParameter(f"--budget-seconds must be a positive number of seconds, got {budget_seconds:g}")
    colonies = colony_presets()
    specs = []
    for p in problems:
        s = p.scenario
        for v in bench_variants:
            params = dict(v.params)
            max_iterations: Any = ""
            if budget_seconds is not None and v.algorithm in colonies:
                max_iterations = int(params.get("iterations", colonies[v.algorithm].iterations))
                params["iterations"] = min(PROBE_ITERATIONS, max_iterations)
            tags = {
                "scen": str(p.scen),
                "scen_index": p.index,
                "bucket": s.bucket,
                "published_optimum": s.optimal,
                "published_decimals": s.decimals,
                "label": v.label,
                "budget_seconds": "" if budget_seconds is None or v.algorithm not in colonies else budget_seconds,
                "max_iterations": max_iterations,
            }
            for seed in seeds:
                specs.append(RunSpec(str(p.map_path), v.algorithm, seed=seed, start=s.start, goal=s.goal,
                                     params=params, tags=tags))
    return specs


def deadlock_share(result: PlanResult) -> float | str:
    """Deadlocked walks over all walks of a colony run; "" for an exact planner."""
    history = result.history or {}
    deadlocked = history.get("deadlocked")
    if not deadlocked:
        return ""
    ants = int(result.parameters.get("ants", 0)) or 1
    return sum(deadlocked) / (ants * len(deadlocked))


def _within_budget(spec: RunSpec, probe: PlanResult) -> tuple[PlanResult, float]:
    """The run that fits the spec's budget, sized from the probe ``probe``."""
    tags = spec.tag_dict
    probe_iterations = len((probe.history or {}).get("best") or []) or 1
    cap = budget_iterations(probe.seconds / probe_iterations, float(tags["budget_seconds"]),
                            int(tags["max_iterations"]))
    if cap == probe_iterations:  # the probe already is the run that fits
        return probe, probe.seconds
    sized = dataclasses.replace(spec, params={**spec.parameters, "iterations": cap})
    return plan_spec(sized), probe.seconds


def bench_row(spec: RunSpec, result: PlanResult) -> dict[str, Any]:
    """The runner's row plus the benchmark's columns (the ``row_fn`` of the campaign).

    Adds ``published_agrees`` (published optimum vs ``optimal_length``, ours),
    ``deadlock_share``, ``iterations_run`` and, under a budget, ``probe_seconds``; for a
    budgeted colony spec ``result`` is the probe and the sized run replaces it here.
    """
    tags = spec.tag_dict
    probe_seconds: Any = ""
    if tags.get("budget_seconds", "") != "":
        result, probe_seconds = _within_budget(spec, result)
    row = result_row(spec, result)
    history = result.history or {}
    row.update({
        "published_agrees": published_agrees(float(tags["published_optimum"]), result.optimal_length,
                                             int(tags["published_decimals"])),
        "deadlock_share": deadlock_share(result),
        "iterations_run": len(history["best"]) if history.get("best") else "",
        "probe_seconds": probe_seconds,
    })
    lead = {name: row[name] for name in LEADING_COLUMNS if name in row}
    return {**lead, **{k: v for k, v in row.items() if k not in lead}}
