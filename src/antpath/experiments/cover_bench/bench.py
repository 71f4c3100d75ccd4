"""One cover campaign end to end: check the inputs, generate the plans, run, write the report and figure.

Everything is checked before the output folder is touched: the maps (an empty folder, a
map without a resolution while the radii are in metres, room labels of another shape), the
options, and the scheduler address. Then the folder is held for the whole campaign (a
second campaign there is refused), the generated plans are written into ``DIR/maps``,
the runs go to ``DIR/runs.csv`` and the report to ``DIR/report.md`` with its figure
``DIR/cover_bench.png``, drawn from the rows of this campaign's runs only.

Examples
--------
>>> import tempfile
>>> done = cover_bench(out=tempfile.mkdtemp(), generate=1, size_m=(6.0, 5.0), plan_rooms=(1, 2),
...                    radii_m=[0.3], orders=["nn2opt"], progress=False, figure=False)
>>> done.campaign.ran, [r["status"] for r in done.rows], done.report.name
(1, ['ok'], 'report.md')
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from ...errors import InvalidParameter
from ...outputs import check_output, check_output_folder
from ..campaign import CampaignSummary, announce, check_seeds, hold_folder, read_rows
from .maps import MAPS_FOLDER, CoverMap, collect_maps, generate_maps
from .report import format_report
from .runner import check_scheduler, run_cover_campaign
from .runs import ORDERS, cover_specs

CSV_NAME, REPORT_NAME, FIGURE_NAME = "runs.csv", "report.md", "cover_bench.png"
DEFAULT_OUT = os.path.join("antpath-out", "cover-bench")


@dataclass
class CoverBenchDone:
    """Where a cover campaign went, and the rows of its runs."""

    csv: Path
    report: Path
    figure: Path | None
    maps: list[CoverMap]
    campaign: CampaignSummary
    rows: list[dict] = field(repr=False, default_factory=list)


def _check(paths, generate, radii_m, orders, seeds) -> None:
    if not paths and not generate:
        raise InvalidParameter("give the maps (files or folders of them) or --generate N (generated floor plans)")
    if generate is not None and (isinstance(generate, bool) or not isinstance(generate, int) or generate < 0):
        raise InvalidParameter(f"--generate must be a whole number >= 1, got {generate!r}")
    if not radii_m or not orders:
        raise InvalidParameter("give at least one --radius-m and one --order")
    bad = [o for o in orders if o not in ORDERS]
    if bad:
        raise InvalidParameter(f"--order: unknown ordering {bad[0]!r}; choose from {', '.join(ORDERS)}")
    check_seeds(seeds)


def cover_bench(paths: Sequence[str | os.PathLike] = (), out: str | os.PathLike = DEFAULT_OUT, *,
                generate: int = 0, seed: int = 0, size_m: tuple[float, float] = (14.0, 10.0),
                plan_rooms: tuple[int, int] = (3, 7), resolution: float | None = None,
                radii_m: Sequence[float] = (0.15,), orders: Sequence[str] = ("aco", "nn2opt"), seeds: int = 1,
                yardstick: bool = False, room_labels: Sequence[str] | None = None, min_room_m2: float = 0.5,
                jobs: int = 1, scheduler=None, resume: bool = False, overwrite: bool = False, force: bool = False,
                progress: bool | None = None, figure: bool = True, command: str | None = None) -> CoverBenchDone:
    """Run a cover campaign over maps and/or generated plans; write runs.csv, report.md and its figure.

    Parameters
    ----------
    paths : map files or folders (see :mod:`.maps`)
    out : the output folder
    generate, seed, size_m, plan_rooms : int, int, (W, H) metres, (min, max)
        ``generate`` plans from ``seed`` on, each ``size_m`` with ``plan_rooms`` rooms.
    resolution : float, optional
        Metres per cell for the maps that declare none.
    radii_m, orders, seeds : robot radii (m), orderings, planner seeds ``0..seeds-1``
    yardstick : bool
        Also solve every ordering problem with the (slow) yardstick.
    room_labels : ``["auto"]`` or one path per map, optional
        Score every room alone too (generated plans bring their own labels).
    min_room_m2 : float
        Labels with less floor are no room.
    jobs, scheduler, resume, overwrite, progress
        As for :func:`antpath.experiments.campaign.run_campaign`.
    force : bool
        Replace a report or figure in ``out`` that antpath did not write.
    figure : bool
        Draw ``cover_bench.png``.
    command : str, optional
        The command line the report names as the way to regenerate it.

    Returns
    -------
    CoverBenchDone

    Raises
    ------
    InvalidParameter
        No maps, an empty folder, a map without a resolution, bad options.
    RoomLabelsMismatch
        Room labels of another shape than their map.
    CampaignError
        A scheduler that does not answer, an existing CSV without resume/overwrite.
    CampaignLocked
        Another campaign holds ``out``.
    """
    _check(paths, generate, radii_m, orders, seeds)
    given = collect_maps(paths, resolution=resolution, room_labels=room_labels) if paths else []
    check_scheduler(scheduler)
    folder = check_output_folder(out)
    with hold_folder(folder):
        report = check_output(folder / REPORT_NAME, "--out", force=force)
        picture = check_output(folder / FIGURE_NAME, "--out", kind="figure", force=force) if figure else None
        maps = list(given)
        if generate:
            announce(f"generating {generate} floor plan{'s' if generate != 1 else ''} in {folder / MAPS_FOLDER}",
                     progress)
            made = generate_maps(generate, seed, folder / MAPS_FOLDER, size_m=size_m, rooms=plan_rooms, force=force)
            known = {m.path for m in maps}  # a generated plan also given as a MAP runs once
            maps += [m for m in collect_maps(made, room_labels=["auto"] if room_labels else None) if m.path not in known]
        specs = cover_specs(maps, radii_m=radii_m, orders=orders, seeds=range(seeds), yardstick=yardstick,
                            per_room=room_labels is not None, min_room_m2=min_room_m2)
        summary = run_cover_campaign(specs, folder / CSV_NAME, jobs=jobs, scheduler=scheduler, resume=resume,
                                     overwrite=overwrite, progress=progress)
        # this campaign's runs (not whatever else a resumed CSV holds), in the specs' order, not completion's
        index = {key: i for i, key in enumerate(summary.keys)}
        rows = sorted((r for r in read_rows(folder / CSV_NAME) if r["key"] in index), key=lambda r: index[r["key"]])
        if picture is not None:
            from ...viz.cover_bench import cover_bench_figure

            cover_bench_figure(rows, picture)
        report.write_text(format_report(rows, command, FIGURE_NAME if picture is not None else None), encoding="utf-8")
    return CoverBenchDone(folder / CSV_NAME, report, picture, maps, summary, rows)
