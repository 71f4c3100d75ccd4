"""Free floor the robot cannot clean: where it is, how large, and why.

Coverage is measured on the sweepable cells (docs/coverage.md), so a dock in a closed
pocket, or doors narrower than the robot, still read 100 %: the floor behind them is not
sweepable. :func:`unreachable_report` finds the free cells that are not sweepable, groups
them into 8-connected regions and says for each why the robot cannot get there:

``closed``
    walls all round: no free cell joins it to the dock's part of the floor;
``keepout``
    only keepout zones cut it off (ignoring them, a free path joins it to the dock);
``diagonal``
    it has room for the robot, but joins the reachable floor only through a diagonal gap
    (a move that would cut a corner);
``opening``
    it has room for the robot, behind an opening narrower than the robot (the width is
    that of the widest way in, from the clearance of its narrowest point);
``narrow``
    no spot in it has room for the robot's body (under furniture, a strip behind a cabinet).

:func:`reach_warning` turns the report into one line when the robot reaches little: under
half of the free floor, or a robot-sized area of at least :data:`NOTABLE_M2` it cannot
enter.

Examples
--------
>>> import numpy as np
>>> from antpath.grid import GridMap
>>> from antpath.coverage.space import configuration_space
>>> from antpath.coverage.reach import unreachable_report
>>> blocked = np.zeros((12, 25), bool); blocked[:, 12] = True     # a wall, no door
>>> space = configuration_space(GridMap(blocked, resolution=0.1), (5, 5), robot_radius=1)
>>> [(r.reason, round(r.area_m2, 2)) for r in unreachable_report(space)]   # and the room's 4 corners
[('closed', 1.44), ('narrow', 0.01), ('narrow', 0.01), ('narrow', 0.01), ('narrow', 0.01)]
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
from scipy import ndimage

from .space import FOUR, Space, cell_xy
from .words import percent

EIGHT = np.ones((3, 3), bool)
#: a robot-sized area it cannot enter is worth a warning from this size (m^2) ...
NOTABLE_M2 = 1.0
#: ... or this many cells on a map without a resolution
NOTABLE_CELLS = 20
#: ... and this share of the free floor
NOTABLE_SHARE = 0.005
#: the opening's width is measured for this many of the largest regions
MEASURED = 5


@dataclass(frozen=True)
class Unreachable:
    """One region of free floor no plan can clean (areas in m^2, places in map-frame metres)."""

    area_m2: float
    cells: int
    cell: tuple[int, int]  # the region's cell nearest its centroid
    xy: tuple[float, float]  # that cell's centre in the map frame
    reason: str  # closed, keepout, diagonal, opening, narrow (module docstring)
    fits_robot: bool  # some spot in it has room for the robot's body
    rooms: tuple[int, ...] = ()  # the given room labels there (none for rooms="auto")
    opening_m: float | None = None  # reason "opening": about how wide the widest way in is

    def words(self, robot_m: float, unit: str = "m") -> str:
        """Why, as the rest of a sentence about the region (``robot_m``: the robot's diameter)."""
        if self.reason == "closed":
            return "is walled in: no free floor joins it to the dock"
        if self.reason == "keepout":
            return "is cut off from the dock by keepout zones"
        if self.reason == "diagonal":
            return "joins the reachable floor only through a diagonal gap (a corner the robot would cut)"
        if self.reason == "opening":
            wide = " narrower than a cell," if not self.opening_m else f" about {self.opening_m:.2g} {unit} wide,"
            return f"lies behind an opening{wide} narrower than the robot ({robot_m:.2g} {unit})"
        return f"has no spot wide enough for the robot ({robot_m:.2g} {unit})"

    def to_dict(self) -> dict:
        """JSON-ready fields."""
        out = asdict(self)
        out["cell"], out["xy"], out["rooms"] = list(self.cell), list(self.xy), list(self.rooms)
        return out


def _bottleneck(space: Space, target: tuple[slice, slice], inside: np.ndarray) -> float:
    """The largest clearance t (cells) such that the cells of clearance >= t join the dock to
    the region (``inside`` within the box ``target``), 4-connected: the narrowest point of
    the widest way in. 0 when even every free cell does not join them."""
    values = np.unique(space.clearance[(space.clearance > 0) & (space.clearance <= space.radius + 1e-9)])
    lo, hi, best = 0, len(values) - 1, 0.0
    while lo <= hi:  # joined at t only loses as t grows: a binary search over the clearances
        mid = (lo + hi) // 2
        t = float(values[mid])
        labels, _ = ndimage.label(space.clearance >= t - 1e-9, structure=FOUR)
        dock = labels[space.start]
        if dock and (labels[target][inside] == dock).any():
            best, lo = t, mid + 1
        else:
            hi = mid - 1
    return best


def _region_reason(space: Space, box, inside: np.ndarray, comps: dict[str, np.ndarray],
                   dock: dict[str, int]) -> tuple[str, bool]:
    fits = bool(space.admissible[box][inside].any())
    if not (comps["open"][box][inside] == dock["open"]).any():
        return "closed", fits
    if not (comps["free"][box][inside] == dock["free"]).any():
        return "keepout", fits
    if not fits:
        return "narrow", False
    room = space.admissible[box] & inside
    if (comps["admissible8"][box][room] == dock["admissible8"]).any():
        return "diagonal", True
    return "opening", True


def unreachable_report(space: Space, labels: np.ndarray | None = None) -> list[Unreachable]:
    """The free regions no plan can clean, largest first (see the module docstring).

    Parameters
    ----------
    space : Space
        The configuration space of the plan.
    labels : int array of the map's shape, optional
        Room labels given by the user (0 = none): each region lists those it touches.

    Returns
    -------
    list of Unreachable

    Raises
    ------
    ValueError
        Never for a Space of :func:`antpath.coverage.space.configuration_space`.

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.grid import GridMap
    >>> from antpath.coverage.space import configuration_space
    >>> blocked = np.zeros((13, 30), bool); blocked[:, 14] = True; blocked[6, 14] = False   # a 1-cell door
    >>> space = configuration_space(GridMap(blocked, resolution=0.1), (6, 5), robot_radius=1.5)
    >>> r = unreachable_report(space)[0]
    >>> r.reason, r.fits_robot, r.opening_m
    ('opening', True, 0.1)
    """
    unreachable = space.free & ~space.sweepable
    regions, n = ndimage.label(unreachable, structure=EIGHT)
    if n == 0:
        return []
    res = space.grid.resolution
    comps = {
        "open": ndimage.label(~space.grid.blocked, structure=EIGHT)[0],
        "free": ndimage.label(space.free, structure=EIGHT)[0],
        "admissible8": ndimage.label(space.admissible, structure=EIGHT)[0],
    }
    dock = {name: int(c[space.start]) for name, c in comps.items()}
    sizes = np.bincount(regions.ravel())
    boxes = ndimage.find_objects(regions)
    out: list[Unreachable] = []
    for k in (np.argsort(-sizes[1:], kind="stable") + 1).tolist():
        box = boxes[k - 1]
        inside = regions[box] == k
        reason, fits = _region_reason(space, box, inside, comps, dock)
        opening = None
        if reason == "opening" and sum(r.reason == "opening" for r in out) < MEASURED:
            # a corridor of w free cells has a clearance of (w + 1) / 2 at its middle
            opening = max(2 * _bottleneck(space, box, inside) - 1, 0.0) * res
        rows, cols = np.nonzero(inside)
        i = int(np.argmin((rows - rows.mean()) ** 2 + (cols - cols.mean()) ** 2))
        cell = (int(rows[i]) + box[0].start, int(cols[i]) + box[1].start)
        rooms = () if labels is None else tuple(int(v) for v in np.unique(labels[box][inside]) if v > 0)
        out.append(Unreachable(float(sizes[k]) * res**2, int(sizes[k]), cell, cell_xy(space.grid, cell), reason,
                               fits, rooms, opening))
    return out


def reach_warning(space: Space, report: list[Unreachable]) -> str | None:
    """One line when the robot reaches little (module docstring), else None.

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.grid import GridMap
    >>> from antpath.coverage.space import configuration_space
    >>> blocked = np.zeros((12, 40), bool); blocked[:, 10] = True
    >>> space = configuration_space(GridMap(blocked, resolution=0.1), (5, 4), robot_radius=1)
    >>> print(reach_warning(space, unreachable_report(space)))   # doctest: +NORMALIZE_WHITESPACE
    the robot can clean only 24.79 % of the free floor (1.16 of 4.68 m^2): the largest part it cannot reach,
    3.48 m^2 around (x, y) = (2.55, 0.65) m, is walled in: no free floor joins it to the dock
    """
    res, unit = space.grid.resolution, ("m" if space.grid.resolution_declared else "cells")
    free = float(space.free.sum()) * res**2
    sweepable = float(space.sweepable.sum()) * res**2
    robot = 2 * space.radius * res
    least = NOTABLE_M2 if space.grid.resolution_declared else NOTABLE_CELLS
    big = [r for r in report if r.fits_robot and r.area_m2 >= max(least, NOTABLE_SHARE * free)]
    if not report or (sweepable >= 0.5 * free and not big):
        return None

    def place(r: Unreachable) -> str:
        rooms = f" (room{'s' if len(r.rooms) > 1 else ''} {', '.join(map(str, r.rooms))})" if r.rooms else ""
        return (f"{r.area_m2:.3g} {unit}^2 around (x, y) = ({r.xy[0]:.3g}, {r.xy[1]:.3g}) {unit}{rooms}, "
                f"{r.words(robot, unit)}")

    if sweepable < 0.5 * free:
        largest = report[0]
        return (f"the robot can clean only {percent(sweepable / free)} % of the free floor ({sweepable:.3g} of "
                f"{free:.3g} {unit}^2): the largest part it cannot reach, {place(largest)}")
    total = sum(r.area_m2 for r in big)
    return (f"the robot cannot enter {len(big)} area{'s' if len(big) > 1 else ''} of free floor it would fit in "
            f"({total:.3g} {unit}^2, {percent(total / free)} % of the free floor); the largest, {place(big[0])}")
