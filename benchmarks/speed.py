"""Speed of the colony engine against the per-ant Python loop that peer projects use.

A plain script, not a test: it prints a table. For each map (demo20, demo30, a 256x256
random map) at Table 1's parameters (50 ants x 80 iterations), after warm-up:
whole-run time, microseconds per ant walk, nanoseconds per ant step; and the same for a
straightforward per-ant Python loop written below (same map, same heuristic, same ants;
it runs fewer iterations on the big map and its per-walk figures are scaled), with the
ratio. Compile time is measured in fresh processes: cold (empty numba cache) and warm
(loading the cache).

    python benchmarks/speed.py [--repeats 5] [--python-iterations 80]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import antpath
from antpath.aco.heuristic import edge_heuristic
from antpath.aco.presets import PRESETS
from antpath.grid import MOVE_COST, GridMap

TABLE1 = PRESETS["tiaco"]


def random_map(size: int, density: float, seed: int) -> GridMap:
    blocked = np.random.default_rng(seed).random((size, size)) < density
    blocked[0, 0] = blocked[-1, -1] = False
    return GridMap(blocked, name=f"random{size}")


def python_colony(grid: GridMap, ants: int, iterations: int, seed: int):
    """Basic ACO as peer projects write it: a Python loop per ant and per step.

    Generous to the loop: the heuristic is precomputed and pheromone lives on a
    (cells x 8) array, not a dict of node pairs or an N^2 x N^2 matrix.
    Returns (seconds, walks, steps, best length).
    """
    rng = np.random.default_rng(seed)
    table = grid.neighbours()
    moves = table.cells.tolist()
    start, goal = 0, grid.n_cells - 1
    eta_beta = (edge_heuristic(table.cells, grid.width, goal, directional=True) ** TABLE1.beta).tolist()
    tau = [[TABLE1.initial_pheromone] * 8 for _ in range(grid.n_cells)]
    best = float("inf")
    walks = steps = 0
    t0 = time.perf_counter()
    for _ in range(iterations):
        finished = []
        for _ant in range(ants):
            cell, visited, path = start, {start}, []
            while cell != goal:
                options, weights = [], []
                for d in range(8):
                    j = moves[cell][d]
                    if j >= 0 and j not in visited:
                        options.append(d)
                        weights.append(tau[cell][d] ** TABLE1.alpha * eta_beta[cell][d])
                if not options:
                    break
                total = sum(weights)
                d = options[rng.choice(len(options), p=[w / total for w in weights])]
                path.append((cell, d))
                cell = moves[cell][d]
                visited.add(cell)
            walks += 1
            steps += len(path)
            if cell == goal:
                length = sum(MOVE_COST[d] for _, d in path)
                finished.append((path, length))
                best = min(best, length)
        for row in tau:
            for d in range(8):
                row[d] *= 1.0 - TABLE1.rho
        for path, length in finished:
            for cell, d in path:
                tau[cell][d] += TABLE1.q / length
    return time.perf_counter() - t0, walks, steps, best


def compile_seconds() -> tuple[float, float]:
    """(cold compile, warm cache load) of the kernels, each in a fresh process."""
    code = "from antpath.aco.colony import ensure_compiled; print(ensure_compiled())"
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        runs = [float(subprocess.run([sys.executable, "-c", code], env=env, check=True,
                                     capture_output=True, text=True).stdout) for _ in range(2)]
    return runs[0], runs[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=5, help="colony runs per map (median is reported)")
    parser.add_argument("--python-iterations", type=int, default=80,
                        help="iterations of the Python loop on the small maps (the 256x256 map runs 2)")
    args = parser.parse_args()

    cold, warm = compile_seconds()
    print(f"kernel compile: {cold:.2f} s cold (empty cache), {warm:.2f} s warm (cache load), once per process\n")
    maps = [antpath.load_map("demo20"), antpath.load_map("demo30"), random_map(256, 0.2, 0)]
    header = (f"{'map':>10} {'algorithm':>10} {'run ms':>9} {'us/walk':>8} {'ns/step':>8} "
              f"{'steps/walk':>10} {'py us/walk':>11} {'py ns/step':>11} {'speed-up':>9}")
    print(header)
    print("-" * len(header))
    for grid in maps:
        for algorithm in ("aco", "tiaco"):
            antpath.plan(grid, algorithm=algorithm, seed=0, iterations=2)  # warm-up
            runs = [antpath.plan(grid, algorithm=algorithm, seed=s) for s in range(args.repeats)]
            seconds = statistics.median(r.seconds for r in runs)
            walks = TABLE1.ants * TABLE1.iterations
            steps = statistics.median(sum(r.history["steps"]) for r in runs)
            us_walk, ns_step = seconds / walks * 1e6, seconds / steps * 1e9
            line = (f"{grid.name:>10} {algorithm:>10} {seconds * 1e3:9.2f} {us_walk:8.2f} {ns_step:8.1f} "
                    f"{steps / walks:10.1f}")
            if algorithm == "aco":
                iterations = args.python_iterations if grid.n_cells < 10_000 else 2
                py_seconds, py_walks, py_steps, _ = python_colony(grid, TABLE1.ants, iterations, 0)
                py_us_walk, py_ns_step = py_seconds / py_walks * 1e6, py_seconds / max(py_steps, 1) * 1e9
                line += f" {py_us_walk:11.1f} {py_ns_step:11.1f} {py_ns_step / ns_step:8.0f}x"
            print(line, flush=True)
    print("\nspeed-up = Python loop ns/step / compiled ns/step, same map, ants and heuristic.")
    print("Targets: demo30 whole run < 50 ms; < 100 ns per ant step; >= 100x the Python loop.")


if __name__ == "__main__":
    main()
