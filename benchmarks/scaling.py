"""How a colony run's time and memory grow with the map: 32x32 to 1024x1024.

A plain script, not a test. For open maps and random-obstacle maps (20% blocked) of
each size, one `tiaco` run at Table 1's parameters (50 ants x 80 iterations) from the
top-left to the bottom-right corner, each in a fresh process so the peak memory is that
run's alone: whole-run seconds, peak traced memory (numpy buffers, tracemalloc) and its
bytes per cell, and the peak resident size of the process. Prints a table and draws a
log-log figure. With ../shared/benchmarks beside the checkout it also runs a 512x512
MovingAI map end to end.

    python benchmarks/scaling.py [--sizes 32,64,128,256,512,1024] [--out scaling.png]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

MOVINGAI = Path(__file__).resolve().parents[1].parent / "shared" / "benchmarks" / "movingai"

CHILD = r"""
import json, resource, sys, time, tracemalloc
import numpy as np
import antpath
from antpath.aco.colony import ensure_compiled
from antpath.grid import GridMap

kind, size, algorithm = sys.argv[1], int(sys.argv[2]), sys.argv[3]
compile_s = ensure_compiled()
if kind == "movingai":
    from antpath.io.movingai import load_movingai_map, read_scen
    grid = load_movingai_map(sys.argv[4])
    scenario = max(read_scen(sys.argv[5]), key=lambda s: s.optimal)
    start, goal = scenario.start, scenario.goal
else:
    rng = np.random.default_rng(size)
    blocked = rng.random((size, size)) < (0.2 if kind == "random" else 0.0)
    blocked[0, 0] = blocked[-1, -1] = False
    grid = GridMap(blocked)
    start, goal = None, None
tracemalloc.start()
t0 = time.perf_counter()
r = antpath.plan(grid, start, goal, algorithm=algorithm, seed=0, backtrack=True)
wall = time.perf_counter() - t0
_, peak = tracemalloc.get_traced_memory()
print(json.dumps(dict(cells=grid.n_cells, run=r.seconds, wall=wall, compile=compile_s, peak=peak,
                      rss=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024,
                      found=r.found, length=r.length if r.found else None, optimum=r.optimal_length,
                      steps=sum(r.history["steps"]))))
"""


def measure(kind: str, size: int, algorithm: str, *extra: str) -> dict:
    out = subprocess.run([sys.executable, "-c", CHILD, kind, str(size), algorithm, *extra],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sizes", default="32,64,128,256,512,1024")
    parser.add_argument("--algorithm", default="tiaco")
    parser.add_argument("--out", default="scaling.png", help="log-log figure (PNG)")
    args = parser.parse_args()
    sizes = [int(s) for s in args.sizes.split(",")]

    print("backtrack=True so ants reach the goal on random maps (see README, 'Benchmarks on real maps')\n")
    header = f"{'map':>16} {'cells':>9} {'run s':>8} {'ns/step':>8} {'peak MiB':>9} {'B/cell':>7} {'RSS MiB':>8} {'gap':>7}"
    print(header)
    print("-" * len(header))
    rows = []
    for kind in ("open", "random"):
        for size in sizes:
            m = measure(kind, size, args.algorithm)
            rows.append((kind, m))
            gap = (m["length"] / m["optimum"] - 1) if m["found"] else float("nan")
            print(f"{kind + ' ' + str(size):>16} {m['cells']:>9} {m['run']:8.3f} {m['run'] / max(m['steps'], 1) * 1e9:8.0f} "
                  f"{m['peak'] / 2**20:9.1f} {m['peak'] / m['cells']:7.0f} {m['rss'] / 2**20:8.0f} {gap:7.3f}", flush=True)
    map_file, scen_file = MOVINGAI / "random" / "random512-10-0.map", MOVINGAI / "random" / "random512-10-0.map.scen"
    if map_file.exists():
        m = measure("movingai", 512, args.algorithm, str(map_file), str(scen_file))
        gap = (m["length"] / m["optimum"] - 1) if m["found"] else float("nan")
        print(f"{'random512-10-0':>16} {m['cells']:>9} {m['run']:8.3f} {m['run'] / max(m['steps'], 1) * 1e9:8.0f} "
              f"{m['peak'] / 2**20:9.1f} {m['peak'] / m['cells']:7.0f} {m['rss'] / 2**20:8.0f} {gap:7.3f}"
              "   (MovingAI, longest scenario)")
    else:
        print("(../shared/benchmarks not found: MovingAI 512x512 run skipped)")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_t, ax_m) = plt.subplots(1, 2, figsize=(10, 4))
    for kind in ("open", "random"):
        cells = [m["cells"] for k, m in rows if k == kind]
        ax_t.loglog(cells, [m["run"] for k, m in rows if k == kind], "o-", label=kind)
        ax_m.loglog(cells, [m["peak"] / 2**20 for k, m in rows if k == kind], "o-", label=kind)
    ax_t.set(xlabel="cells", ylabel="run seconds (50 ants x 80 iterations)", title=f"{args.algorithm}: time")
    ax_m.set(xlabel="cells", ylabel="peak traced MiB", title="memory (linear in cells)")
    for ax in (ax_t, ax_m):
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(f"\nfigure: {args.out}")


if __name__ == "__main__":
    main()
