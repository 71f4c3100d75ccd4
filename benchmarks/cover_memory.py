"""Peak memory of ``antpath.cover`` per map cell, on generated floor plans of growing size.

Each size runs in a fresh process (so one plan's peak does not hide another's): the
process generates a furnished plan (``generate_floorplan``, rooms 20-40, 0.05 m cells),
compiles the kernels, notes its resident size, runs ``cover`` with its defaults (colony
ordering, the yardstick within its budget) and notes the peak resident size
(``resource.getrusage``: ``ru_maxrss``). Bytes per cell = (peak - before) / cells: what
``antpath.coverage.checks.BYTES_PER_CELL`` must cover, with a margin.

    python benchmarks/cover_memory.py                  # 1000 x 1000 and 2000 x 2000 cells
    python benchmarks/cover_memory.py --sides 500,1000
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys

CHILD = """
import json, resource, sys, time
from antpath.io.floorplan import generate_floorplan
from antpath.coverage.planner import cover
side = int(sys.argv[1])
grid = generate_floorplan(1, width_m=side * 0.05, height_m=side * 0.05, resolution=0.05, rooms=(20, 40)).grid
warm = cover(grid.__class__(grid.blocked[:200, :200], resolution=0.05), robot_radius_m=0.15, seed=0)  # compile
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
t0 = time.perf_counter()
r = cover(grid, robot_radius_m=0.15, seed=0)
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
print(json.dumps(dict(cells=grid.n_cells, before=before, peak=peak, seconds=time.perf_counter() - t0,
                      coverage=r.coverage, zones=r.counts.get("zones"))))
"""


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sides", default="1000,2000", help="map sides in cells, comma-separated")
    args = parser.parse_args(argv)
    print(f"{'cells':>10} {'before MiB':>10} {'peak MiB':>9} {'bytes/cell':>10} {'seconds':>8} {'zones':>6} {'coverage %':>10}")
    for side in (int(s) for s in args.sides.split(",")):
        out = subprocess.run([sys.executable, "-c", CHILD, str(side)], capture_output=True, text=True, check=True)
        row = json.loads(out.stdout.strip().splitlines()[-1])
        per_cell = (row["peak"] - row["before"]) / row["cells"]
        print(f"{row['cells']:>10,} {row['before'] / 2**20:>10.0f} {row['peak'] / 2**20:>9.0f} {per_cell:>10.0f} "
              f"{row['seconds']:>8.1f} {row['zones']:>6} {100 * row['coverage']:>10.2f}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
