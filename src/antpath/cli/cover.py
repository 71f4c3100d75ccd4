"""``antpath cover``: a cleaning path over every reachable cell of a floor plan, dock to dock.

A thin layer over :func:`antpath.coverage.cover`: parse, plan, print a table (or JSON),
write the optional figure, animation and poses. Bad values raise
:class:`~antpath.errors.AntpathError` subclasses, which the main turns into one line
``antpath: error: ...`` and exit 2.

Examples
--------
>>> import argparse
>>> from antpath.cli.cover import add_parser, parse_pair
>>> parser = argparse.ArgumentParser(prog="antpath")
>>> add_parser(parser.add_subparsers(dest="command"))
>>> args = parser.parse_args(["cover", "demo20", "--robot-radius", "0.5", "--order", "nn2opt"])
>>> args.order, args.robot_radius, parse_pair("3,4", "--start", int)
('nn2opt', 0.5, (3, 4))
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
from typing import Any

from ..errors import InvalidParameter, OutputExists, OutsideMap
from .numbers import ascii_float, ascii_int

DESCRIPTION = """\
Plan a cleaning path that leaves the dock, passes the robot's footprint over every
floor cell it can reach, avoids keepout zones and returns (docs/coverage.md).

The robot is a disk of radius r (--robot-radius-m, default 0.15 m on a map with a
resolution; --robot-radius in cells), the tool w wide (--tool-width-m, default 2r).
Reachable: cells whose centre is farther than r from every obstacle centre, joined
to the dock without corner cutting. Sweepable: free cells within r of a reachable
centre. Coverage = covered sweepable / sweepable, covered meaning within r of the path.
Rooms are cleaned one at a time in boustrophedon lanes; the order of the cells and
the way each is entered is a generalized TSP solved by --order (aco: the ant colony,
nn2opt: nearest neighbour + 2-opt, best: the cheapest of aco, nn2opt and the
yardstick, all: one row per ordering); the yardstick's cost on the same instances
is printed beside it. The start defaults to a reachable cell near the map's origin."""

EPILOG = """\
output: one row per ordering: coverage %, path length m, execution time s
(length / speed + rotation / turn speed), order cost (transit metres of the chosen
order), yardstick cost, gap %, seconds (compile time and yardstick apart), then the
time of every stage. --json prints one object with every field of the result
(with --order all: {"results": [...]}, one object per ordering).

exit codes:
  0    a plan was made
  2    bad input (map, start not reachable, radius leaving nothing admissible,
       keepout mask or room labels of another shape, bad option): one line
       'antpath: error: ...' on stderr
  130  interrupted

examples:
  antpath cover ../shared/benchmarks/floorplans/aws_small_house/map.yaml --plot house.png
  antpath cover house.yaml --robot-radius-m 0.3 --order all
  antpath cover depot.yaml --keepout depot_keepout.yaml --json
  antpath cover house.yaml --start-m 0.5,1.0 --poses house_path.yaml --animate house.gif"""

ORDERS = ("aco", "nn2opt", "yardstick", "best", "greedy", "all")


def parse_pair(text: str | None, option: str, kind=int) -> tuple | None:
    """``"A,B"`` -> ``(A, B)`` as ``kind`` (None stays None).

    Raises
    ------
    InvalidParameter
        When the text is not two numbers of that kind.

    Examples
    --------
    >>> parse_pair("0.5,-1", "--start-m", float)
    (0.5, -1.0)
    """
    if text is None:
        return None
    parts = text.replace(" ", "").split(",")
    try:
        if len(parts) != 2:
            raise ValueError
        read = ascii_int if kind is int else ascii_float  # int("٣") is 3 and float("1_0") is 10
        pair = read(parts[0]), read(parts[1])
        if kind is float and not all(math.isfinite(v) for v in pair):
            raise ValueError
    except ValueError:
        what = "ROW,COL (two integers)" if kind is int else "X,Y (two numbers, metres)"
        raise InvalidParameter(f"{option} must be {what}, got {text!r}") from None
    return pair


def add_parser(subparsers: Any) -> None:
    """Add the ``cover`` sub-parser; its ``run`` default is :func:`run`."""
    p = subparsers.add_parser("cover", help="plan a cleaning path over every reachable cell (coverage)",
                              description=DESCRIPTION, epilog=EPILOG,
                              formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("map", metavar="MAP", help="floor plan (ROS .yaml, image, .npy, text grid, bundled name)")
    start = p.add_mutually_exclusive_group()
    start.add_argument("--start", metavar="R,C", help="dock cell ROW,COL (default: a reachable cell near the origin)")
    start.add_argument("--start-m", metavar="X,Y", help="dock position in metres in the map frame")
    radius = p.add_mutually_exclusive_group()
    radius.add_argument("--robot-radius-m", type=float, metavar="R", help="robot radius in metres (default 0.15)")
    radius.add_argument("--robot-radius", type=float, metavar="CELLS", help="robot radius in cells")
    p.add_argument("--tool-width-m", type=float, metavar="W", help="cleaning width in metres (default 2 x radius)")
    p.add_argument("--resolution", type=float, metavar="M",
                   help="metres per cell, for maps that declare none (text, .npy, images, .map): needed by "
                        "the lengths in metres (ROS maps declare their own)")
    p.add_argument("--keepout", metavar="MASK", help="Nav2 keepout mask (YAML+PGM) or map file of the same shape")
    p.add_argument("--rooms", default="auto", metavar="auto|none|LABELS",
                   help="auto: segment rooms (default); none: one room; or a labels image / .npy")
    p.add_argument("--sweep-angle", default="auto", choices=("auto", "0", "90"),
                   help="lane direction per room: auto (default), 0 (along x) or 90 (along y)")
    p.add_argument("--max-room-m2", type=float, default=60.0, metavar="A",
                   help="rooms above A m^2 are cleaned zone by zone (default 60)")
    p.add_argument("--no-edges", action="store_true",
                   help="no wall passes: lanes alone, the strips beside walls left to the mop-up (a baseline)")
    p.add_argument("--edges", action="store_true", help=argparse.SUPPRESS)  # walls first is the default now
    p.add_argument("--order", default="aco", choices=ORDERS, help="ordering method (default aco)")
    p.add_argument("--seed", type=int, metavar="S", help="random seed of the colony")
    p.add_argument("--lane-overlap-m", type=float, default=0.0, metavar="M",
                   help="metres by which neighbouring lanes overlap (default 0: a tool width apart; the raster "
                        "already shares one cell column between them)")
    p.add_argument("--speed-mps", type=float, default=0.3, metavar="V", help="driving speed for the execution time (0.3)")
    p.add_argument("--turn-speed-radps", type=float, default=0.52, metavar="W", help="turning speed (0.52 rad/s)")
    p.add_argument("--no-yardstick", action="store_true", help="skip the yardstick solve (faster)")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
    p.add_argument("--plot", metavar="FILE", help="write a figure of the plan and its coverage counts")
    p.add_argument("--animate", metavar="FILE.gif", help="write a GIF of the robot cleaning")
    p.add_argument("--poses", metavar="FILE", help="write the path as poses (.yaml/.json nav_msgs/Path, .csv)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Plan, print, write the optional outputs; the exit code (0), or raise an AntpathError.

    Raises
    ------
    AntpathError
        For every bad input (the main prints one line and exits 2).
    """
    from ..coverage import cover
    from ..coverage.space import xy_cell
    from ..io import load_map

    grid = load_map(args.map, resolution=args.resolution)
    _check_outputs(args)
    start = parse_pair(args.start, "--start", int)
    if args.start_m is not None:
        x, y = parse_pair(args.start_m, "--start-m", float)
        start = xy_cell(grid, x, y)
        if not grid.contains(start):
            x0, y0 = grid.origin
            raise OutsideMap(
                f"--start-m {x:g},{y:g} is outside the map (x {x0:g} to {x0 + grid.width * grid.resolution:g} m, "
                f"y {y0:g} to {y0 + grid.height * grid.resolution:g} m)")
    radius_note = ""
    radius_m = args.robot_radius_m
    if radius_m is None and args.robot_radius is None:
        radius_note = " (default)"
        radius_m = 0.15 if grid.resolution != 1.0 else None
    options = dict(robot_radius_m=radius_m, robot_radius=args.robot_radius, tool_width_m=args.tool_width_m,
                   keepout=args.keepout, rooms=args.rooms,
                   sweep_angle=args.sweep_angle if args.sweep_angle == "auto" else int(args.sweep_angle),
                   edges=not args.no_edges, seed=args.seed, lane_overlap_m=args.lane_overlap_m, speed_mps=args.speed_mps,
                   turn_speed_radps=args.turn_speed_radps, yardstick=not args.no_yardstick,
                   max_room_m2=args.max_room_m2)
    orders = ("aco", "nn2opt", "yardstick") if args.order == "all" else (args.order,)
    results = [cover(grid, start, order=o, **options) for o in orders]
    if args.json:
        out = results[0].to_dict() if len(results) == 1 else {"results": [r.to_dict() for r in results]}
        print(json.dumps(out))
    else:
        print(format_table(args.map, grid, results, radius_note))
    _write_outputs(args, grid, min(results, key=lambda r: r.order_cost if r.order_cost is not None else math.inf))
    return 0


def format_table(label: str, grid, results, radius_note: str = "") -> str:
    """The header lines, one row per ordering, and each row's stage times.

    Raises
    ------
    KeyError
        Never for results of :func:`antpath.coverage.cover`.
    """
    r0 = results[0]
    p, c = r0.parameters, r0.counts
    start_note = " (default: nearest the map origin)" if p.get("start_is_default") else ""
    lines = [
        f"map {label}: {grid.height}x{grid.width} cells at {grid.resolution:g} m",
        f"robot radius {p['robot_radius_m']:.3g} m ({p['robot_radius_cells']:.3g} cells){radius_note}, "
        f"tool {p['tool_width_m']:.3g} m, lanes every {p['lane_spacing_cells']} cells",
        f"dock {r0.start[0]},{r0.start[1]}{start_note}",
        f"rooms {c['rooms']}, cells {c['cells']}, lanes {c['lanes']}, ordering nodes {c['nodes']}; "
        f"sweepable {c['sweepable']} of {c['free']} free cells "
        f"({c['sweepable'] * grid.resolution ** 2:.1f} m^2)",
        "",
        f"{'order':<16} {'coverage %':>10} {'length m':>9} {'exec s':>8} {'order cost':>10} "
        f"{'yardstick':>9} {'gap %':>6} {'seconds':>8}",
    ]
    for r in results:
        gap = "-" if r.order_gap is None else f"{100 * r.order_gap:.2f}"
        ys = "-" if r.yardstick_cost is None else f"{r.yardstick_cost:.2f}"
        lines.append(f"{r.order:<16} {100 * r.coverage:>10.2f} {r.length_m:>9.1f} {r.execution_s:>8.0f} "
                     f"{r.order_cost:>10.2f} {ys:>9} {gap:>6} {r.seconds:>8.2f}")
    lines.append("")
    for r in results:
        stages = ", ".join(f"{k} {v:.3f}" for k, v in r.stage_seconds.items())
        lines.append(f"stages {r.order} (s): {stages}; compile {r.compile_seconds:.2f}")
    return "\n".join(lines)


def _check_outputs(args: argparse.Namespace) -> None:
    """Refuse an output path that is one of the inputs (the map or a mask)."""
    inputs = {Path(x).resolve() for x in (args.map, args.keepout, args.rooms) if x and Path(x).exists()}
    for option in ("plot", "animate", "poses"):
        target = getattr(args, option)
        if target and Path(target).resolve() in inputs:
            raise OutputExists(f"--{option} {target} is an input of this run; antpath never overwrites its inputs")


def _write_outputs(args: argparse.Namespace, grid, result) -> None:
    if args.plot:
        from ..viz.coverage import save_cover_figure

        save_cover_figure(grid, result, args.plot)
    if args.animate:
        from ..viz.coverage import save_cover_animation

        save_cover_animation(grid, result, args.animate)
    if args.poses:
        from ..coverage.poses import save_poses

        save_poses(result, args.poses)
