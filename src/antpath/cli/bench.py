"""``antpath bench``: planners over MovingAI scenarios, gap to the exact optimum.

A thin layer over :mod:`antpath.experiments.bench` and :func:`antpath.experiments.campaign.run_campaign`:
parse the options, sample the problems, run the campaign, write ``bench.md``, warn on
stderr about every published optimum that is not ours.

Examples
--------
>>> from antpath.cli import main
>>> main(["bench", "../shared/benchmarks/movingai/mapf/empty-32-32-even-1.scen",
...       "--algorithms", "astar,tiaco", "--remedy", "both", "--out", "/tmp/b"])  # doctest: +SKIP
0
"""

from __future__ import annotations

import argparse
import math
import shlex
import sys
import warnings
from pathlib import Path
from typing import Any

from ..errors import EXIT_FOUND, AntpathWarning, InvalidParameter
from ..experiments.bench import bench_row, bench_specs, collect, disagreements, format_report, summarize, variants
from ..experiments.bench.report import summary_table
from ..experiments.bench.runs import REMEDIES
from ..experiments.bench.scenarios import parse_buckets
from ..experiments.campaign import check_seeds, hold_folder, read_rows, run_campaign
from ..outputs import check_output, check_output_folder
from ..planner import colony_presets
from .colony_options import add_colony_arguments, colony_parameters

DEFAULT_ALGORITHMS = "astar,aco,tiaco,tiaco-printed,tiaco-step,acs,mmas"
DEFAULT_OUT = "antpath-out/bench"

DESCRIPTION = """\
Run planners on MovingAI benchmark scenarios and measure each path's gap to the
exact optimum (computed here by an exact planner, and checked against the published one).

SCEN_OR_DIR is a .scen file or a folder (every *.scen under it); each scenario's map
is looked up beside its .scen file. K scenarios per bucket are picked
deterministically (the centres of K equal slices of the bucket). Every problem runs
with every algorithm and seed 0..S-1. Writes DIR/bench.csv (one row per scenario,
algorithm and seed; kill-safe, --resume continues it) and DIR/bench.md (success rate,
median and 90th-percentile gap, median time and deadlock share per map and
algorithm). See docs/bench.md."""

EPILOG = """\
--budget-seconds T caps each colony run's iterations (a run cannot be stopped
midway): a 2-iteration probe on the same problem times one iteration, and the run
gets as many iterations as fit T (at most --iterations); bench.csv records them.

examples:
  antpath bench ../shared/benchmarks/movingai/mapf/maze-32-32-2-even-1.scen \\
      --algorithms astar,tiaco --remedy both --seeds 5
  antpath bench ../shared/benchmarks/movingai/dao --max-cells 5000 --jobs 2 --resume"""


def add_bench_parser(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "bench",
        help="benchmark planners on MovingAI scenarios (success, gap, deadlocks)",
        description=DESCRIPTION,
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("paths", nargs="+", metavar="SCEN_OR_DIR", help=".scen file or folder of them")
    p.add_argument("--algorithms", default=DEFAULT_ALGORITHMS, metavar="A,B,...",
                   help=f"comma-separated planners (default: {DEFAULT_ALGORITHMS})")
    p.add_argument("--remedy", choices=REMEDIES,
                   help="colony deadlock rule: plain (the paper's: a stuck ant is dropped), backtrack "
                        "(it steps back), or both side by side as NAME and NAME+backtrack "
                        "(default: as --backtrack says)")
    p.add_argument("--per-bucket", type=int, default=1, metavar="K", help="scenarios per bucket (default 1)")
    p.add_argument("--buckets", metavar="LIST", help="only these buckets, e.g. 0-3,10 (default: all)")
    p.add_argument("--max-scenarios", type=int, metavar="N",
                   help="at most N scenarios per file, spread evenly over its buckets (the hardest kept)")
    p.add_argument("--max-cells", type=int, metavar="N", help="skip scenario files whose map has more cells")
    p.add_argument("--seeds", type=int, default=3, metavar="S", help="seeds 0..S-1 per problem (default 3)")
    p.add_argument("--budget-seconds", type=float, metavar="T",
                   help="per-run time budget of a colony, enforced by capping its iterations")
    p.add_argument("--jobs", type=int, default=1, metavar="N",
                   help="worker processes (default 1; 0 = one per CPU core; at most the cores and the runs)")
    p.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                   help="run on a dask cluster ('local' starts one); needs antpath[dask]")
    p.add_argument("--out", default=DEFAULT_OUT, metavar="DIR", help=f"output folder (default {DEFAULT_OUT})")
    again = p.add_mutually_exclusive_group()
    again.add_argument("--resume", action="store_true", help="keep DIR/bench.csv's rows, run only the missing")
    again.add_argument("--overwrite", action="store_true", help="replace an existing DIR/bench.csv")
    p.add_argument("--force", action="store_true", help="replace a DIR/bench.md that antpath did not write")
    add_colony_arguments(p)
    p.set_defaults(run=run_bench)


def _flag(name: str, value: Any) -> list[str]:
    flag = "--" + name.replace("_", "-")
    if isinstance(value, bool):
        return [flag if value else "--no-" + name.replace("_", "-")]
    return [flag, str(value)]


def command_line(args: argparse.Namespace, colony_params: dict[str, Any]) -> str:
    """The command that regenerates this benchmark, with every option spelled out."""
    words = ["antpath", "bench", *args.paths, "--algorithms", args.algorithms]
    if args.remedy:
        words += ["--remedy", args.remedy]
    words += ["--per-bucket", str(args.per_bucket)]
    for name in ("buckets", "max_scenarios", "max_cells"):
        if getattr(args, name) is not None:
            words += _flag(name, getattr(args, name))
    words += ["--seeds", str(args.seeds)]
    if args.budget_seconds is not None:
        words += ["--budget-seconds", f"{args.budget_seconds:g}"]
    for name, value in colony_params.items():
        words += _flag(name, value)
    words += ["--jobs", str(args.jobs), "--out", args.out]
    return shlex.join(words)


def run_bench(args: argparse.Namespace) -> int:
    check_seeds(args.seeds)
    if args.max_cells is not None and args.max_cells < 1:
        raise InvalidParameter(f"--max-cells must be >= 1, got {args.max_cells}")
    budget = args.budget_seconds
    if budget is not None and not (math.isfinite(budget) and budget > 0):
        raise InvalidParameter(f"--budget-seconds must be a positive number of seconds, got {budget:g}")
    if args.jobs < 0:
        raise InvalidParameter(f"--jobs must be >= 0 (0 = one per core), got {args.jobs}")
    out = check_output_folder(args.out)  # a file, under a file, not writable: refused before any run
    with hold_folder(out):
        check_output(out / "bench.md", "--out", force=args.force)
        return _run_bench(args, out)


def _run_bench(args: argparse.Namespace, out: Path) -> int:
    """The benchmark itself, with the output folder held."""
    colony_params = dict(colony_parameters(args))
    bench_variants = variants(args.algorithms.split(","), args.remedy, colony_params)
    problems, notes = collect(args.paths, per_bucket=args.per_bucket, buckets=parse_buckets(args.buckets),
                              max_scenarios=args.max_scenarios, max_cells=args.max_cells)
    for note in notes:
        print(f"antpath bench: {note}", file=sys.stderr)
    if not any(v.algorithm in colony_presets() for v in bench_variants):
        for option, value in (("--budget-seconds", args.budget_seconds), ("--remedy", args.remedy)):
            if value is not None:
                warnings.warn(f"{option} has no effect: it concerns colonies and --algorithms names only exact "
                              "planners", AntpathWarning, stacklevel=2)
    if not problems:
        raise InvalidParameter("no scenario left to run (check --buckets, --max-cells and the paths)")
    specs = bench_specs(problems, bench_variants, range(args.seeds), args.budget_seconds)

    csv_path = out / "bench.csv"
    summary = run_campaign(specs, csv_path, jobs=args.jobs, scheduler=args.scheduler, resume=args.resume,
                           overwrite=args.overwrite, row_fn=bench_row, label="bench")
    # the report covers this command's runs, not whatever else an older campaign left in the CSV
    keys = set(summary.keys)
    rows = [r for r in read_rows(csv_path) if r["key"] in keys]
    for d in disagreements(rows):
        print(f"antpath bench: warning: {d.line()}", file=sys.stderr)
    report = out / "bench.md"
    report.write_text(format_report(rows, command_line(args, colony_params)), encoding="utf-8")

    print(summary_table(summarize(rows, per_map=False)))
    print(f"\n{len(problems)} scenarios x {len(bench_variants)} algorithms x {args.seeds} seeds: "
          f"{summary.ran} run, {summary.skipped} already in {csv_path}; report {report}")
    return EXIT_FOUND
