"""The landed planner before the lane redesign (commit 504fc8d), on benchmarks/coverage.py's maps.

Checks that commit out into a temporary git worktree, plans every map of
``benchmarks/coverage.py`` (default options, colony seed 0, no yardstick) with *its* code,
and writes one JSON line per (map, radius) with the figures the redesign is measured
against: coverage, overlap, length ratio, execution time, turns over 30 degrees, seconds.

    python benchmarks/coverage_before.py > benchmarks/coverage_before.jsonl
    python benchmarks/coverage.py --before benchmarks/coverage_before.jsonl
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

COMMIT = "504fc8d"
ROOT = Path(__file__).resolve().parents[1]

RUN = """
import json, sys
sys.path[:0] = [sys.argv[1] + "/src", sys.argv[1] + "/benchmarks"]
import antpath
import coverage as bench
from antpath.coverage.planner import cover
class Args: maps = ""; quick = False; generated = 10
for label, grid, keepout in bench.cases(Args):
    for rad in (0.15, 0.3):
        r = cover(grid, robot_radius_m=rad, keepout=keepout, order="aco", seed=0, yardstick=False)
        sw = int(r.sweepable.sum()) * grid.resolution ** 2
        print(json.dumps(dict(map=label, radius_m=rad, coverage=r.coverage, overlap=r.overlap,
                              length_ratio=r.length_m / (sw / (2 * rad)), execution_s=r.execution_s,
                              rotations_30=r.rotations_30, seconds=r.seconds, length_m=r.length_m)), flush=True)
"""


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        tree = Path(tmp) / "before"
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "-q", "--detach", str(tree), COMMIT], check=True)
        try:
            # the shared maps are found beside the checkout: link them beside the worktree
            shared = ROOT.parent / "shared"
            if shared.exists() and not (Path(tmp) / "shared").exists():
                (Path(tmp) / "shared").symlink_to(shared)
            subprocess.run([sys.executable, "-c", RUN, str(tree)], check=True, cwd=tmp)
        finally:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(tree)], check=False)


if __name__ == "__main__":
    main()
