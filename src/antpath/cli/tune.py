"""``antpath tune``: tune a colony preset with optuna on training maps, judge it on held-out maps.

A thin layer over :func:`antpath.experiments.tune.tune`: parse the options, run it, print
the tuned configuration and the verdict on the test maps.

Examples
--------
>>> from antpath.cli import main
>>> main(["tune", "--trials", "3", "--train", "random:1:12:0.2", "--test", "random:2:12:0.2",
...       "--budget", "40", "--out", "/tmp/antpath-tune", "--overwrite"])  # doctest: +SKIP
0
"""

from __future__ import annotations

import argparse
import shlex
from typing import Any

from ..errors import EXIT_FOUND

DESCRIPTION = """\
Tune a colony preset's parameters with optuna's TPE sampler (seeded) on training
problems, and evaluate the tuned configuration on held-out test problems beside every
preset at Table 1, with one-sided Mann-Whitney tests and the Holm correction.

Objective (lower is better): the mean over runs of gap + 0.05 per run that misses the
exact optimum (a run without a path counts gap 1), at a fixed budget of ants x
iterations walks (--budget, Table 1's 4000). The search space: ants (iterations =
budget // ants), alpha, beta, rho, lambda, q0, distance (goal/step) and evaporation
(fixed/adaptive).

A problem is random:SEED:SIZE:DENSITY (a generated map, corner to corner), a MovingAI
.scen file (its middle problem of optimal length 30-40) or a map file or bundled name
(corner to corner). Default training set: four generated maps and the MovingAI
random-32-32-10, room-32-32-4 and maze-32-32-2; test set: four other generated maps
and random-64-64-10, den312d and warehouse-10-20-10-2-1 (MovingAI ones when
../shared/benchmarks is there). Test problems never enter a trial.

Writes into --out: study.journal (the optuna study; --resume continues it),
trials.csv (every run of every trial), tuned.toml (read it with antpath plan
--algorithm PRESET --config tuned.toml), evaluation.csv and tune.md (the report).
A tuned configuration never becomes a default.

optuna is not installed with antpath: pip install 'antpath[tune]' (without it the
command stops with one line naming that extra)."""

EPILOG = """\
examples:
  antpath tune --trials 200 --jobs 2
  antpath tune --preset tiaco-printed --trials 100 --out antpath-out/tune-printed
  antpath tune --train random:1:30:0.25,demo30 --test demo20 --trials 20
  antpath tune --trials 300 --resume            # 100 more trials on the same study
  antpath plan demo30 --algorithm tiaco --config antpath-out/tune/tuned.toml"""


def _names(text: str) -> list[str]:
    return [part for part in (p.strip() for p in text.split(",")) if part]


def add_parser(subparsers: Any) -> None:
    """Register ``antpath tune`` on the command's sub-parsers (see ``antpath.cli.SUBCOMMANDS``).

    Examples
    --------
    >>> from antpath.cli import build_parser
    >>> build_parser().parse_args(["tune", "--trials", "5"]).trials
    5

    Raises
    ------
    argparse.ArgumentError
        When a sub-command of that name is already registered.
    """
    p = subparsers.add_parser(
        "tune", help="tune a colony preset with optuna on training maps, test it on held-out maps",
        description=DESCRIPTION, epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--preset", default="tiaco", metavar="NAME", help="the colony preset tuned (default tiaco)")
    p.add_argument("--trials", type=int, default=200, metavar="N",
                   help="complete trials in the study (default 200; with --resume, the total)")
    p.add_argument("--train", type=_names, metavar="PROBLEM,...", help="training problems (default: see above)")
    p.add_argument("--test", type=_names, metavar="PROBLEM,...", help="held-out test problems (default: see above)")
    p.add_argument("--train-seeds", type=int, default=4, metavar="N", help="seeds 0..N-1 per training problem (default 4)")
    p.add_argument("--test-seeds", type=int, default=20, metavar="N", help="seeds 0..N-1 per test problem (default 20)")
    p.add_argument("--budget", type=int, default=4000, metavar="WALKS",
                   help="ants x iterations of every run (default 4000, Table 1's 50 x 80)")
    p.add_argument("--seed", type=int, default=0, help="seed of the TPE sampler (default 0)")
    p.add_argument("--presets", type=_names, metavar="NAME,...",
                   help="presets evaluated beside the tuned configuration (default: all)")
    p.add_argument("--jobs", type=int, default=1, metavar="N", help="worker processes (default 1)")
    p.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                   help="run the evaluation on a dask.distributed scheduler ('local' starts one)")
    p.add_argument("--out", default="antpath-out/tune", metavar="DIR", help="output folder (default antpath-out/tune)")
    again = p.add_mutually_exclusive_group()
    again.add_argument("--resume", action="store_true", help="continue the study and evaluation in DIR")
    again.add_argument("--overwrite", action="store_true", help="replace the study and evaluation in DIR")
    p.add_argument("--no-evaluate", action="store_true", help="the study and tuned.toml only, no test runs")
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    p.set_defaults(run=run_tune)


def command_line(args: argparse.Namespace) -> str:
    """The command that regenerates this study, options spelled out.

    Examples
    --------
    >>> from antpath.cli import build_parser
    >>> command_line(build_parser().parse_args(["tune", "--trials", "20", "--test", "demo20"]))
    'antpath tune --preset tiaco --trials 20 --test demo20 --train-seeds 4 --test-seeds 20 --budget 4000 --seed 0'

    Raises
    ------
    AttributeError
        When ``args`` lacks a tune option.
    """
    words = ["antpath", "tune", "--preset", args.preset, "--trials", str(args.trials)]
    for name in ("train", "test", "presets"):
        if getattr(args, name):
            words += [f"--{name}", ",".join(getattr(args, name))]
    words += ["--train-seeds", str(args.train_seeds), "--test-seeds", str(args.test_seeds),
              "--budget", str(args.budget), "--seed", str(args.seed)]
    return shlex.join(words)


def run_tune(args: argparse.Namespace) -> int:
    """Run the study the parsed options describe, print the tuned configuration and verdict.

    Examples
    --------
    >>> from antpath.cli import main
    >>> main(["tune", "--trials", "0"])
    2

    Raises
    ------
    InvalidParameter, OutputExists, CampaignError
        Bad options or outputs (``main`` prints them as one line, exit 2).
    """
    from ..experiments.campaign import check_seeds, clamp_jobs
    from ..experiments.tune import headline, tune

    # bounded by the cores and the trials, as every campaign command (< 1: tune() says why)
    jobs = clamp_jobs(args.jobs, max(args.trials, 1)) if args.jobs >= 1 else args.jobs
    for option in ("train_seeds", "test_seeds"):
        if getattr(args, option) >= 1:  # below 1: tune() says so
            check_seeds(getattr(args, option), "--" + option.replace("_", "-"))
    done = tune(args.train, args.test, preset=args.preset, trials=args.trials, train_seeds=args.train_seeds,
                test_seeds=args.test_seeds, budget=args.budget, seed=args.seed, out=args.out, jobs=jobs,
                scheduler=args.scheduler, resume=args.resume, overwrite=args.overwrite,
                progress=False if args.no_progress else None, evaluate=not args.no_evaluate,
                presets=args.presets, command=command_line(args))
    print(f"best of {done.trials_done} trials (trial {done.best_trial}): training objective "
          f"{done.train_objective:.4f}; {args.preset} with "
          + ", ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in done.params.items()))
    if done.verdicts:
        print(headline(done.verdicts, args.preset, _rows(done)).replace("**", ""))
    print(f"wrote {done.toml} and {done.report} ({done.trials_run} trials run now)")
    return EXIT_FOUND


def _rows(done: Any) -> list[dict[str, str]]:
    from ..experiments.campaign import read_rows

    keys = set(done.campaign.keys)
    return [r for r in read_rows(done.evaluation_csv) if r["key"] in keys]
