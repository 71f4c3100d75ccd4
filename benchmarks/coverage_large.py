"""The large-map speed target of the lane redesign: one generated 100 x 100 m plan (2000 x 2000 cells).

    python benchmarks/coverage_large.py [--seed S] [--size-m M] [--radius-m R]

Prints the generation time, the plan's end-to-end seconds (compile time and the yardstick
apart, as ``CoverResult.seconds``), the seconds of every stage and the plan's figures.
"""

from __future__ import annotations

import argparse
import time
import warnings

from antpath.coverage.planner import cover
from antpath.io.floorplan import generate_floorplan


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--size-m", type=float, default=100.0, help="width and height in metres (0.05 m cells)")
    parser.add_argument("--radius-m", type=float, default=0.15)
    args = parser.parse_args()
    t0 = time.perf_counter()
    plan = generate_floorplan(args.seed, width_m=args.size_m, height_m=args.size_m, rooms=(20, 30))
    print(f"generated {plan.grid.shape[0]} x {plan.grid.shape[1]} cells in {time.perf_counter() - t0:.1f} s")
    cover(plan.grid, robot_radius_m=args.radius_m, seed=args.seed, yardstick=False)  # compile / load the kernels
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = cover(plan.grid, robot_radius_m=args.radius_m, seed=args.seed, yardstick=False)
    stages = ", ".join(f"{k} {v:.1f}" for k, v in r.stage_seconds.items() if v >= 0.05)
    print(f"plan: {r.seconds:.1f} s end to end ({time.perf_counter() - t0:.1f} s wall); stages: {stages}")
    print(f"coverage {r.coverage:.2%}, overlap {r.overlap:.2f}, execution {r.execution_s / 3600:.1f} h, "
          f"{r.counts['zones']} zones, {r.counts['cells']} cells")


if __name__ == "__main__":
    main()
