"""Peak memory of the exact planners per cell: the figure behind ``antpath.exact.BYTES_PER_CELL``.

A plain script, not a test. Each measurement runs in a fresh process: it builds an open
map of SIZE x SIZE cells, notes its resident size, then runs one planner and reads the
peak resident size (``resource.getrusage``, as benchmarks/scaling.py does). The bytes per
cell are (peak - before) / cells. ``open`` plans corner to corner on the open map;
``walled`` walls the goal off, so the planner explores every cell (its worst case).

    python benchmarks/exact_memory.py [--size 2000] [--planners dijkstra,astar]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys

CHILD = r"""
import json, resource, sys, time
import numpy as np
from antpath import exact
from antpath.grid import GridMap

planner, size, case = sys.argv[1], int(sys.argv[2]), sys.argv[3]
blocked = np.zeros((size, size), dtype=bool)
if case == "walled":
    blocked[-2, -2:] = blocked[-2:, -2] = True  # the goal corner cut off: every cell is explored
grid = GridMap(blocked)
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
t0 = time.perf_counter()
r = getattr(exact, planner)(grid, (0, 0), (size - 1, size - 1))
seconds = time.perf_counter() - t0
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
print(json.dumps(dict(cells=grid.n_cells, before=before, peak=peak, seconds=seconds, found=r.found)))
"""


def measure(planner: str, size: int, case: str) -> dict:
    out = subprocess.run([sys.executable, "-c", CHILD, planner, str(size), case],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--size", type=int, default=2000)
    parser.add_argument("--planners", default="dijkstra,astar")
    args = parser.parse_args()
    header = f"{'planner':>9} {'map':>7} {'cells':>10} {'seconds':>8} {'peak MiB':>9} {'B/cell':>7}"
    print(header)
    print("-" * len(header))
    for planner in args.planners.split(","):
        for case in ("open", "walled"):
            m = measure(planner, args.size, case)
            per_cell = (m["peak"] - m["before"]) / m["cells"]
            print(f"{planner:>9} {case:>7} {m['cells']:>10} {m['seconds']:8.1f} {m['peak'] / 2**20:9.0f} "
                  f"{per_cell:7.0f}", flush=True)


if __name__ == "__main__":
    main()
