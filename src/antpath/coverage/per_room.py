"""Per-room evaluation: every room of a ground-truth segmentation planned and scored alone.

Published comparisons of indoor coverage planners score each room of a set of floor plans
on its own: the room is the whole map, everything outside it is an obstacle, and the robot
starts inside it. Their tables give the mean over rooms; a whole-map run weighs every
room by its area instead. This module does the former with :func:`antpath.cover` and
reports both, so antpath's numbers can be set beside such tables (docs/coverage.md,
"Per-room evaluation").

- *room*: the free cells of one label of the labels image (a ``.npy`` of ints, 0 = no
  room; or an image, one colour per room, black = no room) with at least ``min_room_m2``
  of floor; smaller labels (anti-aliasing specks, door sills) are left out and listed.
- *room map*: the room's bounding box plus one cell, every cell outside the room blocked;
  its frame is centred on the room's centroid, so cover's default dock (the admissible cell
  nearest the frame's origin, in the largest admissible region) is the one nearest the
  room's centre. Rows give the dock in the full map's cells.
- *a room the robot does not fit in* (no admissible cell for its radius) scores coverage 0
  and no length or time (status ``no admissible cell``).
- *mean*: the unweighted mean of a metric over the rooms where it is defined; *weighted*:
  the same weighted by the rooms' floor areas ``a_k`` (``sum a_k m_k / sum a_k``).

Examples
--------
>>> import numpy as np
>>> from antpath.grid import GridMap
>>> from antpath.coverage.per_room import evaluate_rooms
>>> labels = np.zeros((12, 25), int); labels[:, :12] = 1; labels[:, 13:] = 2
>>> blocked = np.zeros((12, 25), bool); blocked[:, 12] = True
>>> done = evaluate_rooms(GridMap(blocked), labels, robot_radius=1, order="nn2opt", seed=0, yardstick=False)
>>> [row["room"] for row in done.rows], done.mean["coverage"], done.weighted["coverage"]
([1, 2], 1.0, 1.0)
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InvalidMap, InvalidParameter, NothingAdmissible, RoomLabelsMismatch
from ..grid import GridMap
from . import cover
from .result import CoverResult
from .rooms import read_labels

#: labels with less free floor than this (m^2; cells on a map without resolution) are no room
MIN_ROOM_M2 = 0.5
#: the metrics a room row carries and the means average (CoverResult fields, plus two derived)
METRICS = ("coverage", "coverage_free", "overlap", "length_m", "length_ratio", "execution_s", "rotations_30",
           "transit_m", "order_cost", "yardstick_cost", "seconds", "compile_seconds")
NO_ADMISSIBLE_CELL = "no admissible cell"


# -- labels ------------------------------------------------------------------------------
def read_room_labels(source: Any, like: GridMap) -> np.ndarray:
    """Room labels of ``like``'s shape: int64, 0 = no room.

    ``source`` is an int array, a ``.npy`` file of ints, or an image (PNG, PGM, BMP) where
    every colour but black is one room (labels 1..n in the order of the colours' RGB values).

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.grid import GridMap
    >>> read_room_labels(np.array([[0, 3], [3, 0]]), GridMap(np.zeros((2, 2), bool))).tolist()
    [[0, 3], [3, 0]]

    Raises
    ------
    RoomLabelsMismatch
        When the labels do not have the map's shape, or are not integers.
    InvalidMap
        When the file cannot be read.
    """
    name = "room labels"
    if isinstance(source, (str, os.PathLike)):
        name = f"room labels {source}"
        arr = _read_file(Path(source))
    else:
        arr = np.asarray(source)
    if arr.ndim != 2 or arr.dtype.kind not in "biu":
        raise RoomLabelsMismatch(f"{name} must be a 2-D array of integer labels (0 = no room), got "
                                 f"{arr.ndim}-D {arr.dtype}")
    if arr.shape != like.shape:
        raise RoomLabelsMismatch(
            f"{name} are {arr.shape[0]}x{arr.shape[1]} but the map{' ' + like.name if like.name else ''} is "
            f"{like.shape[0]}x{like.shape[1]}; a labels image must have the map's size")
    return np.where(arr > 0, arr, 0).astype(np.int64)


def _read_file(path: Path) -> np.ndarray:
    if not path.is_file():
        raise InvalidMap(f"room labels {path} not found; give a labels image or .npy of the map's size")
    return read_labels(path, black_is_room=False)  # in a ground-truth image black is no room


def room_areas(grid: GridMap, labels: np.ndarray, min_room_m2: float = MIN_ROOM_M2) -> tuple[dict[int, float], list[int]]:
    """The rooms and their floor areas (m^2): ``({label: area}, [labels left out as too small])``.

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.grid import GridMap
    >>> room_areas(GridMap(np.zeros((2, 3), bool), resolution=0.5), np.array([[1, 1, 2], [1, 1, 0]]))
    ({1: 1.0}, [2])

    Raises
    ------
    InvalidParameter
        When ``min_room_m2`` is negative or not a number.
    """
    if isinstance(min_room_m2, bool) or not isinstance(min_room_m2, (int, float)) or not min_room_m2 >= 0:
        raise InvalidParameter(f"min_room_m2 must be a number >= 0, got {min_room_m2!r}")
    cells = np.bincount(np.where(grid.blocked, 0, labels).ravel())
    area = cells * grid.resolution ** 2
    rooms = {int(k): float(area[k]) for k in np.flatnonzero(cells) if k > 0 and area[k] >= min_room_m2}
    small = [int(k) for k in np.flatnonzero(cells) if k > 0 and area[k] < min_room_m2]
    return rooms, small


def room_map(grid: GridMap, labels: np.ndarray, room: int) -> tuple[GridMap, tuple[int, int]]:
    """The map of one room alone and the full map's cell of its top-left corner.

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.grid import GridMap
    >>> labels = np.zeros((5, 6), int); labels[1:4, 2:5] = 7
    >>> part, corner = room_map(GridMap(np.zeros((5, 6), bool)), labels, 7)
    >>> part.shape, corner, int((~part.blocked).sum())
    ((5, 5), (0, 1), 9)

    Raises
    ------
    InvalidParameter
        When ``room`` labels no free cell.
    """
    inside = (labels == room) & ~grid.blocked
    rows, cols = np.nonzero(inside)
    if len(rows) == 0:
        raise InvalidParameter(f"room {room} labels no free cell of the map")
    r0, c0 = max(0, rows.min() - 1), max(0, cols.min() - 1)
    r1, c1 = min(grid.height, rows.max() + 2), min(grid.width, cols.max() + 2)
    blocked = ~inside[r0:r1, c0:c1]
    res = grid.resolution
    # the frame's origin on the room's centroid: cover's default dock is then nearest the room's centre
    cy, cx = rows.mean() - r0 + 0.5, cols.mean() - c0 + 0.5
    origin = (-cx * res, -(blocked.shape[0] - cy) * res)
    part = GridMap(blocked, resolution=res, origin=origin, name=f"{grid.name}#room{room}",
                   resolution_declared=grid.resolution_declared)
    return part, (int(r0), int(c0))


# -- scoring -----------------------------------------------------------------------------
def cover_metrics(result: CoverResult) -> dict[str, Any]:
    """The metrics of one plan by name, with the sweepable area and the length ratio.

    ``length_ratio`` = length / (sweepable area / tool width): 1 is one pass of the tool
    over the floor with no transit and no overlap.

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.grid import GridMap
    >>> m = cover_metrics(cover(GridMap(np.zeros((8, 8), bool)), robot_radius=1, order="nn2opt", yardstick=False))
    >>> sorted(m)[:4], m["coverage"]
    (['compile_seconds', 'counts', 'coverage', 'coverage_free'], 1.0)

    Raises
    ------
    KeyError
        When the result lacks ``counts["sweepable"]`` or ``parameters["tool_width_m"]``.
    """
    res = result.resolution
    sweepable_m2 = result.counts["sweepable"] * res ** 2
    width = result.parameters["tool_width_m"]
    out: dict[str, Any] = {name: getattr(result, name) for name in METRICS if hasattr(result, name)}
    out["sweepable_m2"] = sweepable_m2
    out["tool_width_m"] = width
    out["length_ratio"] = result.length_m * width / sweepable_m2 if sweepable_m2 > 0 else math.nan
    out["stage_seconds"] = dict(result.stage_seconds)
    out["counts"] = dict(result.counts)
    out["dock"] = tuple(result.start) if result.start is not None else None
    return out


def score_room(grid: GridMap, labels: Any, room: int, **cover_options) -> dict[str, Any]:
    """Plan room ``room`` alone (:func:`room_map`, one room, cover's default dock) and score it.

    ``labels`` is anything :func:`read_room_labels` reads (a path works, so the row of a
    campaign can be reproduced in one call). ``cover_options`` go to :func:`antpath.cover`
    (``rooms`` is always ``"none"``: the room is the map).

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.grid import GridMap
    >>> labels = np.ones((9, 9), int)
    >>> row = score_room(GridMap(np.zeros((9, 9), bool)), labels, 1, robot_radius=1, order="nn2opt", yardstick=False)
    >>> row["room"], row["status"], row["coverage"], row["dock"]
    (1, 'ok', 1.0, (4, 4))

    Raises
    ------
    InvalidParameter, RoomLabelsMismatch, InvalidMap
        Bad options (as :func:`antpath.cover` raises them) or labels.
    """
    labels = read_room_labels(labels, grid)
    area = float(((labels == room) & ~grid.blocked).sum() * grid.resolution ** 2)
    part, (r0, c0) = room_map(grid, labels, room)
    if "rooms" in cover_options:
        raise InvalidParameter("score_room plans one room as the whole map; it takes no 'rooms' option")
    row: dict[str, Any] = {"room": int(room), "area_m2": area}
    try:
        metrics = cover_metrics(cover(part, **cover_options, rooms="none"))
    except NothingAdmissible:
        # the robot fits nowhere in it: nothing of the room is cleaned
        return {**row, "status": NO_ADMISSIBLE_CELL, "coverage": 0.0, "coverage_free": 0.0, "dock": None}
    dock = metrics["dock"]
    metrics["dock"] = None if dock is None else (int(dock[0]) + r0, int(dock[1]) + c0)
    return {**row, "status": "ok", **metrics}


@dataclass
class RoomEvaluation:
    """Per-room rows and their two summaries (see the module docstring).

    ``mean`` and ``weighted`` map each of :data:`METRICS` to its unweighted and
    area-weighted mean over the rooms where it is defined (nan when none); ``left_out``
    are the labels under ``min_room_m2``.
    """

    rows: list[dict[str, Any]]
    mean: dict[str, float]
    weighted: dict[str, float]
    left_out: list[int] = field(default_factory=list)


def summarize_rooms(rows: list[dict[str, Any]]) -> tuple[dict[str, float], dict[str, float]]:
    """``(mean, weighted)`` of every metric over room rows (``area_m2`` the weights).

    Examples
    --------
    >>> rows = [{"area_m2": 1.0, "coverage": 1.0}, {"area_m2": 3.0, "coverage": 0.0}]
    >>> mean, weighted = summarize_rooms(rows)
    >>> mean["coverage"], weighted["coverage"]
    (0.5, 0.25)

    Raises
    ------
    KeyError
        When a row has no ``area_m2``.
    """
    mean, weighted = {}, {}
    for name in METRICS:
        pairs = [(float(r["area_m2"]), float(r[name])) for r in rows
                 if r.get(name) not in (None, "") and math.isfinite(float(r[name]))]
        total = sum(a for a, _ in pairs)
        mean[name] = sum(v for _, v in pairs) / len(pairs) if pairs else math.nan
        weighted[name] = sum(a * v for a, v in pairs) / total if total > 0 else math.nan
    return mean, weighted


def evaluate_rooms(grid: GridMap, labels: Any, *, min_room_m2: float = MIN_ROOM_M2, **cover_options) -> RoomEvaluation:
    """Plan and score every room of ``labels`` alone; the mean over rooms beside the area-weighted one.

    Parameters
    ----------
    grid : GridMap
    labels : int array, ``.npy`` path or labels image
        The ground-truth rooms (:func:`read_room_labels`), of the map's shape.
    min_room_m2 : float
        Labels with less free floor are no room (default 0.5 m^2).
    **cover_options
        Passed to :func:`antpath.cover` for every room (``robot_radius_m``, ``order``,
        ``seed``, ``yardstick``, ...).

    Returns
    -------
    RoomEvaluation

    Raises
    ------
    RoomLabelsMismatch
        Labels of another shape than the map.
    InvalidParameter
        No room in the labels, or a bad cover option.

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.grid import GridMap
    >>> labels = np.zeros((10, 8), int); labels[:, :6] = 1; labels[:, 6:] = 2  # room 2: 2 cells wide
    >>> done = evaluate_rooms(GridMap(np.zeros((10, 8), bool)), labels, robot_radius=1, order="nn2opt",
    ...                       yardstick=False)
    >>> [r["status"] for r in done.rows], done.mean["coverage"], done.weighted["coverage"]
    (['ok', 'no admissible cell'], 0.5, 0.75)
    """
    labels = read_room_labels(labels, grid)
    areas, small = room_areas(grid, labels, min_room_m2)
    if not areas:
        raise InvalidParameter(f"the room labels hold no room of at least {min_room_m2:g} m^2 of free floor")
    rows = [score_room(grid, labels, k, **cover_options) for k in areas]
    mean, weighted = summarize_rooms(rows)
    return RoomEvaluation(rows, mean, weighted, small)
