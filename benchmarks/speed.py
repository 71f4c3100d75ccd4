"""Speed of the colony engine: nanoseconds per ant step by map size and threads.

A plain script, not a test: it prints tables. For each map at Table 1's parameters (50 ants
x 80 iterations, corner to corner, after a warm-up run), the median over seeds of the
whole-run time and of nanoseconds per ant step, with 1 and 2 threads (``plan(threads=)``;
the result is the same for any thread count, which the script checks too). Maps:

- ``demo30``, the paper's 30 x 30 grid, the yardstick of the ratio column;
- ``random N`` (N = 256, 512, 1024): 20 % of the cells blocked at random. The ants of the
  paper's rules deadlock after 10-30 steps on such maps (no ant arrives), so fixed per-run
  and per-iteration costs weigh most here;
- ``open N``: no obstacle; walks are long (about 115 steps for ``aco``, whose ants trap
  themselves in their own trail, 340-1200 for ``tiaco``), the rows where an iteration can
  walk enough (20,000 cells) for threads to start.

``ns/step`` is wall time, ``cpu ns`` this process's CPU time (every thread) per step: on a
machine shared with other work the first also counts the waits for a core. ``ratio`` is
cpu ns over demo30's (same algorithm and threads); ``x1 thread`` is the wall time with
1 thread over this row's. Then one iteration's walks alone on an open map, by thread
count (the fastest of 15: what the walks take on free cores); the kernels' compile time
(fresh processes: cold, empty numba cache; warm, loading it) and, with ``--python``, the
per-ant Python loop that peer projects write, on demo30 and random 256.

    python benchmarks/speed.py [--sizes 256,512,1024] [--threads 1,2] [--repeats 3] [--walks-size 512] [--python]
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
from antpath.aco.colony import PARALLEL_MIN_CELLS
from antpath.aco.heuristic import edge_heuristic
from antpath.aco.presets import PRESETS
from antpath.grid import MOVE_COST, GridMap

TABLE1 = PRESETS["tiaco"]
ALGORITHMS = ("aco", "tiaco")


def random_map(size: int, density: float, seed: int = 0) -> GridMap:
    """A square map with ``density`` of its cells blocked at random; the corners free."""
    blocked = np.random.default_rng(seed).random((size, size)) < density
    blocked[0, 0] = blocked[-1, -1] = False
    return GridMap(blocked, name=f"{'random' if density else 'open'} {size}")


def threaded_iterations(result, threads: int) -> int:
    """Iterations that walked on threads: those after one whose walks entered PARALLEL_MIN_CELLS cells."""
    if threads == 1:
        return 0
    h = result.history
    cells = [s - 2 * r + TABLE1.ants for s, r in zip(h["steps"], h["retreats"])]  # steps = cells - ants + 2 retreats
    return sum(1 for c in cells[:-1] if c >= PARALLEL_MIN_CELLS)


def measure(grid: GridMap, algorithm: str, threads: int, seeds: range) -> dict:
    """Median run time, ns per ant step (wall and CPU) and steps per walk over ``seeds``; the paths, to compare."""
    antpath.plan(grid, algorithm=algorithm, seed=0, iterations=2, threads=threads, optimum=False)  # warm-up
    runs, cpu = [], []
    for s in seeds:
        t0 = time.process_time()  # every thread of this process; wall time above it means waiting for a core
        runs.append(antpath.plan(grid, algorithm=algorithm, seed=s, threads=threads, optimum=False))
        cpu.append(time.process_time() - t0)
    walks = TABLE1.ants * TABLE1.iterations
    return dict(
        seconds=statistics.median(r.seconds for r in runs),
        ns_step=statistics.median(r.seconds / sum(r.history["steps"]) * 1e9 for r in runs),
        cpu_ns_step=statistics.median(c / sum(r.history["steps"]) * 1e9 for c, r in zip(cpu, runs)),
        steps_walk=statistics.median(sum(r.history["steps"]) / walks for r in runs),
        arrived=statistics.median(sum(r.history["arrived"]) / walks for r in runs),
        threaded=statistics.median(threaded_iterations(r, threads) / TABLE1.iterations for r in runs),
        paths=[r.path for r in runs],
    )


def speed_table(sizes: list[int], threads: list[int], repeats: int) -> None:
    maps = [antpath.load_map("demo30")]
    maps += [random_map(n, 0.2) for n in sizes] + [random_map(n, 0.0) for n in sizes]
    header = (f"{'map':>11} {'algorithm':>9} {'threads':>7} {'on threads':>10} {'run ms':>9} {'steps/walk':>10} "
              f"{'arrived':>7} {'ns/step':>8} {'cpu ns':>7} {'ratio':>6} {'x1 thread':>9}")
    print(header)
    print("-" * len(header))
    yardstick: dict[tuple[str, int], float] = {}
    for grid in maps:
        name = grid.name if grid.name != "demo30.txt" else "demo30"
        for algorithm in ALGORITHMS:
            single: dict | None = None
            for t in threads:
                m = measure(grid, algorithm, t, range(repeats))
                yardstick.setdefault((algorithm, t), m["cpu_ns_step"])
                single = single or m
                if m["paths"] != single["paths"]:
                    raise SystemExit(f"{name} {algorithm}: {t} threads gave other paths than {threads[0]}")
                ratio = m["cpu_ns_step"] / yardstick[algorithm, t]
                print(f"{name:>11} {algorithm:>9} {t:>7} {m['threaded']:10.0%} {m['seconds'] * 1e3:9.1f} "
                      f"{m['steps_walk']:10.1f} {m['arrived']:7.0%} {m['ns_step']:8.1f} {m['cpu_ns_step']:7.1f} {ratio:6.2f} "
                      f"{single['seconds'] / m['seconds']:8.2f}x", flush=True)
    print("\nns/step: the run's wall time per ant step (result.seconds); cpu ns: this process's CPU time per step,")
    print("every thread counted (below ns/step x threads: the threads waited for a core, the machine being busy).")
    print(f"on threads: the iterations that walked on threads (after one that entered {PARALLEL_MIN_CELLS:,} cells; "
          "elsewhere 2 threads\nrun the one-thread kernel, and their x1 thread is the machine's noise). "
          "ratio = cpu ns over demo30's (same\nalgorithm and threads): the work per step, whatever else runs;")
    print(f"x1 thread = wall time with {threads[0]} thread(s) over this row's. Same paths for every thread count: checked.")
    print("Targets: 256^2 and 1024^2 within 1.5x demo30's ns/step; 2 threads >= 1.6x one thread on 512^2 and larger.")


def walk_scaling(size: int, threads: list[int], repeats: int = 15) -> None:
    """One iteration's walks alone (tiaco, open map, from iteration 41), the fastest of ``repeats``.

    The fastest of many short calls is the time the walks take when the cores are free: a
    busy machine only ever adds to it. Every thread count walks its own colony, the same
    one (same seed, 40 iterations run), through the same iterations.
    """
    import numba

    from antpath.aco import colony, kernel

    colony.ensure_compiled(parallel=True)
    grid, goal = random_map(size, 0.0), (size - 1, size - 1)
    runs = {}
    for t in threads:
        c = colony._setup(grid, (0, 0), goal, TABLE1, 1, {}, threads=t)
        record = colony._Record()
        for n in range(1, 41):
            colony._iterate(c, n, record, None)
        runs[t] = c
    fastest = {t: float("inf") for t in threads}
    cells = {t: [] for t in threads}
    before = numba.get_num_threads()
    for n in range(41, 41 + repeats):
        for t, c in runs.items():
            walk = kernel.construct_walks if t == 1 else kernel.construct_walks_parallel
            numba.set_num_threads(min(t, numba.config.NUMBA_NUM_THREADS))
            t0 = time.perf_counter()
            counts = walk(c.walk_map, c.tau.lazy(), c.walk_rule, c.start, c.goal, TABLE1.ants, c.seed_word, n, c.out)
            fastest[t] = min(fastest[t], time.perf_counter() - t0)
            cells[t].append(counts[2])
    numba.set_num_threads(before)
    if any(cells[t] != cells[threads[0]] for t in threads):
        raise SystemExit("the threaded walks differ from the one-thread walks")
    per = statistics.mean(cells[threads[0]])
    print(f"one iteration's walks alone (open {size}, tiaco, iterations 41-{40 + repeats}, {per:,.0f} cells each, "
          f"fastest of {repeats}):")
    for t in threads:
        print(f"  {t} thread(s): {fastest[t] * 1e3:6.2f} ms  ({fastest[threads[0]] / fastest[t]:.2f}x)")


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


def python_table(repeats: int) -> None:
    """The compiled colony (1 thread) against the per-ant Python loop, basic ACO."""
    header = f"{'map':>11} {'ns/step':>8} {'py ns/step':>11} {'speed-up':>9}"
    print(header)
    print("-" * len(header))
    for grid, iterations in ((antpath.load_map("demo30"), 80), (random_map(256, 0.2), 2)):
        ns_step = measure(grid, "aco", 1, range(repeats))["ns_step"]
        py_seconds, _, py_steps, _ = python_colony(grid, TABLE1.ants, iterations, 0)
        py_ns_step = py_seconds / max(py_steps, 1) * 1e9
        name = grid.name if grid.name != "demo30.txt" else "demo30"
        print(f"{name:>11} {ns_step:8.1f} {py_ns_step:11.1f} {py_ns_step / ns_step:8.0f}x", flush=True)
    print("speed-up = Python loop ns/step / compiled ns/step, same map, ants and heuristic "
          "(the loop runs 2 iterations on random 256).")


def compile_seconds() -> list[tuple[float, float]]:
    """[(cold, warm) of the one-thread kernels, (cold, warm) of the threaded one], each pair in fresh processes."""
    code = "from antpath.aco.colony import ensure_compiled; print(ensure_compiled(), ensure_compiled(parallel=True))"
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        runs = [[float(x) for x in subprocess.run([sys.executable, "-c", code], env=env, check=True,
                                                  capture_output=True, text=True).stdout.split()] for _ in range(2)]
    return [(runs[0][0], runs[1][0]), (runs[0][1], runs[1][1])]


def _numbers(text: str) -> list[int]:
    return [int(part) for part in text.split(",") if part.strip()]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sizes", type=_numbers, default=[256, 512, 1024], help="map sizes besides demo30")
    parser.add_argument("--threads", type=_numbers, default=[1, 2], help="thread counts (the first is the baseline)")
    parser.add_argument("--repeats", type=int, default=3, help="seeds per row (medians are reported)")
    parser.add_argument("--walks-size", type=int, default=512,
                        help="open map of the walks-alone timing (512: tiaco's iterations walk ~74,000 cells)")
    parser.add_argument("--python", action="store_true", help="also time the per-ant Python loop")
    parser.add_argument("--no-compile", action="store_true", help="skip the compile-time line")
    args = parser.parse_args()
    # the table is wall time: on a machine shared with other work it says so
    print(f"{os.cpu_count()} cores; load average {os.getloadavg()[0]:.1f} at the start", flush=True)
    if not args.no_compile:
        (cold, warm), (cold_threads, warm_threads) = compile_seconds()
        print(f"kernel compile: {cold:.2f} s cold (empty cache), {warm:.2f} s warm (cache load), once per process; "
              f"the threaded walk kernel, on its first use: {cold_threads:.2f} s cold, {warm_threads:.2f} s warm\n")
    speed_table(args.sizes, args.threads, args.repeats)
    if len(args.threads) > 1:
        print()
        walk_scaling(args.walks_size, args.threads)
    if args.python:
        print()
        python_table(args.repeats)
    print(f"\nload average {os.getloadavg()[0]:.1f} at the end")


if __name__ == "__main__":
    main()
