"""The ordering solvers on coverage-shaped GTSP instances: colony vs nn2opt vs the yardstick.

A plain script, not a test: it prints markdown tables (docs/ordering.md shows its output).
Instances come from :func:`antpath.coverage.order.generate.coverage_instance` (rooms with
doors, strip cells, 4 or 8 sweep variants per cell, asymmetric transits). Per instance: the
yardstick's cost, nn2opt's cost and gap, the colony's median / min / max cost over seeds
and its median gap, and median times (compile time apart). With ``--ablation``, a second
table: the colony's median gap with each rule switched in turn (adaptive rho on, the
others off; the defaults have adaptive rho off, the rest on), and the same without the
local search, where the pheromone rules carry the whole search.

    python benchmarks/ordering.py [--sizes 10,15,20,40,60,90,120] [--variants 4,8] [--seeds 10]
                                  [--ablation] [--time-limit 10] [--set beta=3 ...]

Gaps are (cost - yardstick) / yardstick; a negative gap means the solver beat the yardstick.
"""

from __future__ import annotations

import argparse
import statistics
import time

from antpath.coverage.order.colony import ensure_compiled
from antpath.coverage.order.generate import coverage_instance
from antpath.coverage.order.solve import solve_order

#: one rule switched at a time, from the defaults (adaptive rho off, the rest on)
ABLATION = {
    "default": {},
    "adaptive_rho on": {"adaptive_rho": True},  # formula 6 as printed: stage 2 = rho0**n
    "adaptive_rho on, rho0^(n/nTb)": {"adaptive_rho": True, "stage2": "n_over_ntb"},
    "adaptive_rho on, rho0^(nTb/n)": {"adaptive_rho": True, "stage2": "ntb_over_n"},
    "high_quality off": {"high_quality": False},
    "weakening off": {"weakening": False},
}


def parse_value(text: str):
    lowered = text.lower()
    if lowered in ("true", "false"):
        return lowered == "true"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def gap(cost: float, reference: float) -> float:
    g = 100.0 * (cost - reference) / reference
    return 0.0 if abs(g) < 0.005 else g  # no "-0.00" for a tie within rounding


def colony_runs(inst, seeds: int, params: dict) -> tuple[list[float], list[float]]:
    runs = [solve_order(inst, "aco", seed=s, **params) for s in range(seeds)]
    return [r.cost for r in runs], [r.seconds for r in runs]


def main_table(instances, seeds: int, params: dict, time_limit: float) -> dict:
    print("| clusters | variants | nodes | yardstick | method | s | nn2opt | gap % | aco median | min | max "
          "| median gap % | aco s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    refs = {}
    for (clusters, variants), inst in instances.items():
        ref = solve_order(inst, "yardstick", time_limit_s=time_limit)
        nn = solve_order(inst, "nn2opt")
        costs, secs = colony_runs(inst, seeds, params)
        med = statistics.median(costs)
        refs[clusters, variants] = ref.cost
        print(f"| {clusters} | {variants} | {inst.n_nodes} | {ref.cost:.2f} | {ref.method.removeprefix('yardstick-')} "
              f"| {ref.seconds:.2f} | {nn.cost:.2f} | {gap(nn.cost, ref.cost):+.2f} | {med:.2f} | {min(costs):.2f} "
              f"| {max(costs):.2f} | {gap(med, ref.cost):+.2f} | {statistics.median(secs):.3f} |", flush=True)
    return refs


def ablation_table(instances, refs: dict, seeds: int, params: dict) -> None:
    names = list(ABLATION)
    title = "local search off" if params.get("local_search") is False else "local search on"
    print(f"\n{title}: median gap % to the yardstick over {seeds} seeds\n")
    print("| clusters | variants | " + " | ".join(names) + " |")
    print("|---|---|" + "---|" * len(names))
    totals = {n: [] for n in names}
    for key, inst in instances.items():
        cells = []
        for name in names:
            costs, _ = colony_runs(inst, seeds, params | ABLATION[name])
            g = gap(statistics.median(costs), refs[key])
            totals[name].append(g)
            cells.append(f"{g:+.2f}")
        print(f"| {key[0]} | {key[1]} | " + " | ".join(cells) + " |", flush=True)
    print("| mean | | " + " | ".join(f"{statistics.mean(totals[n]):+.2f}" for n in names) + " |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sizes", default="10,15,20,40,60,90,120", help="clusters per instance, comma-separated")
    parser.add_argument("--variants", default="4,8", help="sweep variants per cell: 4, 8 or both")
    parser.add_argument("--seeds", type=int, default=10, help="colony seeds per instance")
    parser.add_argument("--instance-seed", type=int, default=1, help="seed of the instance generator")
    parser.add_argument("--time-limit", type=float, default=10.0, help="the OR-tools yardstick's time limit (s)")
    parser.add_argument("--ablation", action="store_true", help="also the table with each rule switched off")
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help="colony parameter")
    args = parser.parse_args()
    params = {k: parse_value(v) for k, v in (item.split("=", 1) for item in args.set)}
    t0 = time.perf_counter()
    compile_s = ensure_compiled()
    instances = {(c, v): coverage_instance(seed=args.instance_seed * 1000 + c, n_clusters=c, variants=v)
                 for c in map(int, args.sizes.split(",")) for v in map(int, args.variants.split(","))}
    print(f"colony parameters: defaults{' + ' + str(params) if params else ''}; {args.seeds} seeds; "
          f"compile {compile_s:.1f} s\n")
    refs = main_table(instances, args.seeds, params, args.time_limit)
    if args.ablation:
        ablation_table(instances, refs, args.seeds, params)
        ablation_table(instances, refs, args.seeds, params | {"local_search": False})
    print(f"\ntotal {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
