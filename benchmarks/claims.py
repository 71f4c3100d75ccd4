"""Two measured claims of the docs, regenerated: formula 9's triggers in tiaco-step, and basic ACO under d = step.

A plain script, not a test; docs/tiaco-yonlux.md and docs/paper.md quote its output.

1. ``weakening``: how many of the seeds have the optimum as their best so far by
   iteration 10/20/40/60/70/80 on yonlux_30x30, for ``tiaco-step`` (formula 9 on: it
   weakens after n_tb = 60 and on every iteration whose best is worse than the best so
   far), for ``tiaco-step`` with ``weakening=False``, and for ``tiaco-step`` without the
   "worse" trigger (weakening after n_tb only; a deposit rule defined here, since no
   preset switches the trigger alone).
2. ``step-aco``: basic ACO with the heuristic's d = the step length (``distance="step"``)
   against the default d = distance to the goal: ants arriving per iteration (of 50) and
   the final best length against the optimum, over the same seeds.

    python benchmarks/claims.py [--seeds 0-19,100-119] [--map ../shared/benchmarks/classic/yonlux_30x30.txt]

The default seeds are docs/tiaco-yonlux.md's two ranges, 0-19 and 100-119.
"""

from __future__ import annotations

import argparse
import statistics
from pathlib import Path

import antpath
from antpath.aco import colony
from antpath.aco.rules import HighQualityDeposit

CLASSIC = Path(__file__).resolve().parents[1].parent / "shared" / "benchmarks" / "classic"
CHECKPOINTS = (10, 20, 40, 60, 70, 80)


class NoWorseTrigger(HighQualityDeposit):
    """Formula 9 after ``weaken_after`` only: the "iteration best worse than the best so far" trigger removed."""

    def update(self, tau, walks, best, rho, n, worse):
        super().update(tau, walks, best, rho, n, False)


def seed_list(text: str) -> list[int]:
    """``0-19,100-119`` -> [0, ..., 19, 100, ..., 119]."""
    seeds = []
    for part in text.split(","):
        low, _, high = part.partition("-")
        seeds += range(int(low), int(high or low) + 1)
    return seeds


def optimal_by_iteration(grid, seeds: list[int], **kwargs) -> list[int]:
    """Per checkpoint: seeds whose best so far equals the optimum by then."""
    counts = [0] * len(CHECKPOINTS)
    for seed in seeds:
        r = antpath.plan(grid, algorithm="tiaco-step", seed=seed, **kwargs)
        for i, n in enumerate(CHECKPOINTS):
            counts[i] += abs(r.history["best_so_far"][n - 1] - r.optimal_length) < 1e-9
    return counts


def weakening(grid, seeds: list[int], label: str) -> None:
    print(f"formula 9 in tiaco-step on {grid.name}, {len(seeds)} seeds ({label}): seeds with the optimum as best so far")
    print("| variant | " + " | ".join(f"by {n}" for n in CHECKPOINTS) + " |")
    print("|---|" + "---|" * len(CHECKPOINTS))
    rows = [("tiaco-step (formula 9: after n_tb, and when worse)", {}),
            ("tiaco-step, weakening=False", {"weakening": False})]
    for label, kwargs in rows:
        print(f"| {label} | " + " | ".join(map(str, optimal_by_iteration(grid, seeds, **kwargs))) + " |")
    original = colony.DEPOSIT_RULES["ranked"]
    colony.DEPOSIT_RULES["ranked"] = lambda c: NoWorseTrigger(c.q, c.lam, c.weakening, c.weaken_after or c.n_tb,
                                                              c.tau_floor)
    try:
        counts = optimal_by_iteration(grid, seeds)
    finally:
        colony.DEPOSIT_RULES["ranked"] = original
    print("| tiaco-step without the 'worse' trigger (after n_tb only) | " + " | ".join(map(str, counts)) + " |")


def step_aco(grid, seeds: list[int], label: str) -> None:
    print(f"\nbasic ACO on {grid.name}, {len(seeds)} seeds ({label}), 50 ants x 80 iterations")
    print("| heuristic d | ants arriving per iteration (median, min-max over runs' means) "
          "| runs with a path | seeds at optimum | median final length | optimum |")
    print("|---|---|---|---|---|---|")
    for distance in ("goal", "step"):
        runs = [antpath.plan(grid, algorithm="aco", seed=s, distance=distance) for s in seeds]
        means = [statistics.mean(r.history["arrived"]) for r in runs]
        found = [r for r in runs if r.found]
        hits = sum(abs(r.length - r.optimal_length) < 1e-9 for r in found)
        median = statistics.median(r.length for r in found) if found else float("nan")
        print(f"| {distance} | {statistics.median(means):.1f} ({min(means):.1f}-{max(means):.1f}) of 50 "
              f"| {len(found)}/{len(seeds)} | {hits}/{len(seeds)} | {median:.4f} | {runs[0].optimal_length:.4f} |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--map", default=str(CLASSIC / "yonlux_30x30.txt"))
    parser.add_argument("--seeds", default="0-19,100-119", help="seed ranges, e.g. 0-39 or 0-19,100-119")
    args = parser.parse_args()
    grid = antpath.load_map(args.map)
    seeds = seed_list(args.seeds)
    weakening(grid, seeds, args.seeds)
    step_aco(grid, seeds, args.seeds)


if __name__ == "__main__":
    main()
