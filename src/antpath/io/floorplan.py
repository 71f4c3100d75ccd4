"""Seeded floor plans for coverage tests and benchmarks: rooms, walls, doors, furniture.

A plan is drawn like a ROS map of a furnished flat: the unknown outside (grey, blocked),
an outer wall, interior walls 0.10-0.15 m thick splitting the building into rooms of
varied sizes (recursive splitting of a rectangle; half the plans lose a corner room and
become L-shaped), doors 0.8-1.0 m wide along a random spanning tree of the rooms (plus
the odd extra door, so some plans have loops), and furniture: sofas, beds and cabinets
against the walls, tables standing on four legs with chairs (four legs each), plant pots.
Solid furniture is drawn as an occupied outline around an unknown inside, as a laser
scan sees it. Optional keepout zones (a rug, a room corner) form a Nav2 keepout mask.

Every room stays reachable for the design robot, a disk of radius
:data:`DESIGN_RADIUS_M` (0.3 m): a piece of furniture or a keepout zone is kept only when
the admissible space (cell centres farther than 0.3 m from every blocked cell centre)
remains one 4-connected region touching every room. The same seed gives the same plan,
and :func:`save_floorplan` the same bytes.

Examples
--------
>>> import numpy as np
>>> from antpath.io.floorplan import generate_floorplan
>>> plan = generate_floorplan(3, width_m=8, height_m=6, rooms=(2, 3))
>>> plan.grid.shape, plan.grid.resolution, plan.grid.origin
((120, 160), 0.05, (-4.0, -3.0))
>>> 2 <= plan.n_rooms <= 3, len(plan.doors) >= plan.n_rooms - 1
(True, True)
>>> bool((generate_floorplan(3, width_m=8, height_m=6, rooms=(2, 3)).grid.blocked
...       == plan.grid.blocked).all())
True
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from scipy import ndimage

from ..errors import InvalidParameter, UnsupportedOutput
from ..grid import GridMap
from ..outputs import check_output, mark

Rect = tuple[int, int, int, int]  # (row0, col0, row1, col1), half-open, in cells

#: the robot every generated room is reachable for (metres)
DESIGN_RADIUS_M = 0.3
#: shortest side of a room (metres)
MIN_ROOM_M = 2.2
DOOR_M = (0.8, 1.0)
WALL_M = (0.10, 0.15)
OUTER_WALL_M = 0.15
#: unknown band around the building (metres)
MARGIN_M = 0.5
#: no furniture within this distance of a door (metres), so doors stay passable
DOOR_CLEARANCE_M = 0.9
#: ROS map_server pixel values (trinary, negate 0, map_saver's thresholds)
FREE, OCCUPIED, UNKNOWN = 254, 0, 205
MAX_CELLS = 25_000_000
_ATTEMPTS = 40


@dataclass(frozen=True, eq=False)
class FloorPlan:
    """A generated floor plan.

    Attributes
    ----------
    grid : GridMap
        Blocked = walls, furniture and the unknown outside; with resolution and origin.
    rooms : int array of the grid's shape
        The designed rooms, labelled 1..n (0 = walls, doors, outside).
    keepout : bool array or None
        Forbidden cells (Nav2 keepout zones), when asked for.
    unknown : bool array
        The blocked cells a scan would not see (outside, furniture insides): grey in the PGM.
    doors : tuple of (row0, col0, row1, col1)
        Each door opening through an interior wall, half-open cell rectangles.
    seed : int
    parameters : dict
        The arguments the plan was generated with.
    """

    grid: GridMap
    rooms: np.ndarray
    keepout: np.ndarray | None
    unknown: np.ndarray
    doors: tuple[Rect, ...]
    seed: int
    parameters: dict[str, Any] = field(default_factory=dict)

    @property
    def n_rooms(self) -> int:
        return int(self.rooms.max())

    def pixels(self) -> np.ndarray:
        """The ROS map image: 254 free, 0 occupied, 205 unknown (uint8)."""
        out = np.full(self.grid.shape, FREE, dtype=np.uint8)
        out[self.grid.blocked] = OCCUPIED
        out[self.unknown] = UNKNOWN
        return out


# -- parameters ------------------------------------------------------------------------
def _metres(value: Any, name: str, low: float, high: float) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)) \
            or not math.isfinite(value):
        raise InvalidParameter(f"{name} must be a finite number, got {value!r}")
    if not low <= value <= high:
        raise InvalidParameter(f"{name} must lie between {low:g} and {high:g}, got {value:g}")
    return float(value)


def _check(seed: Any, width_m: Any, height_m: Any, resolution: Any, rooms: Any) -> tuple[int, int]:
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InvalidParameter(f"seed must be a non-negative whole number, got {seed!r}")
    _metres(resolution, "resolution", 0.01, 0.1)
    for name, value in (("width_m", width_m), ("height_m", height_m)):
        _metres(value, name, 2 * MARGIN_M + 2 * OUTER_WALL_M + MIN_ROOM_M, 500.0)
    cells = (width_m / resolution) * (height_m / resolution)
    if cells > MAX_CELLS:
        raise InvalidParameter(
            f"a {width_m:g} x {height_m:g} m plan at {resolution:g} m per cell has {cells:,.0f} cells; "
            f"at most {MAX_CELLS:,} are generated (use a coarser resolution or a smaller plan)"
        )
    try:
        low, high = (int(v) for v in rooms)
        if any(isinstance(v, bool) or int(v) != v for v in rooms):
            raise ValueError
    except (TypeError, ValueError):
        raise InvalidParameter(f"rooms must be (min, max), two whole numbers, got {rooms!r}") from None
    if not 1 <= low <= high <= 60:
        raise InvalidParameter(f"rooms must satisfy 1 <= min <= max <= 60, got ({low}, {high})")
    return low, high


# -- rooms -------------------------------------------------------------------------------
def _split_rooms(rng: np.random.Generator, region: Rect, target: int, min_cells: int, wall: int) -> list[Rect]:
    """Split ``region`` into up to ``target`` rooms, each at least ``min_cells`` a side."""
    leaves = [region]
    while len(leaves) < target:
        sides = [(r1 - r0, c1 - c0) for r0, c0, r1, c1 in leaves]
        can = [max(h, w) >= 2 * min_cells + wall for h, w in sides]
        if not any(can):
            break
        area = np.array([h * w * ok for (h, w), ok in zip(sides, can)], dtype=float)
        i = int(rng.choice(len(leaves), p=area / area.sum()))  # big rooms split first
        r0, c0, r1, c1 = leaves.pop(i)
        h, w = sides[i]
        fits = [h >= 2 * min_cells + wall, w >= 2 * min_cells + wall]
        # across the longer side mostly, so rooms do not become corridors
        across_rows = fits[0] and (not fits[1] or (h >= w) == (rng.random() < 0.8))
        lo, hi = (r0, r1) if across_rows else (c0, c1)
        cut = int(rng.integers(lo + min_cells, hi - min_cells - wall + 1))
        if across_rows:
            leaves += [(r0, c0, cut, c1), (cut + wall, c0, r1, c1)]
        else:
            leaves += [(r0, c0, r1, cut), (r0, cut + wall, r1, c1)]
    return sorted(leaves)


def _shared_walls(leaves: list[Rect], wall: int, need: int) -> list[tuple[int, int, Rect, bool]]:
    """Pairs of rooms separated by one wall along at least ``need`` cells: (i, j, wall rect, vertical)."""
    pairs = []
    for i, a in enumerate(leaves):
        for j, b in enumerate(leaves):
            if a[3] + wall == b[1]:  # b right of a: a vertical wall
                lo, hi = max(a[0], b[0]), min(a[2], b[2])
                if hi - lo >= need:
                    pairs.append((i, j, (lo, a[3], hi, b[1]), True))
            if a[2] + wall == b[0]:  # b below a: a horizontal wall
                lo, hi = max(a[1], b[1]), min(a[3], b[3])
                if hi - lo >= need:
                    pairs.append((i, j, (a[2], lo, b[0], hi), False))
    return pairs


def _place_doors(rng: np.random.Generator, n: int, pairs: list, res: float) -> list[Rect] | None:
    """Doors along a random spanning tree of the rooms (and maybe one more); None if not connected."""
    parent = list(range(n))

    def root(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    edge = max(1, round(0.15 / res))  # jambs: a door does not start in a room's corner
    doors, extra = [], int(rng.random() < 0.4)
    for k in rng.permutation(len(pairs)):
        i, j, (r0, c0, r1, c1), vertical = pairs[k]
        joins = root(i) != root(j)
        if not joins and extra == 0:
            continue
        width = round(rng.uniform(*DOOR_M) / res)
        lo, hi = (r0, r1) if vertical else (c0, c1)
        if hi - lo < width + 2 * edge:
            continue
        extra -= not joins
        parent[root(i)] = root(j)
        at = int(rng.integers(lo + edge, hi - edge - width + 1))
        doors.append((at, c0, at + width, c1) if vertical else (r0, at, r1, at + width))
    if len({root(i) for i in range(n)}) != 1:
        return None
    return doors


def _drop_corner_room(rng: np.random.Generator, leaves: list[Rect], region: Rect) -> tuple[list[Rect], Rect]:
    """Remove one room at a corner of the building (an L-shaped plan); return it too."""
    corners = [
        i for i, (r0, c0, r1, c1) in enumerate(leaves)
        if (r0 == region[0] or r1 == region[2]) and (c0 == region[1] or c1 == region[3])
    ]
    gone = leaves[int(rng.choice(corners))]
    return [leaf for leaf in leaves if leaf != gone], gone


@dataclass
class _Canvas:
    """The plan being drawn: ROS pixel values, room labels, cells furniture must keep clear."""

    pixels: np.ndarray  # uint8: FREE, OCCUPIED, UNKNOWN
    rooms: np.ndarray  # int32 labels
    leaves: list[Rect]
    doors: list[Rect]
    near_door: np.ndarray  # bool: a door's approach, kept clear of furniture and keepout zones
    furnished: np.ndarray  # bool: the footprints of the furniture placed so far
    radius_cells: float


def _layout(rng: np.random.Generator, shape: tuple[int, int], res: float, rooms: tuple[int, int]) -> _Canvas | None:
    """Building, rooms and doors; None when this draw leaves the rooms unconnected."""
    height, width = shape
    margin, outer = round(MARGIN_M / res), max(1, round(OUTER_WALL_M / res))
    wall = max(1, round(rng.uniform(*WALL_M) / res))
    region = (margin + outer, margin + outer, height - margin - outer, width - margin - outer)
    target = int(rng.integers(rooms[0], rooms[1] + 1))
    cut_corner = target >= 3 and rng.random() < 0.5
    min_cells = round(MIN_ROOM_M / res)
    leaves = _split_rooms(rng, region, target + cut_corner, min_cells, wall)
    gone = None
    if cut_corner and len(leaves) == target + 1:
        leaves, gone = _drop_corner_room(rng, leaves, region)
    if len(leaves) < rooms[0]:
        return None
    pairs = _shared_walls(leaves, wall, round(DOOR_M[1] / res) + 2 * max(1, round(0.15 / res)))
    doors = _place_doors(rng, len(leaves), pairs, res)
    if doors is None:
        return None
    pixels = np.full(shape, UNKNOWN, dtype=np.uint8)
    pixels[margin:height - margin, margin:width - margin] = OCCUPIED
    labels = np.zeros(shape, dtype=np.int32)
    for k, (r0, c0, r1, c1) in enumerate(leaves, start=1):
        pixels[r0:r1, c0:c1] = FREE
        labels[r0:r1, c0:c1] = k
    for r0, c0, r1, c1 in doors:
        pixels[r0:r1, c0:c1] = FREE
    if gone is not None:  # the corner room and its stretch of outer wall become outside
        r0, c0, r1, c1 = gone
        r0, c0 = (margin if r0 == region[0] else r0), (margin if c0 == region[1] else c0)
        r1, c1 = (height - margin if r1 == region[2] else r1), (width - margin if c1 == region[3] else c1)
        pixels[r0:r1, c0:c1] = UNKNOWN
    near_door = np.zeros(shape, dtype=bool)
    reach = round(DOOR_CLEARANCE_M / res)
    for r0, c0, r1, c1 in doors:
        near_door[max(r0 - reach, 0):r1 + reach, max(c0 - reach, 0):c1 + reach] = True
    return _Canvas(pixels, labels, leaves, doors, near_door, np.zeros(shape, dtype=bool), DESIGN_RADIUS_M / res)


def _all_rooms_reachable(blocked: np.ndarray, rooms: np.ndarray, radius_cells: float) -> bool:
    """True when the admissible centres form one 4-connected region that enters every room.

    4-connected regions are also 8-connected without corner cutting, so this is the safe side
    of the coverage contract's reachability.
    """
    # cells outside the map are blocked: pad with a blocked ring before the distance transform
    free = np.pad(~blocked, 1, constant_values=False)
    admissible = ndimage.distance_transform_edt(free)[1:-1, 1:-1] > radius_cells
    _, n = ndimage.label(admissible)
    if n != 1:
        return False
    entered = np.unique(rooms[admissible])
    return bool(np.isin(np.arange(1, rooms.max() + 1), entered).all())


# -- furniture ---------------------------------------------------------------------------
def _solid(h: int, w: int) -> np.ndarray:
    """A solid piece as a scan sees it: occupied outline, unknown inside."""
    patch = np.full((h, w), OCCUPIED, dtype=np.uint8)
    if h > 2 and w > 2:
        patch[1:-1, 1:-1] = UNKNOWN
    return patch


def _legs(patch: np.ndarray, r0: int, c0: int, h: int, w: int, leg: int) -> None:
    """Four legs at the corners of an ``h`` x ``w`` rectangle of ``patch`` at (r0, c0)."""
    for r in (r0, r0 + h - leg):
        for c in (c0, c0 + w - leg):
            patch[r:r + leg, c:c + leg] = OCCUPIED


def _table_with_chairs(rng: np.random.Generator, res: float) -> np.ndarray:
    """A table on four legs, one or two chairs (four legs each) along both long sides."""
    cells = lambda metres: max(1, round(metres / res))  # noqa: E731
    th, tw = cells(rng.uniform(0.75, 1.0)), cells(rng.uniform(1.1, 1.8))
    chair, leg = cells(rng.uniform(0.40, 0.45)), cells(0.05)
    patch = np.full((th + 2 * chair, tw), FREE, dtype=np.uint8)
    _legs(patch, chair, 0, th, tw, leg)
    per_side = 1 if tw * res < 1.4 else 2
    for k in range(per_side):
        c = round(tw * (k + 1) / (per_side + 1)) - chair // 2
        for r in (0, chair + th):
            _legs(patch, r, c, chair, chair, cells(0.04))
    return np.rot90(patch, int(rng.integers(2))).copy()


def _pot(rng: np.random.Generator, res: float) -> np.ndarray:
    radius = rng.uniform(0.12, 0.25) / res
    n = int(math.ceil(2 * radius))
    rr, cc = np.mgrid[:n, :n] + 0.5 - n / 2
    return np.where(rr**2 + cc**2 <= radius**2, OCCUPIED, FREE).astype(np.uint8)


#: pieces against a wall: (name, depth range m, length range m, weight)
_AGAINST_WALL = (("sofa", (0.8, 0.95), (1.6, 2.4), 0.25), ("bed", (1.9, 2.1), (0.9, 1.8), 0.1),
                 ("cabinet", (0.35, 0.6), (0.8, 2.2), 0.3), ("counter", (0.6, 0.65), (1.4, 3.0), 0.1))


def _piece(rng: np.random.Generator, room: Rect, res: float) -> tuple[int, int, np.ndarray] | None:
    """One piece of furniture for ``room``: (row, col, patch), or None if it does not fit."""
    r0, c0, r1, c1 = room
    if rng.random() < 0.55:  # against a wall, its long side along it
        weights = np.array([w for *_, w in _AGAINST_WALL])
        _, depth, length, _ = _AGAINST_WALL[int(rng.choice(len(weights), p=weights / weights.sum()))]
        d, n = round(rng.uniform(*depth) / res), round(rng.uniform(*length) / res)
        side = int(rng.integers(4))  # top, bottom, left, right
        patch = _solid(d, n) if side < 2 else _solid(n, d)
    elif rng.random() < 0.5:
        patch, side = _table_with_chairs(rng, res), -1
    elif rng.random() < 0.5:
        patch, side = _solid(round(rng.uniform(0.5, 0.7) / res), round(rng.uniform(0.9, 1.2) / res)), -1
        patch = np.rot90(patch, int(rng.integers(2))).copy()
    else:
        patch, side = _pot(rng, res), -1
    h, w = patch.shape
    if h > r1 - r0 or w > c1 - c0:
        return None
    row, col = int(rng.integers(r0, r1 - h + 1)), int(rng.integers(c0, c1 - w + 1))
    if side == 0:
        row = r0
    elif side == 1:
        row = r1 - h
    elif side == 2:
        col = c0
    elif side == 3:
        col = c1 - w
    return row, col, patch


def _furnish(rng: np.random.Generator, canvas: _Canvas, res: float) -> None:
    """Place furniture room by room, keeping each piece only if every room stays reachable."""
    for room in canvas.leaves:
        area_m2 = (room[2] - room[0]) * (room[3] - room[1]) * res**2
        for _ in range(int(rng.integers(1, 2 + min(int(area_m2 // 7), 7)))):
            for _try in range(6):
                placed = _piece(rng, room, res)
                if placed is None:
                    continue
                row, col, patch = placed
                window = (slice(row, row + patch.shape[0]), slice(col, col + patch.shape[1]))
                if canvas.near_door[window].any() or canvas.furnished[window].any():
                    continue
                before = canvas.pixels[window].copy()
                canvas.pixels[window] = np.where(patch == FREE, before, patch)
                if _all_rooms_reachable(canvas.pixels != FREE, canvas.rooms, canvas.radius_cells):
                    canvas.furnished[window] = True
                    break
                canvas.pixels[window] = before


def _keepout_zones(rng: np.random.Generator, canvas: _Canvas, res: float) -> np.ndarray:
    """One or two no-go zones (a rug in a room, or a room's corner) that leave every room reachable."""
    forbidden = np.zeros(canvas.pixels.shape, dtype=bool)
    wanted, placed = 1 + int(rng.random() < 0.5), 0
    for _try in range(60):
        if placed == wanted:
            break
        r0, c0, r1, c1 = canvas.leaves[int(rng.integers(len(canvas.leaves)))]
        if rng.random() < 0.5:  # a rug, away from the walls
            h, w = round(rng.uniform(0.8, 1.4) / res), round(rng.uniform(1.0, 2.0) / res)
            gap = round(0.3 / res)
            if h + 2 * gap > r1 - r0 or w + 2 * gap > c1 - c0:
                continue
            row, col = int(rng.integers(r0 + gap, r1 - gap - h + 1)), int(rng.integers(c0 + gap, c1 - gap - w + 1))
        else:  # a corner of the room
            h = w = round(rng.uniform(0.6, 1.0) / res)
            row = r0 if rng.random() < 0.5 else r1 - h
            col = c0 if rng.random() < 0.5 else c1 - w
        window = (slice(row, row + h), slice(col, col + w))
        if canvas.near_door[window].any() or forbidden[window].any():
            continue  # a rug may lie under furniture, never across a door's approach
        trial = forbidden.copy()
        trial[window] = True
        if _all_rooms_reachable((canvas.pixels != FREE) | trial, canvas.rooms, canvas.radius_cells):
            forbidden, placed = trial, placed + 1
    return forbidden


# -- the public functions ------------------------------------------------------------------
def generate_floorplan(
    seed: int,
    *,
    width_m: float = 14.0,
    height_m: float = 10.0,
    resolution: float = 0.05,
    rooms: tuple[int, int] = (3, 7),
    furniture: bool = True,
    keepout: bool = False,
    origin: tuple[float, float] | None = None,
) -> FloorPlan:
    """A seeded floor plan: rooms, walls, doors, furniture and optional keepout zones.

    Parameters
    ----------
    seed : int
        Same seed and arguments, same plan (and the same bytes from :func:`save_floorplan`).
        The rooms, the furniture and the keepout zones draw from separate streams, so
        ``furniture=False`` or ``keepout=True`` keeps the same rooms and doors.
    width_m, height_m : float
        The map's extent in metres; the building fills it but for a 0.5 m unknown band.
    resolution : float
        Metres per cell, 0.01-0.1 (ROS maps: 0.05).
    rooms : (min, max)
        How many rooms to draw; each is at least 2.2 m a side, so a small plan may not
        hold ``max``.
    furniture : bool
        Sofas, beds, cabinets and counters against walls, tables on legs with chairs,
        coffee tables, plant pots.
    keepout : bool
        One or two no-go zones (a rug, a room's corner) in :attr:`FloorPlan.keepout`.
    origin : (x, y), optional
        Map-frame position of the lower-left corner in metres; default: the map's centre
        at (0, 0), as in a Gazebo world.

    Returns
    -------
    FloorPlan

    Raises
    ------
    InvalidParameter
        A seed that is not a whole number >= 0, a size or resolution out of range (or
        over 25 million cells), ``rooms`` not ``(min, max)`` with ``1 <= min <= max``,
        or ``min`` rooms that do not fit in the plan.

    Examples
    --------
    >>> from antpath.io.floorplan import generate_floorplan
    >>> plan = generate_floorplan(0, keepout=True)
    >>> plan.grid.shape, plan.keepout.shape == plan.grid.shape, bool(plan.keepout.any())
    ((200, 280), True, True)
    """
    low, high = _check(seed, width_m, height_m, resolution, rooms)
    res = float(resolution)
    shape = (round(height_m / res), round(width_m / res))
    layout_rng = np.random.default_rng([int(seed), 0])
    for _attempt in range(_ATTEMPTS):
        canvas = _layout(layout_rng, shape, res, (low, high))
        if canvas is not None:
            break
    else:
        raise InvalidParameter(
            f"{low} rooms of at least {MIN_ROOM_M:g} m a side, joined by doors, do not fit in a "
            f"{width_m:g} x {height_m:g} m plan; ask for fewer rooms or a larger plan"
        )
    if furniture:
        _furnish(np.random.default_rng([int(seed), 1]), canvas, res)
    forbidden = _keepout_zones(np.random.default_rng([int(seed), 2]), canvas, res) if keepout else None
    if origin is None:
        origin = (round(-shape[1] * res / 2, 6), round(-shape[0] * res / 2, 6))
    grid = GridMap(canvas.pixels != FREE, resolution=res, origin=origin, name=f"floorplan_seed{seed}")
    parameters = dict(seed=int(seed), width_m=float(width_m), height_m=float(height_m), resolution=res,
                      rooms=[low, high], furniture=bool(furniture), keepout=bool(keepout),
                      origin=[float(origin[0]), float(origin[1])])
    return FloorPlan(grid, canvas.rooms, forbidden, canvas.pixels == UNKNOWN, tuple(canvas.doors),
                     int(seed), parameters)


def _pgm(pixels: np.ndarray, comment: str) -> bytes:
    """Binary PGM with a comment line (map_server and pillow skip it)."""
    height, width = pixels.shape
    return f"P5\n# {comment}\n{width} {height}\n255\n".encode("ascii") + pixels.astype(np.uint8).tobytes()


def _ros_yaml(image: str, grid: GridMap, comment: str) -> str:
    info = {
        "image": image,
        "mode": "trinary",
        "resolution": float(grid.resolution),
        "origin": [float(grid.origin[0]), float(grid.origin[1]), 0.0],
        "negate": 0,
        "occupied_thresh": 0.65,
        "free_thresh": 0.196,  # map_saver's: 205 (unknown) is p = 0.19608, just above it
    }
    return f"# {comment}\n" + yaml.safe_dump(info, sort_keys=False, default_flow_style=None)


def floorplan_paths(path: str | os.PathLike, keepout: bool) -> list[Path]:
    """The files :func:`save_floorplan` writes for ``path``: YAML, PGM (and the keepout pair).

    Examples
    --------
    >>> from antpath.io.floorplan import floorplan_paths
    >>> [p.name for p in floorplan_paths("maps/house.yaml", keepout=True)]
    ['house.yaml', 'house.pgm', 'house_keepout.yaml', 'house_keepout.pgm']
    """
    path = Path(path)
    out = [path, path.with_suffix(".pgm")]
    if keepout:
        mask = path.with_name(f"{path.stem}_keepout{path.suffix}")
        out += [mask, mask.with_suffix(".pgm")]
    return out


def save_floorplan(plan: FloorPlan, path: str | os.PathLike, *, force: bool = False) -> list[Path]:
    """Write the plan as a ROS map_server YAML + PGM (and a Nav2 keepout mask beside it).

    ``house.yaml`` names ``house.pgm`` (254 free, 0 occupied, 205 unknown, map_saver's
    thresholds); with a keepout mask, ``house_keepout.yaml`` names ``house_keepout.pgm``,
    the same geometry with the forbidden cells occupied (0) and every other cell free
    (254), as Nav2's keepout filter reads it. ``antpath.load_map("house.yaml")`` gives
    back :attr:`FloorPlan.grid`.

    Parameters
    ----------
    plan : FloorPlan
    path : path ending in .yaml or .yml
    force : bool
        Replace existing files even when antpath did not write them.

    Returns
    -------
    list of Path
        The files written, the map's YAML first.

    Raises
    ------
    UnsupportedOutput
        ``path`` does not end in .yaml or .yml.
    OutputExists
        One of the files exists and is not a floor plan antpath wrote (and not ``force``).
    InvalidParameter
        A file cannot be written (no such folder, no permission).

    Examples
    --------
    >>> import tempfile, pathlib, antpath
    >>> from antpath.io.floorplan import generate_floorplan, save_floorplan
    >>> plan = generate_floorplan(1, width_m=6, height_m=5, rooms=(1, 2), keepout=True)
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> [p.name for p in save_floorplan(plan, folder / "flat.yaml")]
    ['flat.yaml', 'flat.pgm', 'flat_keepout.yaml', 'flat_keepout.pgm']
    >>> bool((antpath.load_map(folder / "flat.yaml").blocked == plan.grid.blocked).all())
    True
    """
    path = Path(path)
    if path.suffix.lower() not in (".yaml", ".yml"):
        raise UnsupportedOutput(
            f"cannot write floor plan {path}: a ROS map is a .yaml (or .yml) file naming its .pgm image"
        )
    targets = [check_output(p, "--out", kind="floorplan", force=force) for p in floorplan_paths(path, plan.keepout is not None)]
    seed_note = f"seed {plan.seed}, {plan.grid.width}x{plan.grid.height} cells"
    contents = [
        _ros_yaml(targets[1].name, plan.grid, f"{mark('floorplan')} ({seed_note}); ROS map_server map"),
        _pgm(plan.pixels(), f"{mark('floorplan')} ({seed_note})"),
    ]
    if plan.keepout is not None:
        mask = np.where(plan.keepout, OCCUPIED, FREE).astype(np.uint8)
        note = f"{mark('floorplan')} keepout mask ({seed_note}); Nav2 keepout filter: occupied = forbidden"
        contents += [_ros_yaml(targets[3].name, plan.grid, note), _pgm(mask, note)]
    for target, content in zip(targets, contents):
        data = content.encode("utf-8") if isinstance(content, str) else content
        try:
            target.write_bytes(data)
        except OSError as exc:
            raise InvalidParameter(
                f"cannot write {target}: {exc.strerror or exc}; check that the folder exists and is writable"
            ) from None
    return targets
