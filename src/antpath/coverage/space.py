"""Configuration space of a disk robot: admissible, reachable and sweepable cells.

The contract (docs/coverage.md):

- *admissible*: the Euclidean distance from the cell centre to the nearest blocked or
  forbidden cell centre is greater than the robot radius ``r`` (cells outside the map count
  as blocked);
- *reachable*: admissible cells 8-connected to the start without corner cutting. A diagonal
  move is allowed only when both orthogonal cells are admissible, so such a path can always be
  redrawn with straight moves: the reachable set is the start's 4-connected component;
- *sweepable*: free, non-forbidden cells within ``r`` of a reachable cell centre.

Examples
--------
>>> import numpy as np
>>> from antpath.grid import GridMap
>>> from antpath.coverage.space import configuration_space
>>> space = configuration_space(GridMap(np.zeros((5, 7), dtype=bool)), robot_radius=1)
>>> int(space.admissible.sum()), space.start, space.start_is_default
(15, (3, 1), True)
>>> int(space.sweepable.sum())   # the four corners are farther than r from (1, 1) etc.
31
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy import ndimage

from ..errors import InvalidParameter, KeepoutMismatch, NothingAdmissible, OutsideMap, StartNotReachable
from ..grid import Cell, GridMap

#: 4-connectivity: the components of "8-connected without corner cutting"
FOUR = ndimage.generate_binary_structure(2, 1)


@dataclass(frozen=True, eq=False)
class Space:
    """The configuration space of one plan: masks of the map's shape and the robot's size.

    ``radius`` and ``tool_width`` are in cells; ``start`` is the dock (row, col).
    """

    grid: GridMap
    radius: float
    tool_width: float
    free: np.ndarray  # not blocked and not forbidden
    forbidden: np.ndarray  # keepout cells
    clearance: np.ndarray  # cells from each centre to the nearest blocked/forbidden centre
    admissible: np.ndarray
    reachable: np.ndarray
    sweepable: np.ndarray
    start: Cell
    start_is_default: bool

    @property
    def shape(self) -> tuple[int, int]:
        return self.grid.shape


def radius_in_cells(grid: GridMap, robot_radius: float | None, robot_radius_m: float | None) -> float:
    """The robot radius in cells, from cells or metres (default 0.15 m, or 1 cell without resolution).

    A map whose resolution is 1 has no metric scale: the default is then 1 cell.

    Raises
    ------
    InvalidParameter
        When both or a non-positive / non-finite radius are given.

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.grid import GridMap
    >>> radius_in_cells(GridMap(np.zeros((2, 2), bool), resolution=0.05), None, 0.15)
    3.0
    """
    if robot_radius is not None and robot_radius_m is not None:
        raise InvalidParameter("give the robot radius either in cells or in metres (radius_m), not both")
    if robot_radius is None and robot_radius_m is None:
        return 1.0 if grid.resolution == 1.0 else round(0.15 / grid.resolution, 9)
    value = robot_radius if robot_radius is not None else robot_radius_m
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise InvalidParameter(f"robot radius must be a number, got {value!r}")
    value = float(value)
    if not math.isfinite(value) or value < 0:
        raise InvalidParameter(f"robot radius must be a non-negative number, got {value}")
    if robot_radius is None:
        require_resolution(grid, "a robot radius in metres")
    # rounding keeps 0.15 / 0.05 at 3 cells, not 2.9999999999999996
    return value if robot_radius is not None else round(value / grid.resolution, 9)


def require_resolution(grid: GridMap, what: str) -> None:
    """Refuse a length in metres on a map that declares no resolution (it would be read as cells).

    >>> import numpy as np
    >>> require_resolution(GridMap(np.zeros((2, 2), bool), resolution=0.05), "a radius")  # declared: fine

    Raises
    ------
    InvalidParameter
        When ``grid.resolution_declared`` is False.
    """
    if not grid.resolution_declared:
        raise InvalidParameter(
            f"{what} needs the map's resolution, and {grid.name or 'this map'} declares none (only ROS map YAMLs "
            "do); pass --resolution M (resolution=M in load_map) or give it in cells"
        )


def load_keepout(source, like: GridMap) -> np.ndarray:
    """A keepout mask (True = forbidden) of ``like``'s shape.

    ``source`` is a Nav2 keepout YAML + PGM (its occupied cells are forbidden; unknown cells
    are not), any map file antpath reads, a :class:`GridMap`, or a boolean array.

    Nav2's keepout filter places a mask by its own resolution and origin, so a mask that
    declares either differently from the map (a mask of the same pixel size drawn at another
    scale, or shifted) would forbid other places than Nav2 does: it is refused, as is a Nav2
    *speed* mask (``mode: scale``: its grey levels are speed limits and it forbids nothing).

    Raises
    ------
    KeepoutMismatch
        When the mask's shape, resolution or origin differs from the map's, or it is a
        Nav2 speed mask.
    InvalidMap
        When the file cannot be read.

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.grid import GridMap
    >>> mask = load_keepout(np.eye(2, dtype=bool), like=GridMap(np.zeros((2, 2), bool)))
    >>> mask.tolist()
    [[True, False], [False, True]]
    >>> load_keepout(GridMap(np.eye(2, dtype=bool), resolution=0.1), like=GridMap(np.zeros((2, 2), bool), 0.05))
    Traceback (most recent call last):
    ...
    antpath.errors.KeepoutMismatch: keepout mask is 0.1 m per cell with origin (0, 0) but the map is 0.05 m per cell ...
    """
    from ..io import load_map

    name, placed = "keepout mask", None
    if isinstance(source, GridMap):
        mask, placed = source.blocked, source if source.resolution_declared else None
    elif isinstance(source, (str, Path)):
        name = f"keepout mask {source}"
        suffix = Path(source).suffix.lower()
        if suffix in (".yaml", ".yml"):
            from ..io import ros

            if ros.read_ros_yaml(Path(source))["mode"] == "scale":
                raise KeepoutMismatch(
                    f"{name} is a Nav2 speed mask (mode: scale: its grey levels are speed limits) and forbids "
                    "no cell; give the keepout mask (mode trinary, occupied = forbidden), or drop --keepout"
                )
            # a Nav2 keepout filter forbids its occupied cells; unknown grey is allowed
            placed = ros.load_ros(Path(source), unknown_as_free=True)
            mask = placed.blocked
        else:
            mask = load_map(source).blocked
    else:
        mask = np.asarray(source)
        if mask.dtype != bool:
            if mask.dtype.kind not in "biuf" or mask.ndim != 2:
                raise KeepoutMismatch("a keepout mask must be a 2-D boolean array (True = forbidden)")
            mask = mask != 0
    if mask.shape != like.shape:
        raise KeepoutMismatch(
            f"{name} is {mask.shape[0]}x{mask.shape[1] if mask.ndim > 1 else 1} but the map is "
            f"{like.height}x{like.width}; a keepout mask must have the map's geometry"
        )
    if placed is not None and like.resolution_declared:
        _check_placement(name, placed, like)
    return np.array(mask, dtype=bool)


def _check_placement(name: str, mask: GridMap, like: GridMap) -> None:
    """Refuse a mask whose resolution or origin differs from the map's (by more than a micrometre)."""
    same_scale = math.isclose(mask.resolution, like.resolution, rel_tol=1e-6)
    same_origin = all(abs(a - b) <= 1e-6 for a, b in zip(mask.origin, like.origin))
    if same_scale and same_origin:
        return

    def where(g: GridMap) -> str:
        return f"{g.resolution:g} m per cell with origin ({g.origin[0]:g}, {g.origin[1]:g})"

    raise KeepoutMismatch(
        f"{name} is {where(mask)} but the map is {where(like)}; Nav2 places a mask by its own resolution "
        "and origin, so its zones would land elsewhere: draw the mask on the map's grid (its size, "
        "resolution and origin)"
    )


def configuration_space(
    grid: GridMap,
    start: Cell | None = None,
    *,
    robot_radius: float | None = None,
    robot_radius_m: float | None = None,
    tool_width: float | None = None,
    tool_width_m: float | None = None,
    keepout=None,
) -> Space:
    """Admissible, reachable and sweepable cells of a disk robot on ``grid``.

    Parameters
    ----------
    grid : GridMap
    start : (row, col), optional
        The dock. Default: the admissible cell of the largest 4-connected admissible
        component nearest the world origin (0, 0) of the map frame (where a ROS map was
        started, usually the dock); ``Space.start_is_default`` says so.
    robot_radius, robot_radius_m : float
        Radius in cells or metres (see :func:`radius_in_cells`).
    tool_width, tool_width_m : float
        Cleaning width in cells or metres (default ``2 r``).
    keepout : mask, path or GridMap, optional
        Forbidden cells (see :func:`load_keepout`), blocked for centre and footprint alike.

    Raises
    ------
    NothingAdmissible
        When the radius leaves no admissible cell (the message says which radius fits).
    StartNotReachable
        When ``start`` is not admissible (the message names the nearest admissible cell).
    OutsideMap
        When ``start`` lies outside the map.
    KeepoutMismatch
        When the keepout mask does not have the map's shape.

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.grid import GridMap
    >>> g = GridMap(np.zeros((3, 9), dtype=bool))
    >>> configuration_space(g, (1, 4), robot_radius=1).reachable.sum()
    np.int64(7)
    """
    radius = radius_in_cells(grid, robot_radius, robot_radius_m)
    width = _tool_width(grid, radius, tool_width, tool_width_m)
    forbidden = np.zeros(grid.shape, bool) if keepout is None else load_keepout(keepout, like=grid)
    obstacle = grid.blocked | forbidden
    # pad with blocked cells: outside the map counts as blocked
    padded = np.pad(~obstacle, 1, constant_values=False)
    clearance = ndimage.distance_transform_edt(padded)[1:-1, 1:-1]
    admissible = clearance > radius + 1e-9
    if not admissible.any():
        best = float(clearance.max())
        if best == 0.0:
            what = "the map and the keepout mask leave" if keepout is not None else "the map has"
            raise NothingAdmissible(f"{what} no free cell: every cell is blocked or forbidden; check the map "
                                    "(a ROS map's unknown grey counts as blocked)")
        raise NothingAdmissible(
            f"a robot radius of {_both(grid, radius)} leaves no admissible cell: the widest free spot has "
            f"{_both(grid, best)} of clearance; use a radius below {_both(grid, best)}"
        )
    start, default = _start(grid, admissible, start)
    labels, _ = ndimage.label(admissible, structure=FOUR)
    reachable = labels == labels[start]
    # sweepable: free cells within r of a reachable centre (EDT from the reachable cells)
    near = ndimage.distance_transform_edt(~reachable) <= radius + 1e-9
    sweepable = near & ~obstacle
    return Space(grid, radius, width, ~obstacle, forbidden, clearance, admissible, reachable,
                 sweepable, start, default)


def _tool_width(grid: GridMap, radius: float, cells: float | None, metres: float | None) -> float:
    if cells is not None and metres is not None:
        raise InvalidParameter("give the tool width either in cells or in metres, not both")
    if cells is None and metres is None:
        return 2.0 * radius
    value = cells if cells is not None else metres
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise InvalidParameter(f"tool width must be a number, got {value!r}")
    if not math.isfinite(float(value)) or float(value) <= 0:
        raise InvalidParameter(f"tool width must be a positive number, got {float(value)}")
    if cells is None:
        require_resolution(grid, "a tool width in metres")
    return float(value) if cells is not None else float(value) / grid.resolution


def _both(grid: GridMap, cells: float) -> str:
    if grid.resolution == 1.0:
        return f"{cells:.3g} cells"
    return f"{cells * grid.resolution:.3g} m ({cells:.3g} cells)"


def cell_xy(grid: GridMap, cell: Cell) -> tuple[float, float]:
    """World (x, y) in metres of a cell centre (row 0 is the top of the map, ROS convention).

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.grid import GridMap
    >>> cell_xy(GridMap(np.zeros((2, 2), bool), 0.5, (1.0, 0.0)), (0, 0))
    (1.25, 0.75)
    """
    x = grid.origin[0] + (cell[1] + 0.5) * grid.resolution
    y = grid.origin[1] + (grid.height - cell[0] - 0.5) * grid.resolution
    return x, y


def xy_cell(grid: GridMap, x: float, y: float) -> Cell:
    """The cell containing world point (x, y) (may lie outside the map).

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.grid import GridMap
    >>> xy_cell(GridMap(np.zeros((2, 2), bool), 0.5, (1.0, 0.0)), 1.25, 0.75)
    (0, 0)
    """
    col = math.floor((x - grid.origin[0]) / grid.resolution)
    row = grid.height - 1 - math.floor((y - grid.origin[1]) / grid.resolution)
    return int(row), int(col)


def _start(grid: GridMap, admissible: np.ndarray, start: Cell | None) -> tuple[Cell, bool]:
    if start is None:
        labels, n = ndimage.label(admissible, structure=FOUR)
        sizes = np.bincount(labels.ravel(), minlength=n + 1)
        sizes[0] = 0
        rows, cols = np.nonzero(labels == int(np.argmax(sizes)))
        return _nearest(grid, rows, cols, xy_cell(grid, 0.0, 0.0)), True
    try:
        cell = (int(start[0]), int(start[1]))
        if len(start) != 2 or cell[0] != start[0] or cell[1] != start[1]:
            raise ValueError
    except (TypeError, ValueError, IndexError):
        raise InvalidParameter(f"start must be (row, col), two integers, got {start!r}") from None
    if not grid.contains(cell):
        raise OutsideMap(
            f"start {cell[0]},{cell[1]} is outside the {grid.height}x{grid.width} map "
            f"(rows 0-{grid.height - 1}, cols 0-{grid.width - 1})"
        )
    if not admissible[cell]:
        rows, cols = np.nonzero(admissible)
        near = _nearest(grid, rows, cols, cell)
        raise StartNotReachable(
            f"start {cell[0]},{cell[1]} is not reachable by the robot (too close to an obstacle or "
            f"keepout zone for its radius); the nearest reachable cell is {near[0]},{near[1]} "
            f"(--start {near[0]},{near[1]}; start=({near[0]}, {near[1]}) in Python)"
        )
    return cell, False


def _nearest(grid: GridMap, rows: np.ndarray, cols: np.ndarray, target: Cell) -> Cell:
    i = int(np.argmin((rows - target[0]) ** 2 + (cols - target[1]) ** 2))
    return int(rows[i]), int(cols[i])
