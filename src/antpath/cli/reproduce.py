"""``antpath reproduce``: the paper's experiments over many seeds, as a report.

A thin layer over :func:`antpath.experiments.paper.reproduce.reproduce`: it parses the
options, runs it and prints where the report went.

Examples
--------
>>> from antpath.cli import main
>>> main(["reproduce", "--quick", "--out", "/tmp/antpath-reproduce"])  # doctest: +SKIP
0
"""

from __future__ import annotations

import argparse
import os
from typing import Any

from ..errors import EXIT_FOUND, InvalidParameter
from ..outputs import check_output_folder

DESCRIPTION = """\
Reproduce the paper's experiments honestly: every algorithm on every map over many
seeds, the T-IACO ablation, one-sided tests of the paper's claims, and figures.

Writes into --out: report.md (tables beside the paper's numbers, statistics, figures),
runs.csv and ablation.csv (one row per run, with the per-iteration best-so-far
history), paths_MAP.png, convergence_MAP.png and pheromone_MAP.png. MAP entries are
bundled names (demo20, demo30) or map files, e.g.
../shared/benchmarks/classic/yonlux_30x30.txt."""

EPILOG = """\
examples:
  antpath reproduce --quick
  antpath reproduce --maps demo20,demo30 --seeds 30 --jobs 0
  antpath reproduce --resume                  # continue a killed run
  antpath reproduce --scheduler tcp://10.0.0.5:8786"""


def _names(text: str) -> list[str]:
    return [part for part in (p.strip() for p in text.split(",")) if part]


def add_reproduce_parser(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "reproduce", help="run the paper's experiments over many seeds and write a report",
        description=DESCRIPTION, epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--maps", type=_names, metavar="MAP,...",
                   help="maps: bundled names or files (default: demo20,demo30 and, when "
                        "../shared/benchmarks/classic is there, yonlux_MAP3_20 and yonlux_30x30; "
                        "--quick: demo20,demo30)")
    p.add_argument("--algorithms", type=_names, metavar="NAME,...",
                   help="colony presets (default: aco,acs,tiaco,tiaco-printed,tiaco-step,mmas)")
    p.add_argument("--seeds", type=int, metavar="N",
                   help="seeds 0..N-1 per algorithm and map, as in bench (default 30; --quick: 5)")
    p.add_argument("--jobs", type=int, default=1, metavar="N",
                   help="local worker processes (default 1; 0 = one per CPU core; at most the cores and the runs)")
    p.add_argument("--out", default=os.path.join("antpath-out", "reproduce"), metavar="DIR",
                   help="output directory (default: antpath-out/reproduce)")
    p.add_argument("--resume", action="store_true", help="keep the runs already in DIR's CSVs, run the rest")
    p.add_argument("--overwrite", action="store_true", help="replace DIR's CSVs instead of refusing to")
    p.add_argument("--force", action="store_true",
                   help="replace a report.md or figure in DIR that antpath did not write")
    p.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                   help="run on a dask.distributed scheduler (needs antpath[dask]; workers need the maps)")
    p.add_argument("--quick", action="store_true",
                   help="5 seeds, demo20 and demo30, three ablation rows: under a minute")
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    p.set_defaults(run=run_reproduce)


def run_reproduce(args: argparse.Namespace) -> int:
    from ..experiments.paper.reproduce import (
        ALGORITHMS,
        DEFAULT_MAPS,
        DEFAULT_SEEDS,
        QUICK_MAPS,
        QUICK_SEEDS,
        reproduce,
    )

    if args.resume and args.overwrite:
        raise InvalidParameter("--resume and --overwrite contradict each other; pick one")
    if args.jobs < 0:
        raise InvalidParameter(f"--jobs must be >= 0, got {args.jobs}")
    check_output_folder(args.out)  # a file, under a file, not writable: refused before any run
    seeds = args.seeds if args.seeds is not None else (QUICK_SEEDS if args.quick else DEFAULT_SEEDS)
    done = reproduce(
        maps=args.maps or list(QUICK_MAPS if args.quick else DEFAULT_MAPS),
        algorithms=args.algorithms or list(ALGORITHMS),
        seeds=seeds,
        out=args.out,
        quick=args.quick,
        jobs=args.jobs,  # 0 = one per core; bounded by the cores and the runs (said on stderr)
        scheduler=args.scheduler,
        resume=args.resume,
        overwrite=args.overwrite,
        progress=False if args.no_progress else None,
        force=args.force,
    )
    ran = sum(c.ran for c in done.campaigns)
    kept = sum(c.skipped for c in done.campaigns)
    print(f"wrote {done.report} ({ran} runs{f', {kept} kept from before' if kept else ''}; "
          f"{done.runs_csv.name}, {done.ablation_csv.name}, {len(done.figures)} figures)")
    return EXIT_FOUND
