"""Automatic configuration of a colony preset on training maps, judged on held-out maps.

The way ACO parameters are tuned in the literature (irace, ParamILS), here with optuna's
TPE sampler: every trial draws a configuration from :data:`SPACE`, runs it on every
*training* problem with seeds 0..S-1, and scores it with the stated objective

    objective = mean over runs of (gap + PENALTY * [run misses the optimum])

where gap = length / optimum - 1 (a run that finds no path counts :data:`NO_PATH_GAP`)
and PENALTY = 0.05, at a fixed budget of ants x iterations walks (Table 1: 50 x 80 =
4000; a trial's iterations = budget // ants, and nTa, nTb keep Table 1's proportions of
the iterations, 1/4 and 3/4). Lower is better; 0 means every seed at the optimum.

The *test* problems never enter a trial (``trials.csv`` records every run of every
trial, so this can be checked, and the tests do). After the study, the best
configuration is written as ``tuned.toml`` (``antpath plan --algorithm PRESET --config
tuned.toml`` reads it) and evaluated on the test problems beside every preset at Table 1,
with the statistics of ``antpath reproduce`` (one-sided Mann-Whitney, Holm). A tuned
configuration never becomes a default.

A problem is named by a string: ``random:SEED:SIZE:DENSITY`` (a generated square map,
corner to corner, written into the output folder), a MovingAI ``.scen`` file (its middle
problem of optimal length in [30, 40)), or any map file or bundled name (corner to
corner).

Examples
--------
>>> from antpath.experiments.tune import objective_term
>>> objective_term({"found": "True", "length": "10.5", "optimal_length": "10", "gap": "0.05"})
0.1
>>> objective_term({"found": "True", "length": "10", "optimal_length": "10", "gap": "0"})
0.0
"""

from __future__ import annotations

import math
import os
import shlex
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..aco.presets import PRESETS
from ..errors import CampaignError, InvalidParameter, MissingExtra, OutputExists
from ..grid import Cell, GridMap
from ..io.bundled import shared_benchmarks
from .campaign import (
    CampaignSummary,
    Progress,
    RowWriter,
    RunSpec,
    execute,
    hold_folder,
    load_cached,
    read_rows,
    run_campaign,
    trim_partial_line,
    worker_pool,
)
from .orphans import sigterm_as_interrupt, stop_pool
from .sweep import MARKER, OPTIMUM_TOLERANCE, check_ours, markdown_table, output_folder

DEFAULT_OUT = Path("antpath-out") / "tune"
#: Table 1's budget: 50 ants x 80 iterations
DEFAULT_BUDGET = 4000
PENALTY = 0.05
NO_PATH_GAP = 1.0
#: a .scen file gives its middle problem whose optimal length lies in this range
SCEN_LENGTHS = (30.0, 40.0)
STUDY_NAME = "antpath-tune"
#: parameter -> ("float", low, high) or ("categorical", choices); everything else is the preset's
SPACE: dict[str, tuple] = {
    "ants": ("categorical", (10, 20, 25, 40, 50, 80, 100)),
    "alpha": ("float", 0.5, 3.0),
    "beta": ("float", 1.0, 12.0),
    "rho": ("float", 0.05, 0.95),
    "lam": ("float", 0.1, 1.0),
    "q0": ("float", 0.0, 0.9),
    "distance": ("categorical", ("goal", "step")),
    "evaporation": ("categorical", ("fixed", "adaptive")),
}
_GENERATED_TRAIN = ("random:1:20:0.25", "random:2:25:0.25", "random:3:30:0.25", "random:4:30:0.3")
_GENERATED_TEST = ("random:101:20:0.25", "random:102:25:0.25", "random:103:30:0.25", "random:104:30:0.3")
_MOVINGAI_TRAIN = ("random-32-32-10-even-1.scen", "room-32-32-4-even-1.scen", "maze-32-32-2-even-1.scen")
_MOVINGAI_TEST = ("random-64-64-10-even-1.scen", "den312d-even-1.scen", "warehouse-10-20-10-2-1-even-1.scen")


# -- problems -------------------------------------------------------------------------
@dataclass(frozen=True)
class Problem:
    """One start-goal problem on one map file; ``label`` names it in the reports."""

    label: str
    map: str
    start: Cell | None = None
    goal: Cell | None = None

    def spec(self, algorithm: str, seed: int, params: Mapping[str, Any], tags: Mapping[str, Any]) -> RunSpec:
        return RunSpec(self.map, algorithm, seed=seed, start=self.start, goal=self.goal, params=params,
                       tags={"problem": self.label, **tags})


def default_entries() -> tuple[list[str], list[str]]:
    """The default training and test problems: generated maps, and MovingAI ones when present.

    Examples
    --------
    >>> train, test = default_entries()
    >>> train[0], test[0]
    ('random:1:20:0.25', 'random:101:20:0.25')

    Raises
    ------
    Nothing: the MovingAI problems are left out when ../shared/benchmarks is absent.
    """
    train, test = list(_GENERATED_TRAIN), list(_GENERATED_TEST)
    mapf = shared_benchmarks("movingai", "mapf")
    if mapf is not None:
        train += [str(mapf / n) for n in _MOVINGAI_TRAIN if (mapf / n).is_file()]
        test += [str(mapf / n) for n in _MOVINGAI_TEST if (mapf / n).is_file()]
    return train, test


def generated_map(seed: int, size: int, density: float) -> GridMap:
    """A size x size map with each cell blocked with probability ``density``, corners joined.

    Deterministic in (seed, size, density); draws again (seed, 1), (seed, 2), ... until
    the corners are free and joined under the default move rule.

    Examples
    --------
    >>> g = generated_map(1, 20, 0.25)
    >>> g.shape, round(float(g.blocked.mean()), 2)
    ((20, 20), 0.25)

    Raises
    ------
    InvalidParameter
        When size or density are out of range, or 100 draws give no joined corners.
    """
    from ..exact import dijkstra

    if not (4 <= size <= 512 and 0 <= density < 0.6):
        raise InvalidParameter(f"random:SEED:SIZE:DENSITY needs 4 <= SIZE <= 512 and 0 <= DENSITY < 0.6, "
                               f"got {size}, {density}")
    for attempt in range(100):
        rng = np.random.default_rng([seed, attempt])
        blocked = rng.random((size, size)) < density
        blocked[0, 0] = blocked[-1, -1] = False
        grid = GridMap(blocked, name=f"random-{seed}-{size}-{density:g}")
        start, goal = grid.corners
        if dijkstra(grid, start, goal).found:
            return grid
    raise InvalidParameter(f"random:{seed}:{size}:{density:g}: no map with joined corners in 100 draws")


def scenario_problem(scen: str | os.PathLike) -> Problem:
    """The middle problem of a MovingAI ``.scen`` file whose optimal length is in :data:`SCEN_LENGTHS`.

    Examples
    --------
    >>> p = scenario_problem(shared_benchmarks("movingai", "mapf") / "random-32-32-10-even-1.scen")  # doctest: +SKIP
    >>> p.label  # doctest: +SKIP
    'random-32-32-10#22'

    Raises
    ------
    InvalidParameter
        When the file has no problem in that range.
    MapNotFound
        When the file or its map is missing.
    """
    from ..io.movingai import read_scen, scen_map_path

    scen = Path(scen)
    problems = read_scen(scen)
    low, high = SCEN_LENGTHS
    inside = [i for i, s in enumerate(problems) if low <= s.optimal < high]
    if not inside:
        raise InvalidParameter(f"{scen}: no problem of optimal length in [{low:g}, {high:g})")
    i = inside[len(inside) // 2]
    s = problems[i]
    map_path = scen_map_path(scen, s)
    return Problem(f"{map_path.stem}#{i}", str(map_path), s.start, s.goal)


def parse_problem(entry: str, maps_dir: Path) -> Problem:
    """A problem named by ``entry`` (see the module docstring); generated maps go to ``maps_dir``.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> p = parse_problem("random:3:20:0.2", pathlib.Path(tempfile.mkdtemp()))
    >>> p.label, pathlib.Path(p.map).name
    ('random-3-20-0.2', 'random-3-20-0.2.txt')

    Raises
    ------
    InvalidParameter
        A malformed ``random:`` entry or a .scen file without a problem in range.
    MapNotFound, InvalidMap
        A map that is missing or unreadable.
    OutputExists
        A file in ``maps_dir`` has the generated map's name but other cells.
    """
    from ..io import save_map

    if entry.startswith("random:"):
        try:
            _, seed, size, density = entry.split(":")
            numbers = int(seed), int(size), float(density)
        except ValueError:
            raise InvalidParameter(f"{entry}: write random:SEED:SIZE:DENSITY, e.g. random:1:30:0.25") from None
        grid = generated_map(*numbers)
        path = maps_dir / f"{grid.name}.txt"
        if not path.exists():
            maps_dir.mkdir(parents=True, exist_ok=True)
            save_map(grid, path)
        elif not np.array_equal(load_cached(str(path)).blocked, grid.blocked):
            # never run (or replace) a file of that name that is not this generated map
            raise OutputExists(f"{path} exists and is not the map {entry} generates; move it or choose another --out")
        return Problem(grid.name, str(path))
    if entry.endswith(".scen"):
        return scenario_problem(entry)
    from .paper.report import map_label

    load_cached(entry)  # missing or unreadable: fails here
    return Problem(map_label(entry), entry)


def split(train: Sequence[str], test: Sequence[str], maps_dir: Path) -> tuple[list[Problem], list[Problem]]:
    """Training and test problems, checked disjoint (no test problem is a training one).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> split(["demo20"], ["demo20"], pathlib.Path(tempfile.mkdtemp()))
    Traceback (most recent call last):
    ...
    antpath.errors.InvalidParameter: demo20 is both a training and a test problem; the test set must be held out

    Raises
    ------
    InvalidParameter
        When a set is empty or a problem (map, start, goal) is in both.
    """
    if not train or not test:
        raise InvalidParameter("tune needs at least one training and one test problem")
    train_p = [parse_problem(e, maps_dir) for e in train]
    test_p = [parse_problem(e, maps_dir) for e in test]
    def where(p: Problem) -> tuple:
        return (os.path.realpath(p.map) if os.path.exists(p.map) else p.map, p.start, p.goal)
    seen = {where(p): p for p in train_p}
    for p in test_p:
        if where(p) in seen:
            raise InvalidParameter(f"{p.label} is both a training and a test problem; the test set must be held out")
    return train_p, test_p


# -- the objective --------------------------------------------------------------------
def at_optimum(row: Mapping[str, str]) -> bool:
    """Whether a CSV row's best length equals its exact optimum (within the tolerance).

    Examples
    --------
    >>> at_optimum({"found": "True", "length": "10.0", "optimal_length": "10.0"})
    True

    Raises
    ------
    KeyError
        When a found row has no ``optimal_length``.
    """
    if row.get("found") != "True" or row.get("length", "") in ("", None):
        return False
    return float(row["length"]) <= float(row["optimal_length"]) * (1 + OPTIMUM_TOLERANCE)


def objective_term(row: Mapping[str, str]) -> float:
    """One run's share of the objective: its gap (or NO_PATH_GAP) plus PENALTY if off the optimum.

    Examples
    --------
    >>> objective_term({"found": "False", "length": "", "optimal_length": "10", "gap": ""})
    1.05

    Raises
    ------
    KeyError
        When the row lacks ``found``.
    """
    gap = float(row["gap"]) if row["found"] == "True" and row.get("gap", "") != "" else NO_PATH_GAP
    return round(gap + (0.0 if at_optimum(row) else PENALTY), 12)


def suggest(trial: Any, budget: int) -> dict[str, Any]:
    """A trial's colony parameters drawn from :data:`SPACE`, at ``budget`` ant walks.

    Examples
    --------
    >>> import optuna
    >>> t = optuna.trial.FixedTrial({"ants": 50, "alpha": 1.0, "beta": 7.0, "rho": 0.6, "lam": 0.7,
    ...                              "q0": 0.0, "distance": "goal", "evaporation": "adaptive"})
    >>> p = suggest(t, 4000)
    >>> p["iterations"], p["n_ta"], p["n_tb"]
    (80, 20, 60)

    Raises
    ------
    InvalidParameter
        When the budget is below one walk per ant of the smallest colony.
    """
    params: dict[str, Any] = {}
    for name, spec in SPACE.items():
        if spec[0] == "float":
            params[name] = trial.suggest_float(name, spec[1], spec[2])
        elif name == "ants":
            params[name] = trial.suggest_categorical(name, ant_choices(budget))
        else:
            params[name] = trial.suggest_categorical(name, list(spec[1]))
    return with_budget(params, budget)


def ant_choices(budget: int) -> list[int]:
    """The colony sizes of :data:`SPACE` that get at least one iteration from ``budget`` walks.

    Examples
    --------
    >>> ant_choices(40)
    [10, 20, 25, 40]

    Raises
    ------
    InvalidParameter
        When not even the smallest colony fits the budget.
    """
    choices = [a for a in SPACE["ants"][1] if a <= budget]
    if not choices:
        raise InvalidParameter(f"--budget {budget} is below one iteration of the smallest colony "
                               f"({min(SPACE['ants'][1])} ants)")
    return choices


def with_budget(params: Mapping[str, Any], budget: int) -> dict[str, Any]:
    """``params`` with iterations = budget // ants and Table 1's nTa, nTb proportions (1/4, 3/4).

    Examples
    --------
    >>> with_budget({"ants": 40}, 4000)
    {'ants': 40, 'iterations': 100, 'n_ta': 25, 'n_tb': 75}

    Raises
    ------
    InvalidParameter
        When the budget gives the colony no iteration.
    """
    ants = int(params["ants"])
    iterations = budget // ants
    if iterations < 1:
        raise InvalidParameter(f"--budget {budget} is below one iteration of {ants} ants")
    n_tb = max(1, round(iterations * 0.75))
    return {**params, "iterations": iterations, "n_ta": max(1, min(n_tb, round(iterations * 0.25))), "n_tb": n_tb}


TRIAL_COLUMNS = ("key", "trial", "problem", "map", "algorithm", "seed", "found", "length", "optimal_length",
                 "gap", "at_optimum", "term", "first_best_iteration", "seconds")


def trial_row(spec: RunSpec, result: Any) -> dict[str, Any]:
    """One trial run as a row of ``trials.csv`` (the ``row_fn`` of the trial runs).

    Examples
    --------
    >>> from antpath.experiments.campaign import execute
    >>> spec = Problem("demo20", "demo20").spec("tiaco", 0, {"ants": 5, "iterations": 5}, {"trial": 0})
    >>> row = execute(spec, trial_row)
    >>> row["trial"], row["problem"], row["seed"]
    (0, 'demo20', 0)

    Raises
    ------
    KeyError
        When the spec has no ``trial`` or ``problem`` tag.
    """
    row = {"key": spec.key, "trial": spec.tag_dict["trial"], "problem": spec.tag_dict["problem"],
           "map": spec.map, "algorithm": spec.algorithm, "seed": spec.seed, "found": str(result.found),
           "length": repr(result.length) if result.found else "",
           "optimal_length": "" if result.optimal_length is None else repr(result.optimal_length),
           "gap": "" if result.gap is None else repr(result.gap),
           "first_best_iteration": "" if result.first_best_iteration is None else result.first_best_iteration,
           "seconds": result.seconds}
    row["at_optimum"] = at_optimum(row)
    row["term"] = objective_term(row)
    return {c: row[c] for c in TRIAL_COLUMNS}


# -- running the trials ---------------------------------------------------------------
class TrialRunner:
    """Runs one trial's specs in this process or on a pool kept for the whole study."""

    def __init__(self, jobs: int = 1) -> None:
        # workers close the folder lock they inherit and end with this process (campaign.worker_pool)
        self.pool = worker_pool(jobs) if jobs > 1 else None

    def __call__(self, specs: Sequence[RunSpec]) -> list[dict[str, Any]]:
        if self.pool is None:
            return [execute(s, trial_row) for s in specs]
        return list(self.pool.map(execute, specs, [trial_row] * len(specs)))

    def close(self) -> None:
        if self.pool is not None:
            self.pool.shutdown(cancel_futures=True)
            self.pool = None

    def stop(self) -> None:
        """End the workers now (Ctrl-C, SIGTERM, a failed run): the trial in flight is dropped."""
        if self.pool is not None:
            stop_pool(self.pool)
            self.pool = None


class _TrialProgress(Progress):
    def line(self) -> str:
        return super().line().replace(" runs,", " trials,")


def import_optuna() -> Any:
    """The optuna module, imported only here (it is the ``tune`` extra, not a dependency).

    Examples
    --------
    >>> import_optuna().__name__
    'optuna'

    Raises
    ------
    MissingExtra
        When optuna is not installed; the message names ``pip install 'antpath[tune]'``.
    """
    try:
        import optuna
    except ImportError:  # not installed, or blocked (sys.modules["optuna"] = None)
        raise MissingExtra("antpath tune needs optuna, which is not installed; install the tune extra: "
                           "pip install 'antpath[tune]'") from None
    return optuna


def open_study(path: Path, seed: int, resume: bool) -> Any:
    """The optuna study in the journal file ``path`` (TPE, seeded); resumed when asked.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> study = open_study(pathlib.Path(tempfile.mkdtemp()) / "study.journal", seed=0, resume=False)
    >>> study.study_name, len(study.trials)
    ('antpath-tune', 0)

    Raises
    ------
    optuna.exceptions.DuplicatedStudyError
        When the file holds a study and ``resume`` is False.
    MissingExtra
        When optuna is not installed.
    """
    optuna = import_optuna()
    from optuna.storages import JournalStorage
    from optuna.storages.journal import JournalFileBackend

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    storage = JournalStorage(JournalFileBackend(str(path)))
    sampler = optuna.samplers.TPESampler(seed=seed)
    study = optuna.create_study(study_name=STUDY_NAME, storage=storage, sampler=sampler, direction="minimize",
                                load_if_exists=resume)
    if study.trials:
        # a resumed study needs a fresh random stream, or it would redraw its first trials;
        # seeded by the history's length, so a resume is as reproducible as a fresh start
        study.sampler = optuna.samplers.TPESampler(seed=seed + len(study.trials))
    return study


def completed(study: Any) -> list[Any]:
    """The study's complete trials (a trial killed mid-run stays RUNNING and is not counted).

    Examples
    --------
    >>> import optuna
    >>> completed(optuna.create_study())
    []

    Raises
    ------
    AttributeError
        When ``study`` is not an optuna study.
    """
    optuna = import_optuna()
    return [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]


def run_trials(study: Any, train: Sequence[Problem], *, preset: str, trials: int, seeds: Sequence[int],
               budget: int, trials_csv: Path, jobs: int = 1, progress: bool | None = None,
               record: Callable[[int, list[dict]], None] | None = None) -> int:
    """Run trials until the study has ``trials`` complete ones; every run goes to ``trials_csv``.

    Only the training problems are run. ``record(trial_number, rows)`` (optional) sees
    every trial's rows as they are written. Returns the number of trials run now.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> study = open_study(folder / "study.journal", seed=0, resume=False)
    >>> run_trials(study, [Problem("demo20", "demo20")], preset="tiaco", trials=2, seeds=[0], budget=40,
    ...            trials_csv=folder / "trials.csv", progress=False)
    2

    Raises
    ------
    CampaignError
        When ``trials_csv`` exists with another header.
    """
    left = max(0, trials - len(completed(study)))
    header = None
    if trials_csv.exists() and trials_csv.stat().st_size:
        trim_partial_line(trials_csv)  # a trial killed mid-write leaves half a line
        header = _read_header(trials_csv)
        if header != list(TRIAL_COLUMNS):
            raise CampaignError(f"{trials_csv}: not a trials file of antpath tune (its header differs)")
    writer = RowWriter(trials_csv, header)
    runner = TrialRunner(jobs)
    bar = _TrialProgress(left, enabled=progress, label="tune", unit="trials")

    def objective(trial: Any) -> float:
        params = suggest(trial, budget)
        PRESETS[preset].with_overrides(**params)  # an impossible draw fails before any run
        specs = [p.spec(preset, s, params, {"trial": trial.number}) for p in train for s in seeds]
        rows = runner(specs)
        for row in rows:
            writer.write(row)
        if record is not None:
            record(trial.number, rows)
        terms = [float(r["term"]) for r in rows]
        trial.set_user_attr("mean_gap", float(np.mean([float(r["gap"]) if r["gap"] != "" else NO_PATH_GAP
                                                       for r in rows])))
        trial.set_user_attr("at_optimum", sum(1 for r in rows if r["at_optimum"]) / len(rows))
        bar.advance()
        return float(np.mean(terms))

    try:
        if left:
            with sigterm_as_interrupt():
                study.optimize(objective, n_trials=left, gc_after_trial=False)
    except BaseException:
        runner.stop()
        raise
    finally:
        writer.close()
        runner.close()
        bar.close()
    return left


def _read_header(path: Path) -> list[str]:
    with open(path, encoding="utf-8") as f:
        return f.readline().rstrip("\n").split(",")


# -- the tuned configuration ----------------------------------------------------------
def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    return '"' + str(value).replace("\\", "\\\\").replace('"', '\\"') + '"'


def write_toml(path: Path, preset: str, params: Mapping[str, Any], meta: Mapping[str, Any]) -> None:
    """Write the tuned configuration: comments saying what made it, and the ``[colony]`` table ``--config`` reads.

    What made it (objective, budget, trials, seed, problems) is in comments, so the file
    holds nothing but colony parameters for any reader of ``--config`` files.

    Examples
    --------
    >>> import tempfile, pathlib, tomllib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "tuned.toml"
    >>> write_toml(p, "tiaco", {"beta": 5.5, "distance": "step"}, {"trials": 3})
    >>> tomllib.loads(p.read_text())["colony"]
    {'beta': 5.5, 'distance': 'step'}

    Raises
    ------
    OutputExists
        When ``path`` exists and antpath did not write it.
    """
    check_ours(path)
    lines = [f"# Written by {MARKER} tune: a tuned configuration of the {preset} preset, never a default.",
             f"# Use it with: antpath plan MAP --algorithm {preset} --config {path.name}", "#"]
    lines += [f"# {k}: {' '.join(str(v).split())}" for k, v in meta.items()]
    lines += ["", "[colony]"] + [f"{k} = {_toml_value(v)}" for k, v in params.items()]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


# -- evaluation on the held-out problems ----------------------------------------------
TUNED = "tuned"


def evaluation_specs(test: Sequence[Problem], preset: str, tuned: Mapping[str, Any],
                     seeds: Sequence[int], presets: Sequence[str] | None = None) -> list[RunSpec]:
    """The test runs: the tuned configuration and every preset at Table 1, each problem and seed.

    Examples
    --------
    >>> specs = evaluation_specs([Problem("demo20", "demo20")], "tiaco", {"beta": 5.0}, [0], ["aco", "tiaco"])
    >>> [(s.algorithm, s.tag_dict["variant"], s.parameters) for s in specs]
    [('tiaco', 'tuned', {'beta': 5.0}), ('aco', 'aco', {}), ('tiaco', 'tiaco', {})]

    Raises
    ------
    InvalidParameter
        When a preset is unknown.
    """
    presets = list(PRESETS) if presets is None else list(presets)
    unknown = [a for a in [preset, *presets] if a not in PRESETS]
    if unknown:
        raise InvalidParameter(f"{', '.join(unknown)} is not a colony preset; choose from {', '.join(PRESETS)}")
    variants = [(TUNED, preset, dict(tuned))] + [(name, name, {}) for name in presets]
    return [p.spec(algorithm, s, params, {"variant": v})
            for p in test for v, algorithm, params in variants for s in seeds]


@dataclass
class VariantSummary:
    """One variant over some test runs: objective, gaps, hits, first-best iterations, times."""

    variant: str
    terms: list[float]
    gaps: list[float]
    hits: int
    found: int
    first_best: list[float]
    ms: list[float]

    @classmethod
    def of(cls, variant: str, rows: Sequence[Mapping[str, str]]) -> VariantSummary:
        found = [r for r in rows if r["found"] == "True"]
        return cls(variant, [objective_term(r) for r in rows],
                   [float(r["gap"]) if r["found"] == "True" else NO_PATH_GAP for r in rows],
                   sum(1 for r in rows if at_optimum(r)), len(found),
                   [float(r["first_best_iteration"]) for r in found if r["first_best_iteration"] != ""],
                   [1000 * float(r["seconds"]) for r in rows])

    def cells(self) -> list[str]:
        n = len(self.terms)
        if self.first_best:
            q1, med, q3 = np.percentile(self.first_best, [25, 50, 75])
            first = f"{med:g} ({q1:g}-{q3:g})"
        else:
            first = "-"
        return [f"{np.mean(self.terms):.4f}", f"{100 * np.mean(self.gaps):.2f}", f"{self.hits}/{n}",
                f"{self.found}/{n}", first, f"{np.median(self.ms):.1f}"]


SUMMARY_HEADER = ("variant", "objective (mean gap + 0.05 per miss)", "mean gap (%)", "reached optimum",
                  "found a path", "first-best iteration median (IQR)", "time median (ms)")


def _variants(rows: Sequence[Mapping[str, str]]) -> list[str]:
    return list(dict.fromkeys(r["variant"] for r in rows))


def summary_tables(rows: Sequence[Mapping[str, str]], preset: str) -> list[str]:
    """Pooled over the test problems, then one table per problem.

    Examples
    --------
    >>> rows = [{"variant": "tuned", "problem": "p", "found": "True", "length": "10", "optimal_length": "10",
    ...          "gap": "0", "first_best_iteration": "3", "seconds": "0.01"}]
    >>> summary_tables(rows, "tiaco")[4]
    '| tuned (tiaco + tuned.toml) | 0.0000 | 0.00 | 1/1 | 1/1 | 3 (3-3) | 10.0 |'

    Raises
    ------
    KeyError
        When a row lacks a column of the summary.
    """
    def table(subset: Sequence[Mapping[str, str]]) -> list[str]:
        body = []
        for v in _variants(subset):
            name = f"tuned ({preset} + tuned.toml)" if v == TUNED else (f"{v} (Table 1)" if v == preset else v)
            body.append([name, *VariantSummary.of(v, [r for r in subset if r["variant"] == v]).cells()])
        return markdown_table(SUMMARY_HEADER, body)

    lines = ["### All test problems pooled", "", *table(rows), ""]
    for problem in dict.fromkeys(r["problem"] for r in rows):
        lines += [f"### {problem}", "", *table([r for r in rows if r["problem"] == problem]), ""]
    return lines


@dataclass
class Verdict:
    """Does the tuned configuration's per-run objective tend to be lower than a comparator's?"""

    comparator: str
    problem: str  # a test problem, or "pooled"
    result: Any  # antpath.experiments.stats.Comparison
    holm_p: float = math.nan

    @property
    def verdict(self) -> str:
        if self.result.supported and self.holm_p >= self.result.alpha:
            return "not supported after the Holm correction (uncorrected p < 0.05)"
        return self.result.verdict


def verdicts(rows: Sequence[Mapping[str, str]]) -> list[Verdict]:
    """Tuned vs every other variant, per test problem and pooled, Holm-adjusted over all.

    Examples
    --------
    >>> rows = [{"variant": v, "problem": "p", "found": "True", "length": str(10 + d), "optimal_length": "10",
    ...          "gap": str(d / 10)} for v, ds in (("tuned", [0] * 8), ("aco", [1] * 8)) for d in ds]
    >>> [(t.problem, t.verdict) for t in verdicts(rows)]
    [('p', 'supported'), ('pooled', 'supported')]

    Raises
    ------
    ValueError
        When a variant has no rows to compare.
    """
    from .stats import compare, holm

    tests = []
    problems = list(dict.fromkeys(r["problem"] for r in rows))
    for other in [v for v in _variants(rows) if v != TUNED]:
        for problem in [*problems, "pooled"]:
            subset = rows if problem == "pooled" else [r for r in rows if r["problem"] == problem]
            mine = [objective_term(r) for r in subset if r["variant"] == TUNED]
            theirs = [objective_term(r) for r in subset if r["variant"] == other]
            tests.append(Verdict(other, problem, compare(mine, theirs)))
    for test, adjusted in zip(tests, holm([t.result.p_value for t in tests])):
        test.holm_p = adjusted
    return tests


def statistics_lines(tests: Sequence[Verdict]) -> list[str]:
    """The statistics table of ``tune.md``, one row per test.

    Examples
    --------
    >>> statistics_lines([])[0][:30]
    '| tuned vs | test problem | ob'

    Raises
    ------
    AttributeError
        When a test has no result.
    """
    header = ("tuned vs", "test problem", "objective median tuned", "objective median other", "p (one-sided)",
              "Holm p", "P(tuned lower)", "r", "verdict")
    body = [[t.comparator, t.problem, f"{t.result.median_x:.4f}", f"{t.result.median_y:.4f}",
             f"{t.result.p_value:.3g}", f"{t.holm_p:.3g}", f"{t.result.cles:.2f}", f"{t.result.rank_biserial:+.2f}",
             t.verdict] for t in tests]
    return markdown_table(header, body)


# -- the study, end to end ------------------------------------------------------------
OBJECTIVE_TEXT = (f"mean over runs of (gap + {PENALTY:g} if the run misses the optimum); gap = length / optimum - 1, "
                  f"{NO_PATH_GAP:g} for a run without a path")


@dataclass
class TuneResult:
    """What :func:`tune` wrote and found."""

    out: Path
    report: Path
    toml: Path
    trials_csv: Path
    study_path: Path
    params: dict[str, Any]
    train_objective: float
    best_trial: int
    trials_run: int
    trials_done: int
    evaluation_csv: Path | None = None
    campaign: CampaignSummary | None = None
    verdicts: list[Verdict] = field(default_factory=list)


def _prepare(out: Path, resume: bool, overwrite: bool) -> dict[str, Path]:
    files = {name: out / name for name in ("study.journal", "trials.csv", "evaluation.csv", "tuned.toml", "tune.md")}
    for path in files.values():
        check_ours(path)
    started = [p for p in (files["study.journal"], files["trials.csv"]) if p.exists()]
    if resume and overwrite:
        raise InvalidParameter("--resume and --overwrite contradict each other; pick one")
    if started and not (resume or overwrite):
        raise CampaignError(f"{started[0]} already exists; resume it (--resume) or replace it (--overwrite)")
    if overwrite:
        for path in started:
            path.unlink()
    return files


def render(*, command: str, preset: str, train: Sequence[Problem], test: Sequence[Problem], done: TuneResult,
           budget: int, train_seeds: Sequence[int], test_seeds: Sequence[int],
           rows: Sequence[Mapping[str, str]]) -> str:
    """The text of ``tune.md`` (see :func:`tune` for an end-to-end example).

    Raises
    ------
    KeyError
        When ``preset`` is not a preset.
    """
    base = PRESETS[preset]
    changed = [[k, f"{v:.4g}" if isinstance(v, float) else str(v), str(getattr(base, k))]
               for k, v in done.params.items()]
    lines = [
        f"# Tuning {preset}", "",
        f"Generated by `{command}` ({MARKER} tune): optuna TPE, seeded, {done.trials_done} complete trials "
        f"(study in `{done.study_path.name}`, every trial run in `{done.trials_csv.name}`).", "",
        f"Objective (lower is better): {OBJECTIVE_TEXT}; budget {budget} ant walks per run "
        "(iterations = budget // ants; nTa, nTb at 1/4 and 3/4 of the iterations, as in Table 1).", "",
        f"Training problems (seeds {train_seeds[0]}-{train_seeds[-1]}): "
        + ", ".join(p.label for p in train) + ".", "",
        f"Held-out test problems (seeds {test_seeds[0]}-{test_seeds[-1]}; never run in a trial): "
        + ", ".join(p.label for p in test) + ".", "",
        f"Best trial {done.best_trial}: training objective {done.train_objective:.4f}. "
        f"Tuned configuration (`{done.toml.name}`) beside {preset}'s Table 1 values:", "",
        *markdown_table(("parameter", "tuned", f"{preset} (Table 1)"), changed), "",
    ]
    if rows:
        tests = done.verdicts
        lines += ["## On the held-out test problems", "",
                  "Presets run at their own Table 1 settings (50 ants x 80 iterations).", "",
                  *summary_tables(rows, preset),
                  "## Is the tuned configuration better?", "",
                  "One-sided Mann-Whitney U on the per-run objective (H1: tuned lower), alpha = 0.05, "
                  "Holm-adjusted over every test below; P(tuned lower) is the common-language effect size "
                  "(ties count half) and r = 2P - 1.", "",
                  *statistics_lines(tests), "", headline(tests, preset, rows), ""]
    return "\n".join(lines)


def headline(tests: Sequence[Verdict], preset: str, rows: Sequence[Mapping[str, str]]) -> str:
    """One sentence: does tuned beat the preset's Table 1 on the pooled test problems?

    Examples
    --------
    >>> headline([], "tiaco", [])
    '(no tiaco runs on the test problems to compare with)'

    Raises
    ------
    KeyError
        When a row has no ``variant``.
    """
    def mean(variant: str) -> float:
        return float(np.mean([objective_term(r) for r in rows if r["variant"] == variant] or [math.nan]))

    pooled = [t for t in tests if t.comparator == preset and t.problem == "pooled"]
    if not pooled:
        return f"(no {preset} runs on the test problems to compare with)"
    t = pooled[0]
    beats = t.result.supported and t.holm_p < t.result.alpha
    worse = t.result.p_opposite < t.result.alpha
    word = "beats" if beats else ("is worse than" if worse else "does not beat")
    return (f"**On the held-out problems the tuned configuration {word} {preset} at Table 1**: "
            f"mean objective {mean(TUNED):.4f} vs {mean(preset):.4f} (medians {t.result.median_x:.4f} vs "
            f"{t.result.median_y:.4f}), one-sided p = "
            f"{t.result.p_value:.3g} (Holm {t.holm_p:.3g}), P(tuned lower) = {t.result.cles:.2f}.")


def _best(study: Any, files: Mapping[str, Path], out: Path, preset: str, budget: int, ran: int, *, seed: int,
          train: Sequence[Problem], test: Sequence[Problem]) -> TuneResult:
    """The study's best trial as a result, its configuration written to ``tuned.toml``."""
    best = study.best_trial
    done = TuneResult(out, files["tune.md"], files["tuned.toml"], files["trials.csv"], files["study.journal"],
                      with_budget(best.params, budget), float(best.value), best.number, ran, len(completed(study)))
    write_toml(done.toml, preset, done.params, {
        "objective": OBJECTIVE_TEXT, "budget": budget, "trials": done.trials_done, "seed": seed,
        "best_trial": best.number, "train_objective": done.train_objective,
        "train": ", ".join(p.label for p in train), "test": ", ".join(p.label for p in test)})
    return done


def _check(preset: str, **counts: int) -> None:
    """Everything tune() can refuse before it writes anything: the tune extra, the preset, the counts."""
    import_optuna()
    if preset not in PRESETS:
        raise InvalidParameter(f"--preset: {preset} is not a colony preset; choose from {', '.join(PRESETS)}")
    for name, value in counts.items():
        if value < 1:
            raise InvalidParameter(f"--{name.replace('_', '-')} must be >= 1, got {value}")
    ant_choices(counts["budget"])  # the smallest colony must get an iteration


def _evaluate(done: TuneResult, specs: Sequence[RunSpec], csv_path: Path, **options: Any) -> list[dict[str, str]]:
    """Run the test specs, fill ``done``'s evaluation fields, return this evaluation's rows."""
    done.evaluation_csv = csv_path
    done.campaign = run_campaign(specs, csv_path, **options)
    keys = set(done.campaign.keys)  # a resumed CSV may hold runs of another tuned configuration
    rows = [r for r in read_rows(csv_path) if r["key"] in keys]
    done.verdicts = verdicts(rows)
    return rows


def tune(
    train: Sequence[str] | None = None,
    test: Sequence[str] | None = None,
    *,
    preset: str = "tiaco",
    trials: int = 200,
    train_seeds: int = 4,
    test_seeds: int = 20,
    budget: int = DEFAULT_BUDGET,
    seed: int = 0,
    out: str | os.PathLike = DEFAULT_OUT,
    jobs: int = 1,
    scheduler: Any = None,
    resume: bool = False,
    overwrite: bool = False,
    progress: bool | None = None,
    evaluate: bool = True,
    presets: Sequence[str] | None = None,
    command: str | None = None,
    record: Callable[[int, list[dict]], None] | None = None,
) -> TuneResult:
    """Tune ``preset`` on the training problems, write ``tuned.toml``, judge it on the test problems.

    Parameters
    ----------
    train, test : problem entries (module docstring); default :func:`default_entries`
    preset, trials : the preset tuned; complete trials the study should hold (resumed: the rest)
    train_seeds, test_seeds, budget, seed : seeds 0..N-1 per problem; walks per run; TPE's seed
    out : output folder (``study.journal``, ``trials.csv``, ``tuned.toml``, ``evaluation.csv``, ``tune.md``)
    jobs : worker processes for the trial runs and the evaluation
    scheduler : a dask scheduler for the evaluation runs (see ``run_campaign``)
    resume, overwrite : continue the study and evaluation in ``out``, or replace them
    evaluate : run the test problems (False: the study and the TOML only)
    presets : the presets evaluated beside the tuned configuration (default: all)
    record : ``record(trial, rows)`` sees every trial's runs (tests use it)

    Returns
    -------
    TuneResult

    Examples
    --------
    >>> import tempfile
    >>> done = tune(["random:1:12:0.2"], ["random:2:12:0.2"], trials=2, train_seeds=1, test_seeds=2,
    ...             budget=40, out=tempfile.mkdtemp(), progress=False, presets=["tiaco"])
    >>> done.trials_done, sorted(done.params)[:3], done.campaign.ran
    (2, ['alpha', 'ants', 'beta'], 4)

    Raises
    ------
    InvalidParameter, MissingExtra
        Bad problems, preset, counts or budget; a problem in both sets. optuna not installed (the ``tune`` extra).
    CampaignError
        ``out`` holds a study and neither ``resume`` nor ``overwrite`` is given.
    OutputExists
        ``out`` is a file, or holds a file of those names that antpath did not write.
    """
    _check(preset, trials=trials, train_seeds=train_seeds, test_seeds=test_seeds, budget=budget, jobs=jobs)
    out = output_folder(out)
    with hold_folder(out):  # one study per folder, from its files to its trials (the evaluation's runner holds it too)
        files = _prepare(out, resume, overwrite)
        default_train, default_test = default_entries()
        train_p, test_p = split(list(train or default_train), list(test or default_test), out / "maps")
        study = open_study(files["study.journal"], seed, resume)
        seeds = list(range(train_seeds))
        ran = run_trials(study, train_p, preset=preset, trials=trials, seeds=seeds, budget=budget,
                         trials_csv=files["trials.csv"], jobs=jobs, progress=progress, record=record)
    done = _best(study, files, out, preset, budget, ran, seed=seed, train=train_p, test=test_p)
    params = done.params
    test_seed_list = list(range(test_seeds))
    rows: list[dict[str, str]] = []
    if evaluate:
        specs = evaluation_specs(test_p, preset, params, test_seed_list, presets)
        rows = _evaluate(done, specs, files["evaluation.csv"], jobs=jobs, scheduler=scheduler, resume=resume,
                         overwrite=overwrite, progress=progress)
    command = command or "antpath tune " + shlex.join(["--preset", preset, "--trials", str(trials), "--seed", str(seed)])
    done.report.write_text(render(command=command, preset=preset, train=train_p, test=test_p, done=done,
                                  budget=budget, train_seeds=seeds, test_seeds=test_seed_list, rows=rows),
                           encoding="utf-8")
    return done
