"""A coverage path as metre poses in the map frame, for a Nav2 waypoint follower.

Cell ``(row, col)`` of a map with ``height`` rows, ``resolution`` metres per cell and
origin ``(x0, y0)`` (the lower-left corner, as ROS map_server gives it) has its centre at

    x = x0 + (col + 0.5) * resolution
    y = y0 + (height - 1 - row + 0.5) * resolution

since row 0 is the top of the image and y points up. Each pose's yaw is the heading to
the next point, ``atan2(dy, dx)`` in the map frame; the last point (and a point repeated
in place) keeps the previous heading. The orientation is the quaternion
``(0, 0, sin(yaw / 2), cos(yaw / 2))``.

Files, by extension: ``.yaml``/``.yml`` and ``.json`` hold a ``nav_msgs/Path``
(``header.frame_id: map``, ``poses``: a list of ``geometry_msgs/PoseStamped``), so
``ros2 topic pub`` or a small node can feed it to Nav2's ``follow_waypoints``; ``.csv``
holds ``x,y,yaw`` rows. Coordinates are written to the micrometre.

Examples
--------
>>> import numpy as np
>>> from antpath.coverage.result import CoverResult, Segment
>>> from antpath.coverage.poses import poses
>>> r = CoverResult(path=np.array([[1, 0], [1, 1], [0, 1]]), segments=[Segment("lane", 0, 2)],
...                 coverage=1.0, coverage_free=1.0, overlap=1.0, length_m=0.2,
...                 resolution=0.1, origin=(-1.0, 2.0), free=np.ones((2, 2), dtype=bool))
>>> [(round(x, 3), round(y, 3), round(yaw, 4)) for x, y, yaw in poses(r)]
[(-0.95, 2.05, 0.0), (-0.85, 2.05, 1.5708), (-0.85, 2.15, 1.5708)]
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
from pathlib import Path

import numpy as np
import yaml

from ..errors import InvalidParameter, UnsupportedOutput
from ..outputs import check_output, mark
from .result import CoverResult

#: the first line of a pose CSV (no comment line, so any CSV reader takes it; it is also its mark)
CSV_HEADER = "x,y,yaw"

Pose = tuple[float, float, float]
FORMATS = (".yaml", ".yml", ".json", ".csv")
#: decimals written (micrometres)
_DECIMALS = 6


def _map_height(result: CoverResult, height: int | None) -> int:
    if height is not None:
        if isinstance(height, bool) or int(height) != height or height < 1:
            raise InvalidParameter(f"height must be the map's number of rows (>= 1), got {height!r}")
        return int(height)
    for mask in (result.free, result.reachable, result.sweepable, result.covered, result.passes):
        if mask is not None:
            return int(np.shape(mask)[0])
    raise InvalidParameter(
        "the poses need the map's height in cells (row 0 is the top of the image): the result "
        "carries no mask; pass height=grid.height"
    )


def thin_collinear(path: np.ndarray) -> np.ndarray:
    """Indices of the points to keep: the ends and every turn (repeats dropped).

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.coverage.poses import thin_collinear
    >>> thin_collinear(np.array([[0, 0], [0, 1], [0, 2], [1, 2], [1, 2], [2, 2]])).tolist()
    [0, 2, 5]
    """
    path = np.asarray(path).reshape(-1, 2)
    if len(path) <= 2:
        return np.arange(len(path))
    moved = np.r_[True, (np.diff(path, axis=0) != 0).any(axis=1)]
    keep = np.flatnonzero(moved)  # the first of each run of repeats
    points = path[keep].astype(np.int64)
    steps = np.diff(points, axis=0)
    # a point stays when the step into it and the step out of it are not parallel and
    # of the same sense (cross product 0 and dot product > 0)
    cross = steps[:-1, 0] * steps[1:, 1] - steps[:-1, 1] * steps[1:, 0]
    dot = (steps[:-1] * steps[1:]).sum(axis=1)
    turn = (cross != 0) | (dot <= 0)
    return np.unique(np.r_[0, keep[1:-1][turn], keep[-1]])


def _headings(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Heading to the next point; a repeat keeps the previous one (leading repeats the first)."""
    dx, dy = np.diff(x), np.diff(y)
    moved = (dx != 0) | (dy != 0)
    if not moved.any():
        return np.zeros(len(x))
    step = np.arctan2(dy, dx)
    last_move = np.maximum.accumulate(np.where(moved, np.arange(len(step)), -1))
    last_move[last_move < 0] = np.flatnonzero(moved)[0]
    step = step[last_move]
    return np.r_[step, step[-1]]


def poses(result: CoverResult, *, thin: bool = False, height: int | None = None) -> list[Pose]:
    """The path as ``(x, y, yaw)`` in metres and radians in the map frame.

    Parameters
    ----------
    result : CoverResult
        Its ``path`` (cells, in order), ``resolution`` and ``origin``.
    thin : bool
        Drop points in the middle of straight runs (and repeats), keeping every turn and
        both ends: what a waypoint follower needs.
    height : int, optional
        The map's rows; by default the height of the result's masks.

    Returns
    -------
    list of (x, y, yaw)

    Raises
    ------
    InvalidParameter
        The path is not an (m, 2) array of cells, or the map height is unknown.

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.coverage.result import CoverResult
    >>> from antpath.coverage.poses import poses
    >>> r = CoverResult(path=np.array([[0, 0], [0, 1], [0, 2]]), segments=[], coverage=1.0,
    ...                 coverage_free=1.0, overlap=1.0, length_m=2.0)
    >>> poses(r, thin=True, height=1)
    [(0.5, 0.5, 0.0), (2.5, 0.5, 0.0)]
    """
    path = np.asarray(result.path)
    if path.size == 0:
        return []
    if path.ndim != 2 or path.shape[1] != 2 or not np.issubdtype(path.dtype, np.integer):
        raise InvalidParameter(f"a cover path is an (m, 2) array of integer cells, got shape {path.shape}")
    rows = _map_height(result, height)
    if thin:
        path = path[thin_collinear(path)]
    res = float(result.resolution)
    x = result.origin[0] + (path[:, 1] + 0.5) * res
    y = result.origin[1] + (rows - 1 - path[:, 0] + 0.5) * res
    yaw = _headings(x, y)
    return [(float(a), float(b), float(c)) for a, b, c in zip(x, y, yaw)]


def path_message(pose_list: list[Pose], frame_id: str = "map") -> dict:
    """A ``nav_msgs/Path`` as a dict: header and a ``geometry_msgs/PoseStamped`` per pose.

    Examples
    --------
    >>> from antpath.coverage.poses import path_message
    >>> msg = path_message([(1.0, 2.0, 0.0)])
    >>> msg["header"]["frame_id"], msg["poses"][0]["pose"]["orientation"]
    ('map', {'x': 0.0, 'y': 0.0, 'z': 0.0, 'w': 1.0})
    """
    def header() -> dict:  # a fresh dict each time: shared ones become YAML anchors
        return {"frame_id": frame_id, "stamp": {"sec": 0, "nanosec": 0}}

    stamped = []
    for x, y, yaw in pose_list:
        stamped.append({
            "header": header(),
            "pose": {
                "position": {"x": round(x, _DECIMALS), "y": round(y, _DECIMALS), "z": 0.0},
                "orientation": {"x": 0.0, "y": 0.0, "z": round(math.sin(yaw / 2), 9),
                                "w": round(math.cos(yaw / 2), 9)},
            },
        })
    return {"header": header(), "poses": stamped}


def save_poses(
    result: CoverResult,
    path: str | os.PathLike,
    *,
    thin: bool = False,
    height: int | None = None,
    frame_id: str = "map",
    force: bool = False,
) -> int:
    """Write the path's poses to ``path``: a ``nav_msgs/Path`` (.yaml/.yml/.json) or ``x,y,yaw`` CSV.

    Parameters
    ----------
    result : CoverResult
    path : path
        The extension chooses the format.
    thin : bool
        Keep only the ends and the turns (see :func:`poses`).
    height : int, optional
        The map's rows, when the result carries no mask.
    frame_id : str
        The frame of the header and of every pose.
    force : bool
        Replace a file that antpath did not write as poses (a map YAML, say).

    Returns
    -------
    int
        The number of poses written.

    Raises
    ------
    UnsupportedOutput
        The extension is not .yaml, .yml, .json or .csv.
    OutputExists
        ``path`` exists and is not a pose file antpath wrote (an input map, perhaps).
    InvalidParameter
        The file cannot be written, or the map height is unknown.

    Examples
    --------
    >>> import json, tempfile, pathlib, numpy as np
    >>> from antpath.coverage.result import CoverResult
    >>> from antpath.coverage.poses import save_poses
    >>> r = CoverResult(path=np.array([[0, 0], [0, 1]]), segments=[], coverage=1.0,
    ...                 coverage_free=1.0, overlap=1.0, length_m=1.0)
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "plan.json"
    >>> save_poses(r, out, height=1)
    2
    >>> json.loads(out.read_text())["poses"][1]["pose"]["position"]
    {'x': 1.5, 'y': 0.5, 'z': 0.0}
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in FORMATS:
        raise UnsupportedOutput(
            f"cannot write poses to {path}: unknown extension {path.suffix!r}; use .yaml, .yml, .json or .csv"
        )
    check_output(path, "--poses", kind="poses", force=force)
    pose_list = poses(result, thin=thin, height=height)
    if suffix == ".csv":
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(CSV_HEADER.split(","))
        writer.writerows([f"{v:.{_DECIMALS}f}" for v in pose] for pose in pose_list)
        text = buffer.getvalue()
    elif suffix == ".json":
        text = json.dumps(path_message(pose_list, frame_id)) + "\n"
    else:
        note = f"# {mark('poses')}: nav_msgs/Path of {len(pose_list)} poses, map {result.map_name or '?'}\n"
        text = note + yaml.safe_dump(path_message(pose_list, frame_id), sort_keys=False, default_flow_style=None)
    try:
        path.write_text(text, encoding="utf-8")
    except OSError as exc:
        raise InvalidParameter(
            f"cannot write {path}: {exc.strerror or exc}; check that the folder exists and is writable"
        ) from None
    return len(pose_list)
