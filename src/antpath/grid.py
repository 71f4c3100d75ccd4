"""The grid map: blocked cells, resolution, origin; moves, neighbour table, inflation.

Cells are addressed ``(row, col)``, zero-based; row 0 is the first line of a text file
and the top row of an image. A cell's flat index is ``row * width + col``, the index the
neighbour table, the exact planners and the colony kernel share.

The eight moves are numbered clockwise from north, so the opposite of move ``d`` is
``(d + 4) % 8``, odd moves are diagonal, and the turn between two moves is
``45 * min(|d1 - d2|, 8 - |d1 - d2|)`` degrees.

Examples
--------
>>> import numpy as np
>>> from antpath.grid import GridMap
>>> g = GridMap(np.array([[0, 0], [1, 0]], dtype=bool))
>>> g.shape, g.is_free((0, 1)), g.is_free((1, 0))
((2, 2), True, False)
>>> table = g.neighbours()
>>> int(table.cells[0, 2]), float(table.step_cost[0, 2])   # east of (0, 0) is cell 1
(1, 1.0)
"""

from __future__ import annotations

import math
import os
import warnings
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from scipy import ndimage

from .errors import AntpathWarning, GoalOccupied, InvalidMap, InvalidParameter, OutsideMap, StartOccupied

SQRT2 = math.sqrt(2.0)

#: (d_row, d_col) of the 8 moves, clockwise from north: N NE E SE S SW W NW
MOVES = np.array(
    [(-1, 0), (-1, 1), (0, 1), (1, 1), (1, 0), (1, -1), (0, -1), (-1, -1)], dtype=np.int64
)
MOVE_NAMES = ("N", "NE", "E", "SE", "S", "SW", "W", "NW")
#: cost of each move in cells: 1 straight, sqrt(2) diagonal
MOVE_COST = np.array([1.0, SQRT2] * 4)
#: the four straight moves (used for 4-connected planning)
STRAIGHT_MOVES = (0, 2, 4, 6)

Cell = tuple[int, int]


class NeighbourTable(NamedTuple):
    """Flat move table consumed by the exact planners and the colony kernel.

    ``cells[i, d]`` is the flat index reached from cell ``i`` by move ``d``, or -1 where
    the move is not allowed (off the map, into an obstacle, cutting a corner, a diagonal
    under 4-connectivity, or out of a blocked cell). ``step_cost[i, d]`` is its length in
    cells (``inf`` where there is no move).
    """

    cells: np.ndarray  # (n_cells, 8) int32
    step_cost: np.ndarray  # (n_cells, 8) float64


@dataclass(frozen=True, eq=False)
class GridMap:
    """An immutable occupancy grid.

    Parameters
    ----------
    blocked : bool array (rows, cols)
        True where a cell is (even partly) covered by an obstacle.
    resolution : float, optional
        Metres per cell. None (the default) means the map declares none: lengths are in
        cells (1 m per cell, as in the paper) and a radius in metres is refused.
    origin : (x, y) in metres
        World position of the lower-left corner of the map, as ROS map_server gives it.
    name : str
        Where the map came from (file name or bundled name), for reports.
    resolution_declared : bool, optional
        Whether ``resolution`` is a real scale (True when one is given); copies pass it on.
    unknown : bool array (rows, cols), optional
        Cells the map source marks unknown (a ROS map's grey band), for figures only:
        planning reads ``blocked`` alone, and equality ignores this mask. Stored read-only.
    """

    blocked: np.ndarray
    resolution: float | None = None
    origin: tuple[float, float] = (0.0, 0.0)
    name: str = ""
    _cache: dict = field(default_factory=dict, repr=False, compare=False)
    resolution_declared: bool | None = field(default=None, repr=False, compare=False)
    unknown: np.ndarray | None = field(default=None, repr=False, compare=False)

    def __post_init__(self) -> None:
        try:
            blocked = np.asarray(self.blocked)
        except (TypeError, ValueError) as exc:  # ragged rows, objects numpy cannot stack
            raise InvalidMap(f"a grid map needs a 2-D array of 0/1 cells: {exc}") from None
        if blocked.ndim != 2:
            raise InvalidMap(f"a grid map needs a 2-D array, got {blocked.ndim}-D")
        if blocked.size == 0:
            raise InvalidMap("the map has no cells")
        if blocked.dtype != bool:
            if blocked.dtype.kind not in "biuf":
                raise InvalidMap(f"map cells must be 0 (free) or 1 (blocked), got {blocked.dtype} values")
            values = np.unique(blocked)
            if not np.isin(values, (0, 1)).all():
                raise InvalidMap("map cells must be 0 (free) or 1 (blocked)")
        blocked = np.array(blocked, dtype=bool, copy=True)
        blocked.setflags(write=False)
        object.__setattr__(self, "blocked", blocked)
        declared = self.resolution is not None if self.resolution_declared is None else bool(self.resolution_declared)
        res = 1.0 if self.resolution is None else _number(self.resolution, "resolution")
        if not math.isfinite(res) or res <= 0:
            raise InvalidParameter(f"resolution must be a positive number of metres per cell, got {self.resolution}")
        object.__setattr__(self, "resolution", res)
        object.__setattr__(self, "resolution_declared", declared)
        object.__setattr__(self, "origin", (float(self.origin[0]), float(self.origin[1])))
        if self.unknown is not None:
            unknown = np.array(self.unknown, dtype=bool, copy=True)
            if unknown.shape != blocked.shape:
                raise InvalidMap(f"the unknown mask is {unknown.shape}, the map {blocked.shape}")
            unknown.setflags(write=False)
            object.__setattr__(self, "unknown", unknown)

    # -- shape and cells -------------------------------------------------------------
    @property
    def shape(self) -> tuple[int, int]:
        return self.blocked.shape  # type: ignore[return-value]

    @property
    def height(self) -> int:
        return self.blocked.shape[0]

    @property
    def width(self) -> int:
        return self.blocked.shape[1]

    @property
    def n_cells(self) -> int:
        return self.blocked.size

    def index(self, cell: Cell) -> int:
        """Flat index of ``(row, col)``."""
        return int(cell[0]) * self.width + int(cell[1])

    def cell(self, index: int) -> Cell:
        """``(row, col)`` of a flat index."""
        return divmod(int(index), self.width)

    def contains(self, cell: Cell) -> bool:
        return 0 <= cell[0] < self.height and 0 <= cell[1] < self.width

    def is_free(self, cell: Cell) -> bool:
        return self.contains(cell) and not self.blocked[cell[0], cell[1]]

    def check_endpoints(self, start: Cell, goal: Cell) -> None:
        """Raise the named error when start or goal is outside the map or blocked."""
        for what, cell, occupied in (("start", start, StartOccupied), ("goal", goal, GoalOccupied)):
            if not self.contains(cell):
                raise OutsideMap(
                    f"{what} {cell[0]},{cell[1]} is outside the {self.height}x{self.width} map "
                    f"(rows 0-{self.height - 1}, cols 0-{self.width - 1})"
                )
            if self.blocked[cell[0], cell[1]]:
                raise occupied(f"{what} {cell[0]},{cell[1]} is inside an obstacle; choose a free cell")

    @property
    def corners(self) -> tuple[Cell, Cell]:
        """Top-left and bottom-right cells: the paper's start and goal."""
        return (0, 0), (self.height - 1, self.width - 1)

    # -- moves -----------------------------------------------------------------------
    def neighbours(self, connectivity: int = 8, corner_cutting: bool = False) -> NeighbourTable:
        """The flat neighbour table under a move rule (cached per rule).

        A diagonal move is allowed only when both orthogonal cells it passes are free,
        unless ``corner_cutting``; ``connectivity=4`` allows the straight moves only.
        """
        if connectivity not in (4, 8):
            raise InvalidParameter(f"connectivity must be 4 or 8, got {connectivity}")
        key = ("neighbours", connectivity, bool(corner_cutting))
        if key not in self._cache:
            self._cache[key] = _neighbour_table(self.blocked, connectivity, bool(corner_cutting))
        return self._cache[key]

    # -- obstacle expansion ----------------------------------------------------------
    def inflate(self, robot_radius: float | None = None, *, robot_radius_m: float | None = None) -> GridMap:
        """A new map with obstacles grown by the robot's radius.

        A free cell becomes blocked when its centre lies within the radius of a blocked
        cell's centre (Euclidean distance transform). Give the radius in cells or, with
        the map's resolution, in metres. Radius 0 returns an equal map. The grown map is
        cached per radius, so planners and figures that ask again get the same object.

        >>> import numpy as np
        >>> g = GridMap(np.pad([[1]], 2).astype(bool))
        >>> int(g.inflate(1).blocked.sum()), int(g.inflate(1.5).blocked.sum())
        (5, 9)
        """
        if (robot_radius is None) == (robot_radius_m is None):
            raise InvalidParameter("give the robot radius either in cells (robot_radius) or in metres (robot_radius_m), not both")
        given = robot_radius if robot_radius is not None else robot_radius_m
        radius = _number(given, "robot radius")
        if not math.isfinite(radius) or radius < 0:
            raise InvalidParameter(f"robot radius must be a non-negative number, got {radius}")
        if robot_radius is None:
            if not self.resolution_declared:
                raise InvalidParameter(
                    f"a robot radius in metres needs the map's resolution, and {self.name or 'this map'} declares none "
                    "(only ROS map YAMLs do); pass --resolution M (resolution=M in load_map) or give the radius "
                    "in cells with --robot-radius (robot_radius=)"
                )
            radius /= self.resolution
        if not math.isfinite(radius) or radius < 0:
            raise InvalidParameter(f"robot radius must be a non-negative number, got {radius}")
        key = ("inflate", radius)
        if key not in self._cache:
            if 0 < radius < 1 and self.blocked.any():
                # cell centres are 1 apart: a radius under one cell reaches no neighbour
                warnings.warn(f"a robot radius of {radius:g} cells (under one cell) grows no obstacle: cells are "
                              "blocked whole; give at least 1 cell (or a finer --resolution)", AntpathWarning,
                              stacklevel=2)
            grown = self.blocked
            if radius > 0 and self.blocked.any():
                # distance from each free cell's centre to the nearest blocked cell's centre
                grown = self.blocked | (ndimage.distance_transform_edt(~self.blocked) <= radius + 1e-9)
            self._cache[key] = GridMap(grown, self.resolution, self.origin, self.name,
                                       resolution_declared=self.resolution_declared, unknown=self.unknown)
        return self._cache[key]

    def clearance(self) -> np.ndarray:
        """Distance in metres from each cell centre to the nearest blocked cell centre."""
        key = ("clearance",)
        if key not in self._cache:
            if self.blocked.any():
                d = ndimage.distance_transform_edt(~self.blocked) * self.resolution
            else:
                d = np.full(self.shape, np.inf)
            d.setflags(write=False)
            self._cache[key] = d
        return self._cache[key]


def as_grid(value: object) -> GridMap:
    """A GridMap as given, or one built from a 2-D array-like (True / nonzero = obstacle).

    Examples
    --------
    >>> as_grid([[0, 2], [0, 0]]).blocked.tolist()
    [[False, True], [False, False]]

    Raises
    ------
    InvalidParameter
        For a path or name (read it with :func:`antpath.load_map` first).
    InvalidMap
        For what is not a 2-D array of numbers or booleans (ragged rows, NaN, text).
    """
    if isinstance(value, GridMap):
        return value
    if isinstance(value, (str, bytes, os.PathLike)):
        raise InvalidParameter(
            f"expected a GridMap or a 2-D array, got the path {value!r}; read a file with antpath.load_map(path) first"
        )
    try:
        array = np.asarray(value)
    except (TypeError, ValueError) as exc:  # ragged rows, objects numpy cannot stack
        raise InvalidMap(f"a grid map needs a 2-D array of cells (True / nonzero = obstacle): {exc}") from None
    if array.dtype.kind not in "biuf":
        raise InvalidMap(f"a grid map needs a 2-D array of numbers or booleans (True / nonzero = obstacle), "
                         f"got {array.dtype} values")
    if array.dtype.kind == "f" and np.isnan(array).any():
        raise InvalidMap("a grid map array holds NaN; mark each cell 0 (free) or nonzero (obstacle)")
    return GridMap(array != 0 if array.dtype.kind != "b" else array)


def _neighbour_table(blocked: np.ndarray, connectivity: int, corner_cutting: bool) -> NeighbourTable:
    h, w = blocked.shape
    free = ~blocked
    padded = np.pad(free, 1, constant_values=False)

    def shifted(dr: int, dc: int) -> np.ndarray:
        # free[r + dr, c + dc] for every (r, c), False off the map
        return padded[1 + dr : 1 + dr + h, 1 + dc : 1 + dc + w]

    index = np.arange(h * w, dtype=np.int64).reshape(h, w)
    cells = np.full((h * w, 8), -1, dtype=np.int32)
    cost = np.full((h * w, 8), np.inf)
    for d, (dr, dc) in enumerate(MOVES):
        if connectivity == 4 and d not in STRAIGHT_MOVES:
            continue
        ok = free & shifted(dr, dc)
        if dr != 0 and dc != 0 and not corner_cutting:
            ok &= shifted(dr, 0) & shifted(0, dc)
        target = index + (dr * w + dc)
        flat_ok = ok.ravel()
        cells[flat_ok, d] = target.ravel()[flat_ok]
        cost[flat_ok, d] = MOVE_COST[d]
    cells.setflags(write=False)
    cost.setflags(write=False)
    return NeighbourTable(cells, cost)


def _number(value, what: str) -> float:
    """float(value), or InvalidParameter naming ``what`` (never a raw TypeError/ValueError)."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise InvalidParameter(f"{what} must be a number, got {value!r}")
    try:
        return float(value)
    except (TypeError, ValueError, OverflowError):
        raise InvalidParameter(f"{what} must be a number, got {value!r}") from None


def move_between(a: Cell, b: Cell) -> int:
    """Move number from cell ``a`` to its 8-neighbour ``b``, or -1 if not neighbours."""
    dr, dc = b[0] - a[0], b[1] - a[1]
    for d, (mr, mc) in enumerate(MOVES):
        if mr == dr and mc == dc:
            return d
    return -1
