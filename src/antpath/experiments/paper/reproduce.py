"""The paper's experiments over many seeds: which runs, running them, writing the report.

:func:`reproduce` runs maps x algorithms x seeds (``runs.csv``) and the T-IACO ablation
(``ablation.csv``) with :func:`antpath.experiments.campaign.run_campaign`, so they run in parallel,
resume after a kill and can go to a dask cluster; then it replays the median seed of
each algorithm (the runs are deterministic, so the replay is the same run) for the
path and pheromone figures, and writes ``report.md``.

Examples
--------
>>> from antpath.experiments.paper.reproduce import main_specs
>>> [s.key for s in main_specs(["demo20"], ["tiaco"], [1])]
['demo20|corner|corner|tiaco|1||experiment=main;variant=tiaco']
"""

from __future__ import annotations

import os
import shlex
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ...aco.config import STAGE2_READINGS
from ...aco.presets import PRESETS, TIACO_IMPROVEMENTS
from ...errors import CampaignError, InvalidParameter
from ...io import map_inputs
from ...io.bundled import shared_benchmarks
from ...outputs import check_output
from ...result import PlanResult
from ..campaign import CampaignSummary, RunSpec, announce, check_seeds, hold_folder, load_cached, plan_spec, read_rows, run_campaign
from ..rows import file_label
from . import report

#: the paper-equivalent public grids (the only ones whose optima equal the paper's)
CLASSIC = shared_benchmarks("classic") or Path("../shared/benchmarks/classic")
YONLUX_MAPS = tuple(str(CLASSIC / n) for n in ("yonlux_MAP3_20.txt", "yonlux_30x30.txt"))
QUICK_MAPS = ("demo20", "demo30")
#: demo20 and demo30, and the two YonLux grids beside them when the folder is present
DEFAULT_MAPS = QUICK_MAPS + tuple(m for m in YONLUX_MAPS if Path(m).is_file())
ALGORITHMS = ("aco", "acs", "tiaco", "tiaco-printed", "tiaco-step", "mmas")
DEFAULT_SEEDS = 30
QUICK_SEEDS = 5
DEFAULT_OUT = Path("antpath-out") / "reproduce"


def ablation_variants(quick: bool = False) -> dict[str, dict[str, Any]]:
    """Variant name -> tiaco overrides: full, each improvement off, the stage-2 readings."""
    variants: dict[str, dict[str, Any]] = {"full": {}}
    variants.update({f"no_{name}": dict(switch) for name, switch in TIACO_IMPROVEMENTS.items()})
    if not quick:  # the quick mode keeps the three switches only
        variants.update({f"stage2_{r}": {"stage2": r} for r in STAGE2_READINGS if r != "printed"})
    return variants


def main_specs(maps: Sequence[str], algorithms: Sequence[str], seeds: Sequence[int]) -> list[RunSpec]:
    return [RunSpec(m, a, seed=s, tags={"experiment": "main", "variant": a})
            for m in maps for a in algorithms for s in seeds]


def ablation_specs(maps: Sequence[str], seeds: Sequence[int], variants: dict[str, dict]) -> list[RunSpec]:
    return [RunSpec(m, "tiaco", seed=s, params=overrides, tags={"experiment": "ablation", "variant": v})
            for m in maps for v, overrides in variants.items() for s in seeds]


@dataclass
class Reproduction:
    """Where everything went and what ran."""

    out: Path
    report: Path
    runs_csv: Path
    ablation_csv: Path
    figures: list[Path]
    campaigns: list[CampaignSummary] = field(default_factory=list)


def _check(maps: Sequence[str], algorithms: Sequence[str], seeds: int) -> None:
    unknown = [a for a in algorithms if a not in PRESETS]
    if unknown:
        raise InvalidParameter(
            f"--algorithms: {', '.join(unknown)} is not a colony preset; choose from {', '.join(PRESETS)}")
    if not algorithms or not maps:
        raise InvalidParameter("give at least one map and one algorithm")
    check_seeds(seeds)
    for m in maps:
        load_cached(m)  # a missing or unreadable map fails here, before any run


def _replay(spec: RunSpec, row: dict[str, str]) -> PlanResult:
    result = plan_spec(spec)
    # the runs are deterministic; a replay that differs would make the figures lie
    if result.found != (row["found"] == "True") or (result.found and repr(result.length) != row["length"]):
        raise CampaignError(f"replay of {spec.key} gave length {result.length}, the campaign {row['length']}")
    return result


def reproduce(
    maps: Sequence[str] = DEFAULT_MAPS,
    algorithms: Sequence[str] = ALGORITHMS,
    seeds: int = DEFAULT_SEEDS,
    out: str | os.PathLike = DEFAULT_OUT,
    *,
    quick: bool = False,
    jobs: int = 1,
    scheduler: Any = None,
    resume: bool = False,
    overwrite: bool = False,
    progress: bool | None = None,
    figures: bool = True,
    command: str | None = None,
    force: bool = False,
) -> Reproduction:
    """Run the experiments and write ``report.md``, ``runs.csv``, ``ablation.csv`` and figures.

    Parameters
    ----------
    maps : map files or bundled names
    algorithms : colony presets (``aco``, ``acs``, ``tiaco``, ``mmas``)
    seeds : int
        Seeds 0..seeds-1 (as in ``antpath bench``), the same for every algorithm and variant.
    quick : bool
        Fewer ablation rows (the three switches only); the caller picks few seeds.
    jobs, scheduler, resume, overwrite, progress
        Passed to :func:`antpath.experiments.campaign.run_campaign`.
    command : str, optional
        The command line printed in the report (so it says how to regenerate it).
    force : bool
        Replace a ``report.md`` or figure in ``out`` that antpath did not write.

    Raises
    ------
    CampaignLocked
        Another campaign holds ``out``.
    OutputWriteError
        ``out`` is a file, lies under one, or cannot be written.
    OutputExists
        A report or figure in ``out`` that antpath did not write (without ``force``).
    InvalidParameter, MapNotFound, InvalidMap
        A bad preset, seed count or map (before any run).
    """
    maps, algorithms = list(maps), list(algorithms)
    _check(maps, algorithms, seeds)
    with hold_folder(out):  # one campaign per folder, for the campaigns and the report alike
        _check_targets(Path(out), maps, force)
        return _reproduce(maps, algorithms, seeds, Path(out), quick, figures, command,
                          dict(jobs=jobs, scheduler=scheduler, resume=resume, overwrite=overwrite, progress=progress))


def _check_targets(out: Path, maps: Sequence[str], force: bool) -> None:
    """Refuse, before any run, to replace a report or figure antpath did not write (or an input map)."""
    inputs = [p for m in maps for p in map_inputs(m)]
    names = ["report.md"] + [f"{kind}_{file_label(m)}.png" for m in maps
                             for kind in ("paths", "convergence", "pheromone")]
    for name in names:
        check_output(out / name, "--out", inputs=inputs, force=force)


def _reproduce(maps: list[str], algorithms: list[str], seeds: int, out: Path, quick: bool, figures: bool,
               command: str | None, options: dict[str, Any]) -> Reproduction:
    """The body of :func:`reproduce`, with the folder held and its targets checked."""
    seed_list = list(range(seeds))
    main = main_specs(maps, algorithms, seed_list)
    ablation = ablation_specs(maps, seed_list, ablation_variants(quick))
    runs_csv, ablation_csv = out / "runs.csv", out / "ablation.csv"
    campaigns = [run_campaign(main, runs_csv, label="reproduce: main runs", **options),
                 run_campaign(ablation, ablation_csv, label="reproduce: ablation", **options)]

    # only this invocation's keys: a resumed CSV may hold runs of other settings
    wanted = {s.key: s for s in main}
    main_rows = [r for r in read_rows(runs_csv) if r["key"] in wanted]
    ablation_keys = {s.key for s in ablation}
    ablation_rows = [r for r in read_rows(ablation_csv) if r["key"] in ablation_keys]
    sizes = {m: f"{load_cached(m).height}x{load_cached(m).width}" for m in maps}

    written: dict[str, dict[str, str]] = {}
    if figures:
        announce(f"drawing the figures of {len(maps)} map(s) in {out}", options["progress"])
        for (m,), rows in report.group(main_rows, "map").items():
            replays = {}
            for (algorithm,), algorithm_rows in report.group(rows, "algorithm").items():
                row = report.median_seed_row(algorithm_rows)
                replays[algorithm] = _replay(wanted[row["key"]], row)
            written[m] = report.write_figures(out, m, load_cached(m), rows, algorithms, replays)
    if command is None:
        chosen = [] if algorithms == list(ALGORITHMS) else ["--algorithms", ",".join(algorithms)]
        command = "antpath reproduce " + shlex.join(
            ["--maps", ",".join(maps), *chosen, "--seeds", str(seeds)] + (["--quick"] if quick else []))
    text = report.render(command=command, main_rows=main_rows, ablation_rows=ablation_rows, maps=maps,
                         sizes=sizes, algorithms=algorithms, seeds=seed_list, figures=written)
    report_path = out / "report.md"
    report_path.write_text(text, encoding="utf-8")
    figure_paths = [out / f for files in written.values() for f in files.values()]
    return Reproduction(out, report_path, runs_csv, ablation_csv, figure_paths, campaigns)
