"""The figure of docs/coverage.md's pipeline: aws_small_house at r = 0.15 m, stage by stage.

    python benchmarks/coverage_stages.py [OUT.png]     # default docs/figures/cover_stages.png
"""

from __future__ import annotations

import sys
from pathlib import Path

import antpath
from antpath.coverage.planner import cover
from antpath.io.bundled import shared_benchmarks
from antpath.viz.coverage_stages import save_stage_figure


def main() -> None:
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parents[1] / "docs/figures/cover_stages.png"
    folder = shared_benchmarks("floorplans", "aws_small_house")
    if folder is None:
        sys.exit("benchmarks/coverage_stages.py: ../shared/benchmarks not found beside the checkout")
    grid = antpath.load_map(folder / "map.yaml")
    r = cover(grid, robot_radius_m=0.15, seed=0, yardstick=False)
    save_stage_figure(grid, r, out, force=True)
    print(f"{out}: execution {r.execution_s:.0f} s, coverage {r.coverage:.2%}, overlap {r.overlap:.2f}")


if __name__ == "__main__":
    main()
