"""``antpath cover-bench``: coverage planners over a collection of floor plans, resumable, on dask.

A thin layer over :func:`antpath.experiments.cover_bench.cover_bench`: parse the options,
run the campaign, print the summary table. Bad values raise
:class:`~antpath.errors.AntpathError` subclasses, which the main turns into one line
``antpath: error: ...`` and exit 2.

Examples
--------
>>> import argparse
>>> from antpath.cli.cover_bench import add_parser
>>> parser = argparse.ArgumentParser(prog="antpath")
>>> add_parser(parser.add_subparsers(dest="command"))
>>> args = parser.parse_args(["cover-bench", "--generate", "3", "--radius-m", "0.15,0.3"])
>>> args.generate, args.radius_m, args.order
(3, '0.15,0.3', 'aco,nn2opt')
"""

from __future__ import annotations

import argparse
import shlex
from typing import Any

from ..errors import EXIT_FOUND, InvalidParameter
from .cover import parse_pair

DEFAULT_OUT = "antpath-out/cover-bench"

DESCRIPTION = """\
Plan cleaning coverage on many floor plans with every robot radius, ordering and seed,
and report how the orderings compare (docs/bench.md, "Cover campaigns").

MAP is a map file (ROS .yaml, or an image/.npy/text map with --resolution) or a folder:
every ROS map YAML under it (filter masks *_keepout, *_speed, *_mask left out), or its
images when it has no YAML. --generate N writes N seeded floor plans (seeds S..S+N-1 of
'antpath generate floorplan') into DIR/maps, each with its room labels. One row per
run in DIR/runs.csv (kill-safe; --resume runs only what is missing), DIR/report.md
with DIR/cover_bench.png: per-ordering distributions, the orderings head to head,
the worst runs with the command that plans each again, a per-map table.

--room-labels also plans and scores every room alone (the room is the map, outside it
is obstacle, the dock nearest its centre) and reports the mean over rooms beside the
area-weighted figure: 'auto' reads each map's sibling labels (house.yaml ->
house_rooms.png, .pgm, .bmp or .npy; generated plans have them), or give one PATH per
map, in order."""

EPILOG = """\
exit codes:
  0    the campaign ran (runs that could not be planned are rows with their status)
  2    bad input (no map, an empty folder, a map without a resolution, room labels
       of another shape, a scheduler that does not answer, a folder in use): one line
       'antpath: error: ...' on stderr
  130  interrupted (the rows so far are kept: --resume)

examples:
  antpath cover-bench --generate 20 --seed 0 --radius-m 0.15,0.3 --order aco,nn2opt --jobs 2
  antpath cover-bench ../shared/benchmarks/floorplans --radius-m 0.2 --seeds 3 --out out/shared
  antpath cover-bench --generate 20 --room-labels auto --out out/rooms --resume
  antpath cover-bench plans/ --resolution 0.05 --scheduler tcp://127.0.0.1:8786"""


def add_parser(subparsers: Any) -> None:
    """Add the ``cover-bench`` sub-parser; its ``run`` default is :func:`run`."""
    p = subparsers.add_parser("cover-bench", help="coverage planners over many floor plans (campaign, report)",
                              description=DESCRIPTION, epilog=EPILOG,
                              formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("maps", nargs="*", metavar="MAP", help="map files or folders of them")
    p.add_argument("--generate", type=int, metavar="N", help="also run on N generated floor plans")
    p.add_argument("--seed", type=int, default=0, metavar="S", help="first generated plan's seed (default 0)")
    p.add_argument("--plan-size", default="14,10", metavar="W,H", help="generated plans' size in metres (14,10)")
    p.add_argument("--plan-rooms", default="3,7", metavar="MIN,MAX", help="generated plans' rooms (3,7)")
    p.add_argument("--resolution", type=float, metavar="M", help="metres per cell for maps that declare none")
    p.add_argument("--radius-m", default="0.15", metavar="R,...", help="robot radii in metres (default 0.15)")
    p.add_argument("--order", default="aco,nn2opt", metavar="A,...",
                   help="orderings: aco, nn2opt, yardstick, best (default aco,nn2opt)")
    p.add_argument("--seeds", type=int, default=1, metavar="K", help="planner seeds 0..K-1 per run (default 1)")
    p.add_argument("--yardstick", action="store_true", help="also solve every ordering with the yardstick (slow)")
    p.add_argument("--room-labels", action="append", metavar="auto|PATH",
                   help="score every room alone too: 'auto' (sibling labels) or one PATH per map")
    p.add_argument("--min-room-m2", type=float, default=0.5, metavar="A",
                   help="labels with less floor are no room (default 0.5)")
    p.add_argument("--jobs", type=int, default=1, metavar="N",
                   help="worker processes (default 1; 0 = one per CPU core; at most the cores and the runs)")
    p.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                   help="run on a dask scheduler ('local' starts one); needs antpath[dask]")
    p.add_argument("--out", default=DEFAULT_OUT, metavar="DIR", help=f"output folder (default {DEFAULT_OUT})")
    again = p.add_mutually_exclusive_group()
    again.add_argument("--resume", action="store_true", help="keep DIR/runs.csv's rows, run only the missing")
    again.add_argument("--overwrite", action="store_true", help="replace an existing DIR/runs.csv")
    p.add_argument("--force", action="store_true",
                   help="replace a report, figure or generated map in DIR that antpath did not write")
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    p.set_defaults(run=run)


def command_line(args: argparse.Namespace) -> str:
    """The command that regenerates this campaign, every option spelled out.

    >>> from types import SimpleNamespace
    >>> ns = SimpleNamespace(maps=[], generate=2, seed=0, plan_size="14,10", plan_rooms="3,7", resolution=None,
    ...                      radius_m="0.15", order="aco", seeds=1, yardstick=False, room_labels=None,
    ...                      min_room_m2=0.5, jobs=2, out="o")
    >>> command_line(ns).split(" --radius-m ")
    ['antpath cover-bench --generate 2 --seed 0 --plan-size 14,10 --plan-rooms 3,7', '0.15 --order aco --seeds 1 --jobs 2 --out o']

    Raises
    ------
    AttributeError
        When ``args`` lacks an option of the parser.
    """
    words = ["antpath", "cover-bench", *args.maps]
    if args.generate:
        words += ["--generate", str(args.generate), "--seed", str(args.seed), "--plan-size", args.plan_size,
                  "--plan-rooms", args.plan_rooms]
    if args.resolution is not None:
        words += ["--resolution", f"{args.resolution:g}"]
    words += ["--radius-m", args.radius_m, "--order", args.order, "--seeds", str(args.seeds)]
    if args.yardstick:
        words.append("--yardstick")
    for labels in args.room_labels or ():
        words += ["--room-labels", labels]
    if args.room_labels:
        words += ["--min-room-m2", f"{args.min_room_m2:g}"]
    words += ["--jobs", str(args.jobs), "--out", args.out]
    return shlex.join(words)


def _rooms_pair(text: str) -> tuple[int, int]:
    low, high = parse_pair(text, "--plan-rooms", int)
    return low, high


def run(args: argparse.Namespace) -> int:
    """Run the campaign, print the summary; the exit code (0), or raise an AntpathError.

    Raises
    ------
    AntpathError
        For every bad input (the main prints one line and exits 2).
    """
    from ..experiments.cover_bench import cover_bench
    from ..experiments.cover_bench.report import summary_table
    from ..experiments.cover_bench.runs import parse_list

    if args.jobs < 0:
        raise InvalidParameter(f"--jobs must be >= 0 (0 = one per core), got {args.jobs}")
    if args.generate is not None and args.generate < 1:
        raise InvalidParameter(f"--generate must be a whole number >= 1, got {args.generate}")
    size = parse_pair(args.plan_size, "--plan-size", float)
    done = cover_bench(args.maps, args.out, generate=args.generate or 0, seed=args.seed, size_m=size,
                       plan_rooms=_rooms_pair(args.plan_rooms), resolution=args.resolution,
                       radii_m=parse_list(args.radius_m, "--radius-m"), orders=parse_list(args.order, "--order", str),
                       seeds=args.seeds, yardstick=args.yardstick, room_labels=args.room_labels,
                       min_room_m2=args.min_room_m2, jobs=args.jobs, scheduler=args.scheduler, resume=args.resume,
                       overwrite=args.overwrite, force=args.force, progress=False if args.no_progress else None,
                       command=command_line(args))
    print(summary_table(done.rows))
    kept = f", {done.campaign.skipped} kept from before" if done.campaign.skipped else ""
    print(f"\n{len(done.maps)} maps, {done.campaign.total} runs ({done.campaign.ran} run now in "
          f"{done.campaign.seconds:.1f} s{kept}); rows {done.csv}, report {done.report}")
    return EXIT_FOUND
