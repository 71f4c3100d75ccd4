"""``antpath generate floorplan``: write a seeded floor plan as a ROS map (YAML + PGM).

A thin layer over :func:`antpath.io.floorplan.generate_floorplan` and
:func:`~antpath.io.floorplan.save_floorplan`: parse, generate, write, say what was
written. Bad values raise :class:`~antpath.errors.AntpathError` subclasses, which the
main turns into one line ``antpath: error: ...`` and exit 2.

Examples
--------
>>> import argparse, tempfile, pathlib
>>> from antpath.cli.generate import add_parser
>>> parser = argparse.ArgumentParser(prog="antpath")
>>> add_parser(parser.add_subparsers(dest="command"))
>>> out = pathlib.Path(tempfile.mkdtemp()) / "flat.yaml"
>>> args = parser.parse_args(["generate", "floorplan", "--seed", "2", "--out", str(out),
...                           "--width-m", "6", "--height-m", "5", "--rooms", "1,2"])
>>> args.run(args)  # doctest: +ELLIPSIS
wrote .../flat.yaml and .../flat.pgm
...
0
"""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from ..errors import InvalidParameter
from ..io.floorplan import generate_floorplan, save_floorplan
from .cover import number, whole
from .numbers import ascii_int

DESCRIPTION = """\
Generate a furnished floor plan for coverage planning, as a ROS map_server map.

floorplan: rooms of varied sizes (at least 2.2 m a side) split by walls 0.10-0.15 m
thick, doors 0.8-1.0 m wide so that a robot of radius 0.3 m reaches every room,
furniture (sofas, beds, cabinets against walls; tables and chairs on legs; plant
pots), the unknown outside the outer wall. The same seed writes the same bytes.
OUT.yaml names OUT.pgm (254 free, 0 occupied, 205 unknown); with --keepout also
OUT_keepout.yaml/.pgm, a Nav2 keepout mask (occupied = forbidden). Existing files
are replaced only if antpath wrote them, or with --force."""

EPILOG = """\
examples:
  antpath generate floorplan --seed 7 --out house.yaml
  antpath generate floorplan --seed 3 --out flat.yaml --width-m 9 --height-m 7 --rooms 2,4
  antpath generate floorplan --seed 1 --out office.yaml --keepout --no-furniture
  antpath cover house.yaml --keepout house_keepout.yaml --plot house.png"""


def parse_rooms(text: str) -> tuple[int, int]:
    """``"MIN,MAX"`` (or one number N for exactly N) -> ``(MIN, MAX)``.

    Raises
    ------
    InvalidParameter
        Not one or two whole numbers.

    Examples
    --------
    >>> from antpath.cli.generate import parse_rooms
    >>> parse_rooms("3,6"), parse_rooms("4")
    ((3, 6), (4, 4))
    """
    parts = text.replace(" ", "").split(",")
    try:
        if len(parts) not in (1, 2):
            raise ValueError
        numbers = [ascii_int(p) for p in parts]  # int("٣") would be 3, int("1_0") 10
    except ValueError:
        raise InvalidParameter(f"--rooms must be MIN,MAX (two whole numbers) or N, got {text!r}") from None
    return numbers[0], numbers[-1]


def add_parser(subparsers: Any) -> None:
    """Add ``generate`` (with its one kind, ``floorplan``) to the command's sub-parsers."""
    p = subparsers.add_parser(
        "generate",
        help="generate test data (a furnished floor plan as a ROS map)",
        description=DESCRIPTION,
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    kinds = p.add_subparsers(dest="kind", metavar="KIND")
    kinds.required = True
    f = kinds.add_parser(
        "floorplan",
        help="rooms, walls, doors, furniture, optional keepout mask",
        description=DESCRIPTION,
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    f.add_argument("--seed", type=whole, required=True, metavar="N", help="random seed (same seed, same files)")
    f.add_argument("--out", required=True, metavar="FILE.yaml", help="the map's YAML (its .pgm goes beside it)")
    f.add_argument("--width-m", type=number, default=14.0, metavar="M", help="map width in metres (default 14)")
    f.add_argument("--height-m", type=number, default=10.0, metavar="M", help="map height in metres (default 10)")
    f.add_argument("--resolution", type=number, default=0.05, metavar="M",
                   help="metres per cell, 0.01-0.1 (default 0.05)")
    f.add_argument("--rooms", default="3,7", metavar="MIN,MAX", help="number of rooms (default 3,7)")
    f.add_argument("--no-furniture", action="store_true", help="empty rooms")
    f.add_argument("--keepout", action="store_true", help="add keepout zones and write OUT_keepout.yaml/.pgm")
    f.add_argument("--force", action="store_true", help="replace existing files antpath did not write")
    f.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Generate and write the plan, print the files and the plan's size; return 0.

    Raises
    ------
    InvalidParameter
        A bad --rooms, size, resolution or seed, or files that cannot be written.
    UnsupportedOutput
        --out does not end in .yaml or .yml.
    OutputExists
        A file to write exists and antpath did not write it (without --force).
    """
    plan = generate_floorplan(
        args.seed, width_m=args.width_m, height_m=args.height_m, resolution=args.resolution,
        rooms=parse_rooms(args.rooms), furniture=not args.no_furniture, keepout=args.keepout,
    )
    written = save_floorplan(plan, args.out, force=args.force)
    grid = plan.grid
    free_m2 = float((~grid.blocked).sum()) * grid.resolution**2
    print(f"wrote {written[0]} and {written[1]}")
    print(f"  {grid.width} x {grid.height} cells at {grid.resolution:g} m = "
          f"{grid.width * grid.resolution:g} x {grid.height * grid.resolution:g} m, "
          f"origin ({grid.origin[0]:g}, {grid.origin[1]:g})")
    sizes = np.bincount(plan.rooms.ravel())[1:] * grid.resolution**2
    print(f"  {plan.n_rooms} rooms ({', '.join(f'{a:.1f}' for a in sizes)} m^2), {len(plan.doors)} doors, "
          f"free area {free_m2:.1f} m^2")
    if plan.keepout is not None:
        zones = float(plan.keepout.sum()) * grid.resolution**2
        print(f"wrote {written[2]} and {written[3]} (keepout mask, {zones:.1f} m^2 forbidden)")
    return 0
