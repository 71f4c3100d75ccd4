"""``antpath sweep``: a colony parameter study over a grid of values, as heat maps and a table.

A thin layer over :func:`antpath.experiments.sweep.sweep`: parse the options, run it,
print the table and where the report went.

Examples
--------
>>> from antpath.cli import main
>>> main(["sweep", "--maps", "demo20", "--param", "beta=1,7", "--seeds", "2",
...       "--iterations", "5", "--out", "/tmp/antpath-sweep", "--overwrite"])  # doctest: +SKIP
0
"""

from __future__ import annotations

import argparse
import shlex
from typing import Any

from ..errors import EXIT_FOUND, GoalOccupied, InvalidParameter, StartOccupied
from .colony_options import add_colony_arguments, colony_parameters

DESCRIPTION = """\
Sweep colony parameters over a grid of values: every map x preset x cell x seed is
one run, and per cell the report gives the share of seeds at the exact optimum, the
median gap, the median first iteration at the optimum and the median time.

--param NAME=V1,V2,... names one axis (any colony parameter: beta, rho, alpha, ants,
q0, ...; the paper's rho0, lambda, tau0, Q, nTa, nTb are accepted); the cells are the
cartesian product of the axes. Other colony flags (--iterations 40, --config FILE)
apply to every run. Writes into --out: sweep.csv (one row per run, kill-safe;
--resume continues it), sweep.md (the table) and sweep_share.png, sweep_gap.png,
sweep_first_optimum.png, sweep_ms.png (one heat map per metric, a panel per map and
preset; one or two axes). Seeds are 0..N-1. See docs/reproduce.md."""

EPILOG = """\
examples:
  antpath sweep --maps ../shared/benchmarks/classic/yonlux_30x30.txt \\
      --algorithms tiaco,tiaco-printed --param beta=1,3,5,7,9,11 \\
      --param rho0=0.1,0.3,0.6,0.9 --seeds 20 --jobs 2
  antpath sweep --maps demo20,demo30 --param q0=0,0.5,0.9 --seeds 10
  antpath sweep --param ants=10,25,50 --iterations 40 --resume"""


def _names(text: str) -> list[str]:
    return [part for part in (p.strip() for p in text.split(",")) if part]


def add_parser(subparsers: Any) -> None:
    """Register ``antpath sweep`` on the command's sub-parsers (see ``antpath.cli.SUBCOMMANDS``).

    Examples
    --------
    >>> from antpath.cli import build_parser
    >>> build_parser().parse_args(["sweep", "--param", "beta=1,7"]).param
    ['beta=1,7']

    Raises
    ------
    argparse.ArgumentError
        When a sub-command of that name is already registered.
    """
    p = subparsers.add_parser(
        "sweep", help="parameter study: a grid of colony-parameter values, heat maps per metric",
        description=DESCRIPTION, epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--param", action="append", default=[], metavar="NAME=V1,V2,...",
                   help="a swept colony parameter and its values (repeat for a second axis)")
    p.add_argument("--maps", type=_names, default=["demo30"], metavar="MAP,...",
                   help="maps: bundled names or files (default: demo30)")
    p.add_argument("--algorithms", type=_names, default=["tiaco"], metavar="NAME,...",
                   help="colony presets (default: tiaco)")
    p.add_argument("--seeds", type=int, default=20, metavar="N", help="seeds 0..N-1 per cell (default 20)")
    p.add_argument("--jobs", type=int, default=1, metavar="N",
                   help="local worker processes (default 1; 0 = one per CPU core; at most the cores and the runs)")
    p.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                   help="run on a dask.distributed scheduler ('local' starts one; needs antpath[dask])")
    p.add_argument("--out", default="antpath-out/sweep", metavar="DIR",
                   help="output folder (default antpath-out/sweep)")
    again = p.add_mutually_exclusive_group()
    again.add_argument("--resume", action="store_true", help="keep DIR/sweep.csv's runs, run only the missing")
    again.add_argument("--overwrite", action="store_true", help="replace DIR/sweep.csv instead of refusing to")
    p.add_argument("--no-figures", action="store_true", help="the table only, no heat maps")
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    add_colony_arguments(p)
    p.set_defaults(run=run_sweep)


def command_line(args: argparse.Namespace, base: dict[str, Any]) -> str:
    """The command that regenerates this sweep, options spelled out.

    Examples
    --------
    >>> import argparse
    >>> args = argparse.Namespace(maps=["demo20"], algorithms=["tiaco"], param=["beta=1,7"], seeds=5)
    >>> command_line(args, {"iterations": 40})
    'antpath sweep --maps demo20 --algorithms tiaco --param beta=1,7 --iterations 40 --seeds 5'

    Raises
    ------
    AttributeError
        When ``args`` lacks a sweep option.
    """
    words = ["antpath", "sweep", "--maps", ",".join(args.maps), "--algorithms", ",".join(args.algorithms)]
    for axis in args.param:
        words += ["--param", axis]
    for name, value in base.items():
        flag = "--" + name.replace("_", "-")
        words += [flag if value is True else "--no-" + name.replace("_", "-")] if isinstance(value, bool) \
            else [flag, str(value)]
    words += ["--seeds", str(args.seeds)]
    return shlex.join(words)


def run_sweep(args: argparse.Namespace) -> int:
    """Run the sweep the parsed options describe, print its table; 0 when it ran.

    Examples
    --------
    >>> from antpath.cli import main
    >>> main(["sweep", "--maps", "demo20", "--param", "beta=1", "--seeds", "0"])
    2

    Raises
    ------
    InvalidParameter, OutputExists, CampaignError
        Bad options or outputs (``main`` prints them as one line, exit 2).
    """
    from ..experiments.campaign import check_seeds
    from ..experiments.sweep import METRICS, parse_axis, sweep, sweep_table

    if args.jobs < 0:
        raise InvalidParameter(f"--jobs must be >= 0 (0 = one per core), got {args.jobs}")
    if args.seeds >= 1:  # below 1: sweep() says so, as it always has
        check_seeds(args.seeds)
    axes = [parse_axis(text) for text in args.param]
    if not axes:
        raise InvalidParameter("give at least one --param NAME=V1,V2,... (e.g. --param beta=1,3,5,7)")
    base = colony_parameters(args)
    # the runner holds --out while the sweep's campaign runs (one campaign per folder)
    try:
        done = sweep(args.maps, args.algorithms, axes, seeds=args.seeds, out=args.out, base=base,
                     jobs=args.jobs, scheduler=args.scheduler, resume=args.resume, overwrite=args.overwrite,
                     progress=False if args.no_progress else None, figures=not args.no_figures,
                     command=command_line(args, base))
    except (StartOccupied, GoalOccupied) as exc:
        # plan()'s advice names plan's --start/--goal; a sweep plans corner to corner and has none
        what = "start (top-left)" if isinstance(exc, StartOccupied) else "goal (bottom-right)"
        raise type(exc)(f"{str(exc).split(';')[0]}; antpath sweep plans every map corner to corner, so its {what} "
                        "corner must be free: leave this map out of --maps, or plan it with antpath plan "
                        "--start/--goal") from None
    print("\n".join(sweep_table(done.summaries, done.axes)))
    kept = f", {done.campaign.skipped} kept from before" if done.campaign.skipped else ""
    print(f"\n{len(done.summaries)} cells, {done.campaign.ran} runs{kept}; wrote {done.report} "
          f"({done.csv.name}{', ' if done.figures else ''}{', '.join(p.name for p in done.figures)}); "
          f"metrics: {', '.join(METRICS)}")
    return EXIT_FOUND
