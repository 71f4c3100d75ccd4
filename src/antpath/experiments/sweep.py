"""Parameter sweeps: every cell of a grid of colony-parameter values, over seeds, as heat maps.

A sweep names one or more *axes* (``beta=1,3,5,7,9,11``, ``rho0=0.1,0.3,0.6,0.9``; any
:class:`~antpath.aco.config.ColonyConfig` field, with the paper's names ``rho0``,
``lambda``, ``tau0``, ``Q``, ``nTa``, ``nTb`` accepted as aliases). The *cells* are the
cartesian product of the axes' values; every map x preset x cell x seed is one
:class:`~antpath.experiments.campaign.RunSpec` run by
:func:`~antpath.experiments.campaign.run_campaign` (so a sweep resumes after a kill, runs
over local processes or on a dask cluster, and each row records every colony parameter
the run used). Per map, preset and cell, :func:`summarize` gives:

- ``share``: the share of seeds whose best equals the exact optimum;
- ``gap``: the median gap to the optimum in percent, over the seeds that found a path;
- ``first_optimum``: the median first iteration at the optimum, over the seeds that got there;
- ``ms``: the median run time in milliseconds.

Examples
--------
>>> from antpath.experiments.sweep import parse_axis, grid_cells
>>> axes = [parse_axis("beta=1,7"), parse_axis("rho0=0.1,0.6")]
>>> axes[1].field, axes[1].values
('rho', (0.1, 0.6))
>>> grid_cells(axes)
[{'beta': 1.0, 'rho': 0.1}, {'beta': 1.0, 'rho': 0.6}, {'beta': 7.0, 'rho': 0.1}, {'beta': 7.0, 'rho': 0.6}]
"""

from __future__ import annotations

import itertools
import math
import os
import shlex
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

import numpy as np

from ..aco.config import ColonyConfig
from ..aco.presets import PRESETS
from ..errors import InvalidParameter, OutputExists
from ..outputs import check_output_folder
from .campaign import CampaignSummary, RunSpec, announce, load_cached, read_rows, run_campaign

#: the paper's names for some colony parameters
ALIASES = {"rho0": "rho", "lambda": "lam", "tau0": "initial_pheromone", "Q": "q", "nTa": "n_ta", "nTb": "n_tb"}
DEFAULT_OUT = Path("antpath-out") / "sweep"
DEFAULT_SEEDS = 20
#: a length within this relative distance of the optimum counts as optimal (as in reproduce)
OPTIMUM_TOLERANCE = 1e-9
#: metric -> (figure title, cell format); the order of the report's columns and figures
METRICS = {
    "share": ("share of seeds at the optimum", "{:.2f}"),
    "gap": ("median gap to the optimum (%)", "{:.2f}"),
    "first_optimum": ("median first iteration at the optimum", "{:g}"),
    "ms": ("median run time (ms)", "{:.1f}"),
}
#: what every file antpath writes into an output folder carries, so it can tell its own
MARKER = "antpath"


# -- axes and cells ---------------------------------------------------------------------
@dataclass(frozen=True)
class Axis:
    """One swept parameter: the name as given, the colony field it sets, its values."""

    name: str
    field: str
    values: tuple


def _field_types() -> dict[str, str]:
    return {f.name: f.type for f in fields(ColonyConfig) if f.name != "label"}


def parse_value(name: str, text: str) -> Any:
    """``text`` as a value of colony field ``name`` (int, float, bool or text).

    Examples
    --------
    >>> parse_value("ants", "20"), parse_value("backtrack", "true"), parse_value("beta", "7")
    (20, True, 7.0)

    Raises
    ------
    InvalidParameter
        When ``text`` is not a value of that field's type.
    """
    kind = _field_types()[name]
    text = text.strip()
    try:
        if kind == "int":
            number = float(text)
            if not number.is_integer():
                raise ValueError
            return int(number)
        if kind == "float":
            value = float(text)
            if not math.isfinite(value):
                raise ValueError
            return value
    except ValueError:
        raise InvalidParameter(f"{name} takes {'whole ' if kind == 'int' else ''}numbers, got {text!r}") from None
    if kind == "bool":
        if text.lower() not in ("true", "false"):
            raise InvalidParameter(f"{name} takes true or false, got {text!r}")
        return text.lower() == "true"
    return text


def parse_axis(text: str) -> Axis:
    """``"NAME=V1,V2,..."`` as an :class:`Axis`; each value is checked against the preset ranges.

    Examples
    --------
    >>> parse_axis("ants=10,20").values
    (10, 20)
    >>> parse_axis("gamma=1")
    Traceback (most recent call last):
    ...
    antpath.errors.InvalidParameter: --param gamma=1: gamma is not a colony parameter; choose from alpha, ...

    Raises
    ------
    InvalidParameter
        When the text is not ``NAME=VALUES``, the name is not a colony parameter, a value
        is not of its type or outside its range, or a value repeats.
    """
    name, sep, values_text = text.partition("=")
    name = name.strip()
    where = f"--param {text}"
    if not sep or not name or not values_text.strip():
        raise InvalidParameter(f"{where}: write NAME=V1,V2,... (e.g. beta=1,3,5,7)")
    types = _field_types()
    target = ALIASES.get(name, name)
    if target not in types:
        raise InvalidParameter(f"{where}: {name} is not a colony parameter; choose from "
                               f"{', '.join(sorted(types))} (or {', '.join(ALIASES)})")
    values = []
    for part in values_text.split(","):
        try:
            value = parse_value(target, part)
            ColonyConfig().with_overrides(**{target: value})  # its range, before any run
        except InvalidParameter as exc:
            raise InvalidParameter(f"{where}: {exc}") from None
        values.append(value)
    if len(set(values)) != len(values):
        raise InvalidParameter(f"{where}: a value is given twice")
    return Axis(name, target, tuple(values))


def grid_cells(axes: Sequence[Axis]) -> list[dict[str, Any]]:
    """The cartesian product of the axes' values, one dict field -> value per cell.

    Examples
    --------
    >>> len(grid_cells([parse_axis("beta=1,3,5"), parse_axis("q0=0,0.5")]))
    6

    Raises
    ------
    InvalidParameter
        When no axis is given or two axes set the same field.
    """
    if not axes:
        raise InvalidParameter("a sweep needs at least one --param NAME=V1,V2,...")
    names = [a.field for a in axes]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise InvalidParameter(f"--param sets {', '.join(twice)} twice; give each parameter once")
    return [dict(zip(names, combo)) for combo in itertools.product(*(a.values for a in axes))]


def cell_label(cell: Mapping[str, Any]) -> str:
    """``beta=7;rho=0.6``: the cell's tag in the CSV (and part of each run's key).

    Examples
    --------
    >>> cell_label({"beta": 7.0, "rho": 0.6})
    'beta=7.0;rho=0.6'

    Raises
    ------
    AttributeError
        When ``cell`` is not a mapping.
    """
    return ";".join(f"{k}={v}" for k, v in cell.items())


def sweep_specs(
    maps: Sequence[str],
    algorithms: Sequence[str],
    axes: Sequence[Axis],
    seeds: Sequence[int],
    base: Mapping[str, Any] | None = None,
) -> list[RunSpec]:
    """One spec per map x preset x cell x seed; ``base`` parameters apply to every run.

    Examples
    --------
    >>> specs = sweep_specs(["demo20"], ["tiaco"], [parse_axis("beta=1,7")], range(2))
    >>> [(s.parameters["beta"], s.seed) for s in specs]
    [(1.0, 0), (1.0, 1), (7.0, 0), (7.0, 1)]

    Raises
    ------
    InvalidParameter
        When a preset is unknown, a swept parameter is also in ``base``, or a cell's
        parameters are invalid together (e.g. ``n_ta`` above ``n_tb``).
    """
    base = dict(base or {})
    unknown = [a for a in algorithms if a not in PRESETS]
    if unknown or not algorithms:
        raise InvalidParameter(f"--algorithms: {', '.join(unknown) or 'none given'}; "
                               f"choose colony presets from {', '.join(PRESETS)}")
    cells = grid_cells(axes)
    both = sorted(set(base) & set(cells[0]))
    if both:
        raise InvalidParameter(f"{', '.join(both)} is both swept (--param) and set; drop one")
    specs = []
    for algorithm in algorithms:
        for cell in cells:
            try:
                PRESETS[algorithm].with_overrides(**base, **cell)
            except InvalidParameter as exc:
                raise InvalidParameter(f"{algorithm} with {cell_label(cell)}: {exc}") from None
            tags = {"experiment": "sweep", "cell": cell_label(cell)}
            specs += [RunSpec(m, algorithm, seed=s, params={**base, **cell}, tags=tags)
                      for m in maps for s in seeds]
    return specs


# -- the summary ------------------------------------------------------------------------
def _median(values: Sequence[float]) -> float:
    return float(np.median(values)) if len(values) else math.nan


@dataclass
class CellSummary:
    """One map x preset x cell over its seeds (see the module docstring for the metrics)."""

    map: str
    algorithm: str
    cell: dict[str, Any]
    n: int
    found: int
    hits: int
    gap: float
    first_optimum: float
    ms: float

    @property
    def share(self) -> float:
        return self.hits / self.n if self.n else math.nan

    def metric(self, name: str) -> float:
        return self.share if name == "share" else float(getattr(self, name))


def _hit(row: Mapping[str, str]) -> bool:
    if row.get("found") != "True" or row.get("length", "") == "" or row.get("optimal_length", "") == "":
        return False
    return float(row["length"]) <= float(row["optimal_length"]) * (1 + OPTIMUM_TOLERANCE)


def summarize(rows: Sequence[Mapping[str, str]], swept: Sequence[str]) -> list[CellSummary]:
    """Per map, preset and cell (the values of the ``swept`` columns), the sweep's metrics.

    The cell is read from the rows' own parameter columns (what the runs used), so a
    hand-made or filtered CSV summarizes as well as a fresh one.

    Examples
    --------
    >>> rows = [{"map": "m", "algorithm": "tiaco", "beta": "7.0", "found": "True", "length": "10",
    ...          "optimal_length": "10", "gap": "0", "first_best_iteration": "4", "seconds": "0.01"},
    ...         {"map": "m", "algorithm": "tiaco", "beta": "7.0", "found": "True", "length": "11",
    ...          "optimal_length": "10", "gap": "0.1", "first_best_iteration": "9", "seconds": "0.03"}]
    >>> s, = summarize(rows, ["beta"])
    >>> s.cell, s.share, s.gap, s.first_optimum, s.ms
    ({'beta': 7.0}, 0.5, 5.0, 4.0, 20.0)

    Raises
    ------
    InvalidParameter
        When a swept column is missing from the rows.
    """
    groups: dict[tuple, list[Mapping[str, str]]] = {}
    for row in rows:
        missing = [c for c in swept if c not in row]
        if missing:
            raise InvalidParameter(f"the rows have no column {', '.join(missing)}: not a sweep of it")
        groups.setdefault((row["map"], row["algorithm"], *(row[c] for c in swept)), []).append(row)
    out = []
    for (m, algorithm, *values), members in groups.items():
        found = [r for r in members if r.get("found") == "True"]
        hits = [r for r in found if _hit(r)]
        out.append(CellSummary(
            map=m, algorithm=algorithm, cell={c: parse_value(c, v) for c, v in zip(swept, values)},
            n=len(members), found=len(found), hits=len(hits),
            gap=_median([100 * float(r["gap"]) for r in found if r.get("gap", "") != ""]),
            first_optimum=_median([float(r["first_best_iteration"]) for r in hits]),
            ms=_median([1000 * float(r["seconds"]) for r in members if r.get("seconds", "") != ""]),
        ))
    return out


def ordered(summaries: Sequence[CellSummary], maps: Sequence[str], algorithms: Sequence[str],
            axes: Sequence[Axis]) -> list[CellSummary]:
    """Summaries in the sweep's own order (map, preset, then the axes' values as given).

    Examples
    --------
    >>> a, b = (CellSummary("m", "tiaco", {"beta": v}, 1, 1, 1, 0.0, 1.0, 1.0) for v in (7.0, 1.0))
    >>> [s.cell["beta"] for s in ordered([a, b], ["m"], ["tiaco"], [parse_axis("beta=1,7")])]
    [1.0, 7.0]

    Raises
    ------
    ValueError
        When a summary's map, preset or value is not among those given.
    """
    def rank(s: CellSummary) -> tuple:
        return (maps.index(s.map), algorithms.index(s.algorithm),
                *(a.values.index(s.cell[a.field]) for a in axes))

    return sorted(summaries, key=rank)


def heat_array(summaries: Sequence[CellSummary], axes: Sequence[Axis], metric: str) -> np.ndarray:
    """One map and preset's metric as an array: rows = second axis, columns = first axis.

    With one axis the array has one row. Cells without a summary are NaN.

    Examples
    --------
    >>> s = CellSummary("m", "tiaco", {"beta": 1.0}, 2, 2, 1, 0.0, 3.0, 5.0)
    >>> heat_array([s], [parse_axis("beta=1,3")], "share").tolist()
    [[0.5, nan]]

    Raises
    ------
    InvalidParameter
        With more than two axes (a heat map has two).
    """
    if not 1 <= len(axes) <= 2:
        raise InvalidParameter(f"a heat map shows one or two swept parameters, not {len(axes)}")
    x = axes[0]
    y = axes[1] if len(axes) == 2 else None
    by = {tuple(s.cell[a.field] for a in axes): s for s in summaries}
    values = np.full((len(y.values) if y else 1, len(x.values)), math.nan)
    for j, xv in enumerate(x.values):
        for i, yv in enumerate(y.values if y else [None]):
            s = by.get((xv,) if y is None else (xv, yv))
            if s is not None:
                values[i, j] = s.metric(metric)
    return values


# -- output folder ----------------------------------------------------------------------
def output_folder(out: str | os.PathLike, option: str = "--out") -> Path:
    """The output folder, created; a path that is a file is refused.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> f = pathlib.Path(tempfile.mkdtemp()) / "notes.txt"
    >>> _ = f.write_text("mine")
    >>> output_folder(f)
    Traceback (most recent call last):
    ...
    antpath.errors.OutputExists: --out ... is a file, not a folder; name a folder for the outputs

    Raises
    ------
    OutputExists
        When ``out`` (or a parent) is a file.
    OutputWriteError
        When the folder cannot be created or written (``/proc/x``, ``/sys/kernel``).
    """
    path = Path(out)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except (FileExistsError, NotADirectoryError):
        raise OutputExists(f"{option} {path} is a file, not a folder; name a folder for the outputs") from None
    except OSError:
        pass  # not writable (/proc, /sys, permissions): check_output_folder says so in one line
    return check_output_folder(path, option)


def check_ours(path: Path) -> None:
    """Refuse to replace ``path`` unless antpath wrote it (its first 4 kB name antpath).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "report.md"
    >>> check_ours(p)                  # absent: fine
    >>> _ = p.write_text("my own notes")
    >>> check_ours(p)
    Traceback (most recent call last):
    ...
    antpath.errors.OutputExists: ... exists and antpath did not write it; move it or choose another --out

    Raises
    ------
    OutputExists
        When the file exists and is not antpath's.
    """
    if not path.exists():
        return
    with open(path, "rb") as f:
        head = f.read(4096)
    # campaign CSVs start with the key column; reports and figures name antpath
    if not (head.startswith(b"key,") or MARKER.encode() in head):
        raise OutputExists(f"{path} exists and antpath did not write it; move it or choose another --out")


# -- the report -------------------------------------------------------------------------
def _fmt(value: float, form: str) -> str:
    return "-" if value is None or math.isnan(value) else form.format(value)


def markdown_table(header: Sequence[str], body: Sequence[Sequence[str]]) -> list[str]:
    """A markdown table, as the reproduction report draws them.

    Examples
    --------
    >>> markdown_table(["a", "b"], [["1", "2"]])
    ['| a | b |', '|---|---|', '| 1 | 2 |']

    Raises
    ------
    TypeError
        When a cell is not text.
    """
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    return lines + ["| " + " | ".join(row) + " |" for row in body]


def sweep_table(summaries: Sequence[CellSummary], axes: Sequence[Axis]) -> list[str]:
    """One row per map, preset and cell: the four metrics, with k/n beside the share.

    Examples
    --------
    >>> s = CellSummary("demo20", "tiaco", {"beta": 7.0}, 20, 20, 18, 0.0, 6.0, 5.2)
    >>> sweep_table([s], [parse_axis("beta=7")])[2]
    '| demo20 | tiaco | 7 | 0.90 (18/20) | 0.00 | 6 | 5.2 |'

    Raises
    ------
    KeyError
        When a summary lacks an axis's field.
    """
    from .paper.report import map_label

    header = ["map", "algorithm", *(a.name for a in axes), METRICS["share"][0], METRICS["gap"][0],
              METRICS["first_optimum"][0], METRICS["ms"][0]]
    body = [[map_label(s.map), s.algorithm, *(f"{s.cell[a.field]:g}" if isinstance(s.cell[a.field], float)
                                                else str(s.cell[a.field]) for a in axes),
             f"{s.share:.2f} ({s.hits}/{s.n})", _fmt(s.gap, "{:.2f}"), _fmt(s.first_optimum, "{:g}"),
             _fmt(s.ms, "{:.1f}")] for s in summaries]
    return markdown_table(header, body)


@dataclass
class SweepResult:
    """Where a sweep went: the report, the CSV, the figures, the summaries, the campaign."""

    out: Path
    report: Path
    csv: Path
    figures: list[Path]
    summaries: list[CellSummary]
    campaign: CampaignSummary
    axes: list[Axis] = field(default_factory=list)


def write_figures(out: Path, summaries: Sequence[CellSummary], axes: Sequence[Axis]) -> list[Path]:
    """One heat-map figure per metric (``sweep_METRIC.png``), a panel per map and preset.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> s = CellSummary("demo20", "tiaco", {"beta": 1.0}, 2, 2, 1, 0.0, 3.0, 5.0)
    >>> [p.name for p in write_figures(pathlib.Path(tempfile.mkdtemp()), [s], [parse_axis("beta=1")])][:2]
    ['sweep_share.png', 'sweep_gap.png']

    Raises
    ------
    OutputExists
        When a figure's file exists and antpath did not write it.
    """
    from ..viz.sweep import heatmap_figure
    from .paper.report import map_label

    panels = list(dict.fromkeys((s.map, s.algorithm) for s in summaries))
    written = []
    for metric, (title, form) in METRICS.items():
        arrays = [heat_array([s for s in summaries if (s.map, s.algorithm) == p], axes, metric) for p in panels]
        path = out / f"sweep_{metric}.png"
        check_ours(path)
        heatmap_figure(arrays, [f"{a}, {map_label(m)}" for m, a in panels], axes, path,
                       title=title, form=form, metric=metric)
        written.append(path)
    return written


def render(command: str, summaries: Sequence[CellSummary], axes: Sequence[Axis], seeds: Sequence[int],
           figures: Sequence[Path]) -> str:
    """The text of ``sweep.md``: how it was made, the figures, the table.

    Examples
    --------
    >>> s = CellSummary("demo20", "tiaco", {"beta": 1.0}, 2, 2, 1, 0.0, 3.0, 5.0)
    >>> render("antpath sweep ...", [s], [parse_axis("beta=1")], [0, 1], []).splitlines()[0]
    '# Parameter sweep'

    Raises
    ------
    IndexError
        When ``seeds`` is empty.
    """
    lines = [
        "# Parameter sweep",
        "",
        f"Generated by `{command}` ({MARKER} sweep). Seeds {seeds[0]}-{seeds[-1]} ({len(seeds)} per cell); "
        "every run is a row of `sweep.csv`, so every number below can be recomputed from it.",
        "",
        "Per map, preset and cell: the share of seeds whose best equals the exact (Dijkstra) "
        "optimum; the median gap to the optimum over the seeds that found a path; the median "
        "first iteration at the optimum over the seeds that reached it (blank when none did); "
        "the median run time after compilation (machine-dependent).",
        "",
    ]
    for path in figures:
        lines += [f"![{path.stem}]({path.name})", ""]
    lines += sweep_table(summaries, axes)
    lines.append("")
    return "\n".join(lines)


def _command(maps: Sequence[str], algorithms: Sequence[str], axes: Sequence[Axis], seeds: int) -> str:
    return "antpath sweep " + shlex.join(
        ["--maps", ",".join(maps), "--algorithms", ",".join(algorithms),
         *[w for a in axes for w in ("--param", f"{a.name}={','.join(str(v) for v in a.values)}")],
         "--seeds", str(seeds)])


def sweep(
    maps: Sequence[str],
    algorithms: Sequence[str],
    axes: Sequence[Axis],
    seeds: int = DEFAULT_SEEDS,
    out: str | os.PathLike = DEFAULT_OUT,
    *,
    base: Mapping[str, Any] | None = None,
    jobs: int = 1,
    scheduler: Any = None,
    resume: bool = False,
    overwrite: bool = False,
    progress: bool | None = None,
    figures: bool = True,
    command: str | None = None,
) -> SweepResult:
    """Run the sweep and write ``sweep.csv``, ``sweep.md`` and one heat map per metric.

    Parameters
    ----------
    maps : map files or bundled names
    algorithms : colony presets
    axes : the swept parameters (:func:`parse_axis`)
    seeds : int
        Seeds 0..seeds-1 for every cell.
    base : mapping, optional
        Colony parameters for every run (e.g. ``{"iterations": 40}``).
    jobs, scheduler, resume, overwrite, progress
        Passed to :func:`antpath.experiments.campaign.run_campaign`.
    figures : bool
        Heat maps (one or two axes only; with more the report has the table alone).
    command : str, optional
        The command line printed in the report.

    Returns
    -------
    SweepResult

    Examples
    --------
    >>> import tempfile
    >>> done = sweep(["demo20"], ["tiaco"], [parse_axis("beta=1,7")], seeds=2, out=tempfile.mkdtemp(),
    ...              base={"ants": 5, "iterations": 5}, progress=False, figures=False)
    >>> done.campaign.ran, [s.cell["beta"] for s in done.summaries]
    (4, [1.0, 7.0])

    Raises
    ------
    InvalidParameter
        On a bad map, preset, axis, seed count or parameter.
    OutputExists
        When ``out`` is a file or would replace a file antpath did not write.
    CampaignError
        When the CSV exists and neither ``resume`` nor ``overwrite`` is given.
    """
    if seeds < 1:
        raise InvalidParameter(f"--seeds must be >= 1, got {seeds}")
    maps, axes = list(maps), list(axes)
    if not maps:
        raise InvalidParameter("give at least one map")
    for m in maps:
        load_cached(m)  # a missing map fails here, before any run
    seed_list = list(range(seeds))
    specs = sweep_specs(maps, algorithms, axes, seed_list, base)
    out = output_folder(out)
    csv_path, report_path = out / "sweep.csv", out / "sweep.md"
    for path in (csv_path, report_path):
        check_ours(path)
    campaign = run_campaign(specs, csv_path, jobs=jobs, scheduler=scheduler, resume=resume,
                            overwrite=overwrite, progress=progress, label="sweep")
    keys = set(campaign.keys)  # this sweep's runs, not whatever else a resumed CSV holds
    rows = [r for r in read_rows(csv_path) if r["key"] in keys]
    summaries = ordered(summarize(rows, [a.field for a in axes]), maps, algorithms, axes)
    if figures and len(axes) <= 2:
        announce(f"drawing the sweep figures in {out}", progress)
    written = write_figures(out, summaries, axes) if figures and len(axes) <= 2 else []
    command = command or _command(maps, algorithms, axes, seeds)
    report_path.write_text(render(command, summaries, axes, seed_list, written), encoding="utf-8")
    return SweepResult(out, report_path, csv_path, written, summaries, campaign, axes)
