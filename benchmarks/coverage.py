"""The cleaning-coverage targets (issues 11 and 15), measured on the shared and the generated floor plans.

A plain script, not a test: it prints a markdown table, one row per map and robot radius,
and the command that made it. Per row, against the contract of docs/coverage.md:

- coverage of the sweepable cells and of all free cells (target >= 99.0 % of sweepable);
- path points outside the reachable set or on a forbidden cell, and the validator's problem
  count (moves, corner cuts, dock to dock) (target 0 and 0);
- overlap, the mean passes over covered cells, and the wall strip's share of the sweepable
  area (the cells only the boundary reaches: where it is most of the floor, passes are many);
- length / (sweepable area / tool width): 1.0 is a perfect single sweep;
- turns over 30 degrees and execution time (length / 0.3 m/s + rotation / 0.52 rad/s), also
  per square metre cleaned, beside the landed planner's before the lane redesign
  (``--before FILE``: rows of ``benchmarks/coverage_before.py``) and the two plain baselines
  on the same map: lanes + mop-up (``edges=False, order="greedy"``) and walls first with a
  greedy order (``order="greedy"``);
- the plan's driven time beside the yardstick's plan (each room ordered by the yardstick);
- end-to-end seconds (compile time and the yardstick apart) and seconds per stage.

Maps: the shared ROS floor plans in ``../shared/benchmarks/floorplans`` (aws_small_house,
aws_bookstore, nav2 depot with ``depot_keepout.yaml`` as its keepout mask, nav2
warehouse, turtlebot3), skipped with a message when that folder is absent, and N plans of
``antpath generate floorplan`` (seeds 0..N-1, 14 x 10 m at 0.05 m; odd seeds with keepout
zones). Radii 0.15 m and 0.3 m, tool width 2r, default options otherwise.

    python benchmarks/coverage.py                  # every shared map, 10 generated plans
    python benchmarks/coverage.py --quick          # turtlebot3, aws_small_house, 2 generated plans
    python benchmarks/coverage.py --generated 4 --radii 0.3 --order nn2opt --jsonl rows.jsonl --figures figs/
    python benchmarks/coverage.py --ablation       # the colony's switches, 10 generated plans x 10 seeds

``--ablation`` measures the ordering alone: each generated plan is planned once at r = 0.15 m
(the rooms chained by an nn2opt ordering), and its rooms' instances (``CoverResult.instances``)
are re-solved by the colony with each of the paper's ideas switched, over 10 colony seeds,
beside the yardstick (solved once per plan) and nearest neighbour + 2-opt on the same instances.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shlex
import sys
import time
import traceback
from pathlib import Path

import numpy as np

import antpath
from antpath.coverage.planner import STAGES, cover, solve
from antpath.coverage.validate import validate_cover_path
from antpath.io.floorplan import generate_floorplan
from antpath.viz.coverage import save_cover_figure

FLOORPLANS = Path(__file__).resolve().parents[1].parent / "shared" / "benchmarks" / "floorplans"
#: label, map, keepout mask (relative to FLOORPLANS)
SHARED = (
    ("aws_small_house", "aws_small_house/map.yaml", None),
    ("aws_bookstore", "aws_bookstore/map.yaml", None),
    ("depot+keepout", "nav2/depot.yaml", "nav2/depot_keepout.yaml"),
    ("warehouse", "nav2/warehouse.yaml", None),
    ("turtlebot3", "turtlebot3/map.yaml", None),
)
QUICK_SHARED = ("turtlebot3", "aws_small_house")
TARGETS = dict(coverage=0.99)
#: issue 15's medians per radius: overlap, length ratio
MEDIAN_TARGETS = {0.15: (1.30, 1.20), 0.3: (1.50, 1.40)}
#: the plain baselines every row is set beside (planned without the yardstick)
BASELINES = (("lanes+mop-up", dict(edges=False, order="greedy")), ("walls+greedy", dict(order="greedy")))
#: --ablation: the colony's switches (order/colony.py; defaults adaptive_rho off, the others on)
ABLATION = (
    ("defaults", {}),
    ("adaptive_rho on", dict(adaptive_rho=True)),
    ("beta 3 (the default until measured here)", dict(beta=3.0)),
    ("high_quality off", dict(high_quality=False)),
    ("weakening off", dict(weakening=False)),
    ("local_search off", dict(local_search=False)),
    ("local_search off + adaptive_rho on", dict(local_search=False, adaptive_rho=True)),
    ("local_search off + high_quality off", dict(local_search=False, high_quality=False)),
)
ABLATION_RADIUS_M = 0.15
ABLATION_SEEDS = range(10)


def cases(args: argparse.Namespace) -> list[tuple[str, antpath.GridMap, object]]:
    """(label, grid, keepout) for every map of the run."""
    out = []
    wanted = set(args.maps.split(",")) if args.maps else (set(QUICK_SHARED) if args.quick else None)
    if not FLOORPLANS.is_dir():
        print(f"(shared floor plans skipped: {FLOORPLANS} not found beside the checkout)\n")
    else:
        for label, map_file, keepout in SHARED:
            if wanted is None or label in wanted:
                out.append((label, antpath.load_map(FLOORPLANS / map_file),
                            str(FLOORPLANS / keepout) if keepout else None))
    for seed in range(args.generated):
        plan = generate_floorplan(seed, keepout=seed % 2 == 1)
        label = f"generated seed {seed}" + (" +keepout" if plan.keepout is not None else "")
        out.append((label, plan.grid, plan.keepout))
    return out


def measure(label: str, grid: antpath.GridMap, keepout, radius_m: float, args: argparse.Namespace) -> dict:
    """One plan and its figures; an error becomes a row saying so."""
    row = dict(map=label, radius_m=radius_m, cells=grid.n_cells)
    try:
        t0 = time.perf_counter()
        r = cover(grid, robot_radius_m=radius_m, keepout=keepout, order=args.order, seed=args.seed,
                  yardstick=not args.no_yardstick)
        wall = time.perf_counter() - t0
        base = {} if args.no_baselines else {
            name: cover(grid, robot_radius_m=radius_m, keepout=keepout, seed=args.seed, yardstick=False, **kw)
            for name, kw in BASELINES}
    except Exception as exc:  # a benchmark reports every map, also the one that fails
        traceback.print_exc(file=sys.stderr)
        return dict(row, error=f"{type(exc).__name__}: {' '.join(str(exc).split())[:120]}")
    if args.figures:
        name = "".join(ch if ch.isalnum() else "_" for ch in label).strip("_")
        args.figures.mkdir(parents=True, exist_ok=True)
        save_cover_figure(grid, r, args.figures / f"{name}_r{radius_m:g}.png", force=True)
    path = np.asarray(r.path)
    bad = ~r.reachable[path[:, 0], path[:, 1]]
    if r.forbidden is not None:
        bad |= np.asarray(r.forbidden)[path[:, 0], path[:, 1]]
    problems = validate_cover_path(path, r.reachable, dock=r.start, forbidden=r.forbidden, limit=10**9,
                                   blocked=~r.free, radius=r.parameters["robot_radius_cells"])
    sweepable_m2 = int(r.sweepable.sum()) * grid.resolution**2
    strip = float((r.sweepable & ~r.reachable).sum() / max(1, r.sweepable.sum()))
    cleaned_m2 = r.counts["covered"] * grid.resolution**2
    tool_m = r.parameters.get("tool_width_m", 2 * radius_m)
    return dict(
        row, rooms=r.counts["rooms"], cells=r.counts["cells"], coverage=r.coverage, coverage_free=r.coverage_free,
        outside=int(bad.sum()), strip=strip, rotations_30=r.rotations_30, cleaned_m2=cleaned_m2,
        baselines={k: dict(execution_s=b.execution_s, coverage=b.coverage, overlap=b.overlap) for k, b in base.items()},
        problems=len(problems), overlap=r.overlap, length_m=r.length_m,
        length_ratio=r.length_m / (sweepable_m2 / tool_m) if sweepable_m2 else float("nan"),
        execution_s=r.execution_s, order=r.order, order_cost=r.order_cost, yardstick_cost=r.yardstick_cost,
        yardstick_method=r.yardstick_method, gap=r.order_gap, seconds=r.seconds,
        compile_seconds=r.compile_seconds, wall_seconds=wall,
        stages={k: r.stage_seconds.get(k, 0.0) for k in (*STAGES, "yardstick")},
    )


def _mark(ok: bool) -> str:
    return "" if ok else " ✗"


def _before(row: dict, before: dict) -> dict | None:
    return before.get((row["map"], round(row["radius_m"], 3)))


def _cell(row: dict, before: dict) -> str:
    if "error" in row:
        return f"| {row['map']} | {row['radius_m']:g} | error: {row['error']} |" + " |" * 16
    was = _before(row, before)
    yard = "" if row["yardstick_cost"] is None else f"{row['yardstick_cost']:.0f}"
    gap = "" if row["gap"] is None else f"{row['gap']:+.2%}"
    stages = " / ".join(f"{row['stages'][k]:.2f}" for k in STAGES)
    base = " / ".join(f"{b['execution_s']:.0f}{_mark(row['execution_s'] < b['execution_s'])}"
                      for b in row["baselines"].values()) or "-"
    exec_was = rot_was = "-"
    if was:
        exec_was = f"{was['execution_s']:.0f}{_mark(row['execution_s'] <= 0.5 * was['execution_s'])}"
        rot_was = f"{was['rotations_30']}{_mark(row['rotations_30'] <= 0.4 * was['rotations_30'])}"
        exec_was += f" ({row['execution_s'] / was['execution_s']:.2f}x)"
        rot_was += f" ({row['rotations_30'] / was['rotations_30']:.2f}x)"
    m2 = row["cleaned_m2"] or float("nan")
    return (
        f"| {row['map']} | {row['radius_m']:g} "
        f"| {row['coverage']:.2%}{_mark(row['coverage'] >= TARGETS['coverage'])} | {row['coverage_free']:.2%} "
        f"| {row['outside']}{_mark(row['outside'] == 0)} | {row['problems']}{_mark(row['problems'] == 0)} "
        f"| {row['overlap']:.2f}{_mark(row['overlap'] <= 1.8)} | {row['strip']:.0%} | {row['length_ratio']:.2f} "
        f"| {row['rotations_30']} | {rot_was} | {row['rotations_30'] / m2:.2f} "
        f"| {row['execution_s']:.0f} | {exec_was} | {row['execution_s'] / m2:.1f} | {base} "
        f"| {yard} | {gap} | {row['seconds']:.2f} | {row['compile_seconds']:.2f} | {stages} |"
    )


def print_table(rows: list[dict], before: dict) -> None:
    names = " / ".join(name for name, _ in BASELINES)
    print("| map | r m | coverage of sweepable | coverage of free | points outside reachable "
          "| validator problems | overlap | wall strip share | length / (A/w) | turns > 30° | before | turns per m² "
          f"| execution s | before | s per m² | {names} execution s | yardstick plan s | gap | seconds | compile s "
          f"| {' / '.join(STAGES)} s |")
    print("|" + "---|" * 20)
    for row in rows:
        print(_cell(row, before))
    done = [r for r in rows if "error" not in r]
    print("\n✗ = misses its target: coverage >= 99.0 %, 0 outside, 0 problems, overlap <= 1.8, turns at most "
          "0.4x and execution at most 0.5x of before, execution below each baseline's.")
    for radius, (overlap, ratio) in MEDIAN_TARGETS.items():
        at = [r for r in done if abs(r["radius_m"] - radius) < 1e-9]
        if at:
            mo, mr = np.median([r["overlap"] for r in at]), np.median([r["length_ratio"] for r in at])
            print(f"r = {radius:g} m, {len(at)} rows: median overlap {mo:.2f} (target <= {overlap:.2f}"
                  f"{'' if mo <= overlap else ', missed'}), median length {mr:.2f} x A/w (target <= {ratio:.2f}"
                  f"{'' if mr <= ratio else ', missed'}), median {np.median([r['execution_s'] / r['cleaned_m2'] for r in at]):.1f}"
                  f" s and {np.median([r['rotations_30'] / r['cleaned_m2'] for r in at]):.2f} turns per m² cleaned.")
    gaps = [r["gap"] for r in done if r["gap"] is not None]
    if gaps:
        print(f"Driven time against the yardstick's plan: median gap {np.median(gaps):+.2%}, worst {max(gaps):+.2%} "
              f"over {len(gaps)} rows.")
    if len(done) < len(rows):
        print(f"{len(rows) - len(done)} rows failed with an error.")


def ablation(n_plans: int) -> None:
    """The --ablation table: per switch setting, the colony's order cost over plans x seeds."""
    plans = []  # (instances, yardstick cost, nn2opt cost) per generated plan
    for seed in range(n_plans):
        plan = generate_floorplan(seed, keepout=seed % 2 == 1)
        r = cover(plan.grid, robot_radius_m=ABLATION_RADIUS_M, keepout=plan.keepout, order="nn2opt",
                  yardstick=False)
        ys = [solve(inst, "yardstick") for inst in r.instances]
        yard = sum(y.cost for y in ys)
        plans.append((r.instances, yard, sum(solve(inst, "nn2opt").cost for inst in r.instances)))
        exact = sum(y.optimal for y in ys)
        print(f"  generated seed {seed}: {len(r.instances)} rooms, {r.counts['cells']} cells, yardstick {yard:.2f} s "
              f"(proven optimal in {exact} of {len(ys)} rooms)", file=sys.stderr, flush=True)
    print(f"| colony (r = {ABLATION_RADIUS_M:g} m, {n_plans} generated plans x {len(ABLATION_SEEDS)} seeds) "
          "| median gap to yardstick | worst gap | median gap to nn2opt | pairs <= yardstick "
          "| pairs <= nn2opt | colony s per plan |")
    print("|---|---|---|---|---|---|---|")
    for name, switches in ABLATION:
        gaps, vs_nn, seconds = [], [], []
        for instances, yard, nn in plans:
            for colony_seed in ABLATION_SEEDS:
                t0 = time.perf_counter()
                cost = sum(solve(inst, "aco", seed=colony_seed, **switches).cost for inst in instances)
                seconds.append(time.perf_counter() - t0)
                gaps.append(cost / yard - 1.0)
                vs_nn.append(cost / nn - 1.0)
        n = len(gaps)
        print(f"| {name} | {np.median(gaps):+.2%} | {max(gaps):+.2%} | {np.median(vs_nn):+.2%} "
              f"| {sum(g <= 1e-9 for g in gaps)} of {n} | {sum(g <= 1e-9 for g in vs_nn)} of {n} "
              f"| {np.median(seconds):.2f} |", flush=True)
    yard_gaps = [nn / yard - 1.0 for _, yard, nn in plans]
    print(f"\nnn2opt against the yardstick on the same instances: median gap {np.median(yard_gaps):+.2%}, "
          f"worst {max(yard_gaps):+.2%} over {len(plans)} plans. Pairs <= yardstick: (plan, colony seed) "
          "pairs whose summed order cost is at most the yardstick's.")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true", help="turtlebot3, aws_small_house and 2 generated plans")
    parser.add_argument("--generated", type=int, default=None, help="generated plans, seeds 0..N-1 (default 10)")
    parser.add_argument("--maps", default="", help="comma-separated shared map labels (default: all)")
    parser.add_argument("--radii", default="0.15,0.3", help="robot radii in metres (default 0.15,0.3)")
    parser.add_argument("--order", default="aco", help="ordering method (default aco, the pipeline's default)")
    parser.add_argument("--seed", type=int, default=0, help="the ordering's seed (default 0)")
    parser.add_argument("--no-yardstick", action="store_true", help="skip the yardstick (faster, no gap column)")
    parser.add_argument("--no-baselines", action="store_true", help="skip the two plain baselines per row")
    parser.add_argument("--before", type=Path, help="JSON lines of the planner before the redesign "
                        "(benchmarks/coverage_before.py) to set beside each row")
    parser.add_argument("--jsonl", type=Path, help="also append one JSON object per row to this file")
    parser.add_argument("--figures", type=Path, metavar="DIR", help="also draw each plan to DIR/<map>_r<r>.png")
    parser.add_argument("--ablation", action="store_true",
                        help="the colony's switches over the generated plans at r = 0.15 m (ordering only)")
    args = parser.parse_args()
    if args.generated is None:
        args.generated = 2 if args.quick else 10
    radii = [float(v) for v in args.radii.split(",")]

    command = shlex.join(["python", "benchmarks/coverage.py", *sys.argv[1:]])
    print(f"command: `{command}`\n")
    print(f"machine: {platform.platform()}, {os.cpu_count()} cores, Python {platform.python_version()}, "
          f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}\n")
    if args.ablation:
        ablation(args.generated)
        return
    rows = []
    for label, grid, keepout in cases(args):
        for radius in radii:
            row = measure(label, grid, keepout, radius, args)
            rows.append(row)
            print(f"  {label} r={radius:g}: " + (row.get("error") or f"{row['coverage']:.2%} in {row['seconds']:.2f} s"),
                  file=sys.stderr, flush=True)
            if args.jsonl:
                with args.jsonl.open("a") as out:
                    out.write(json.dumps(row) + "\n")
    before = {}
    if args.before and args.before.exists():
        for line in args.before.read_text().splitlines():
            b = json.loads(line)
            before[(b["map"], round(b["radius_m"], 3))] = b
    print_table(rows, before)


if __name__ == "__main__":
    main()
