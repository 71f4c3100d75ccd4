"""What each colony preset achieves on a map, over seeds, beside the exact optimum.

A plain script, not a test: it prints a markdown table (the README's "Colony planners"
table is its output). Per map and preset: the exact optimum, how many seeds reached it,
the median best length and the worst, the median first iteration that found the run's
best, the median turns and the median run time.

    python benchmarks/quality.py [--maps demo20,demo30] [--algorithms aco,tiaco,tiaco-printed,tiaco-step,acs,mmas]
                                 [--seeds 20] [--set backtrack=true ...]
"""

from __future__ import annotations

import argparse
import statistics
from pathlib import Path

import antpath
from antpath.experiments.sweep import parse_axis
from antpath.io.bundled import shared_benchmarks

CLASSIC = shared_benchmarks("classic") or Path("../shared/benchmarks/classic")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    default_maps = ["demo20", "demo30"]
    default_maps += [str(CLASSIC / n) for n in ("yonlux_MAP3_20.txt", "yonlux_30x30.txt") if (CLASSIC / n).exists()]
    parser.add_argument("--maps", default=",".join(default_maps), help="comma-separated maps (files or bundled names)")
    parser.add_argument("--algorithms", default="aco,tiaco,tiaco-printed,tiaco-step,acs,mmas")
    parser.add_argument("--seeds", type=int, default=20, help="seeds 0..N-1")
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                        help="a colony parameter for every run, e.g. --set backtrack=true")
    args = parser.parse_args()
    # the colony's own parser: names (and the paper's aliases) and values typed and range-checked
    overrides = {axis.field: axis.values[0] for axis in (parse_axis(item) for item in args.set)}

    print(f"{args.seeds} seeds (0-{args.seeds - 1}), Table 1 budget unless set: {overrides or 'defaults'}\n")
    print("| map | algorithm | exact optimum | seeds at optimum | median length | worst length "
          "| median first-best iteration | median turns | median ms |")
    print("|---|---|---|---|---|---|---|---|---|")
    for map_name in args.maps.split(","):
        grid = antpath.load_map(map_name)
        for algorithm in args.algorithms.split(","):
            runs = [antpath.plan(grid, algorithm=algorithm, seed=s, **overrides) for s in range(args.seeds)]
            optimum = runs[0].optimal_length
            found = [r for r in runs if r.found]
            hits = sum(abs(r.length - optimum) < 1e-9 for r in found)
            lengths = [r.length for r in found] or [float("nan")]
            firsts = [r.first_best_iteration for r in found] or [float("nan")]
            turns = [r.turns for r in found] or [float("nan")]
            print(f"| {Path(map_name).stem} | {algorithm} | {optimum:.4f} | {hits}/{len(runs)} "
                  f"| {statistics.median(lengths):.4f} | {max(lengths):.4f} | {statistics.median(firsts):g} "
                  f"| {statistics.median(turns):g} | {statistics.median(r.seconds for r in runs) * 1e3:.1f} |",
                  flush=True)


if __name__ == "__main__":
    try:
        main()
    except antpath.AntpathError as exc:  # a bad --set or map: one line, as the command prints it
        raise SystemExit(f"quality.py: error: {exc}") from None
