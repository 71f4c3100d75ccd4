"""A coverage path as metre poses in the map frame, for a Nav2 waypoint follower.

Cell ``(row, col)`` of a map with ``height`` rows, ``resolution`` metres per cell and
origin ``(x0, y0)`` (the lower-left corner, as ROS map_server gives it) has its centre at

    x = x0 + (col + 0.5) * resolution
    y = y0 + (height - 1 - row + 0.5) * resolution

since row 0 is the top of the image and y points up. Each pose's yaw is the heading to
the next point, ``atan2(dy, dx)`` in the map frame; the last point (and a point repeated
in place) keeps the previous heading. The orientation is the quaternion
``(0, 0, sin(yaw / 2), cos(yaw / 2))``.

Every pose has a kind (:func:`pose_kinds`): ``lane`` (a cleaning pass), ``transit`` (driving
between sweeps, the connectors between lanes, the mop-up spots) or ``edge`` (a wall pass);
a point where two segments meet takes the cleaning kind (a lane end is a lane pose).

Thinning (:func:`thin_indices`, ``thin=True``, ``antpath cover --thin``) keeps both ends of
every segment (every lane end), every turn, and drops the points in between that lie within
``tolerance_m`` of the kept polyline (default half a cell: the thinned path never leaves
the cells of the planned one). A waypoint follower needs nothing more.

Files, by extension: ``.yaml``/``.yml`` and ``.json`` hold a ``nav_msgs/Path``
(``header.frame_id: map``, ``poses``: a list of ``geometry_msgs/PoseStamped``); the YAML has
one pose per line, its kind in a comment. ``.csv`` holds ``x,y,yaw`` rows (``x,y,yaw,kind``
with ``labels=True``, as the command writes it). Coordinates are written to the micrometre.
Files are written atomically (a temporary file moved into place). docs/coverage.md shows
how to send a plan of any size to Nav2 (a small rclpy node, in chunks).

Examples
--------
>>> import numpy as np
>>> from antpath.coverage.result import CoverResult, Segment
>>> from antpath.io.poses import poses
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

from ..coverage.result import CoverResult
from ..errors import InvalidParameter, OutputWriteError, UnsupportedOutput
from ..outputs import check_output, check_writable, mark, write_text_atomic

#: the first line of a pose CSV (no comment line, so any CSV reader takes it; it is also its mark)
CSV_HEADER = "x,y,yaw"

Pose = tuple[float, float, float]
FORMATS = (".yaml", ".yml", ".json", ".csv")
#: decimals written (micrometres)
_DECIMALS = 6
#: pose kinds, and which wins at a point two segments share (a lane end stays a lane pose)
KINDS = ("transit", "edge", "lane")
#: default thinning tolerance, in cells (half a cell: the thinned path stays in the path's cells)
THIN_TOLERANCE_CELLS = 0.5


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
    >>> from antpath.io.poses import thin_collinear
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


def pose_kinds(result: CoverResult) -> list[str]:
    """The kind of every path point: ``lane``, ``transit`` or ``edge`` (from ``result.segments``).

    A point two segments share takes the cleaning kind (lane over edge over transit), so
    both ends of a lane are lane poses; a point in no segment is a transit.

    Raises
    ------
    InvalidParameter
        Never for a result of :func:`antpath.cover`.

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.coverage.result import CoverResult, Segment
    >>> r = CoverResult(path=np.array([[0, 0], [0, 1], [0, 2], [1, 2]]), coverage=1.0, coverage_free=1.0,
    ...                 segments=[Segment("transit", 0, 1), Segment("lane", 1, 2), Segment("transit", 2, 3)],
    ...                 overlap=1.0, length_m=3.0)
    >>> pose_kinds(r)
    ['transit', 'lane', 'lane', 'transit']
    """
    n = len(np.asarray(result.path).reshape(-1, 2))
    rank = np.zeros(n, np.int64)  # index into KINDS: the highest kind of any segment holding the point
    for seg in result.segments:
        k = KINDS.index(seg.kind) if seg.kind in KINDS else 0
        part = rank[max(seg.start, 0):min(seg.end, n - 1) + 1]
        np.maximum(part, k, out=part)
    return [KINDS[k] for k in rank.tolist()]


def _segment_distances(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance of each point to the segment a-b."""
    ab = b - a
    length2 = float(ab @ ab)
    if length2 == 0.0:
        return np.hypot(*(points - a).T)
    t = np.clip(((points - a) @ ab) / length2, 0.0, 1.0)
    return np.hypot(*(points - (a + t[:, None] * ab)).T)


def _simplify(points: np.ndarray, tolerance: float) -> np.ndarray:
    """Ramer-Douglas-Peucker: which of ``points`` to keep so every dropped one lies within ``tolerance``."""
    keep = np.zeros(len(points), bool)
    keep[[0, -1]] = True
    stack = [(0, len(points) - 1)]
    while stack:
        i, j = stack.pop()
        if j - i < 2:
            continue
        d = _segment_distances(points[i + 1:j], points[i], points[j])
        k = int(np.argmax(d))
        if d[k] > tolerance:
            keep[i + 1 + k] = True
            stack += [(i, i + 1 + k), (i + 1 + k, j)]
    return keep


def thin_indices(path: np.ndarray, keep=(), tolerance: float = THIN_TOLERANCE_CELLS) -> np.ndarray:
    """Indices of the points a waypoint follower needs: both ends, every index in ``keep``
    (segment ends), every turn; between them, points within ``tolerance`` cells of the kept
    polyline are dropped (Ramer-Douglas-Peucker). ``tolerance=0`` drops only collinear points.

    Every point of the path lies within ``tolerance`` of the thinned polyline (the farthest
    point of a straight piece from a segment is one of its ends, so the exactly collinear
    points dropped first change nothing).

    Raises
    ------
    InvalidParameter
        A negative or non-finite tolerance.

    Examples
    --------
    >>> import numpy as np
    >>> stairs = np.array([[0, 0], [0, 1], [1, 2], [1, 3], [2, 4], [2, 5]])   # a line at slope 1/2
    >>> thin_indices(stairs, tolerance=0).tolist(), thin_indices(stairs).tolist()
    ([0, 1, 2, 3, 4, 5], [0, 5])
    >>> thin_indices(stairs, keep=[3]).tolist()
    [0, 3, 5]
    """
    if not isinstance(tolerance, (int, float, np.integer, np.floating)) or not math.isfinite(tolerance) \
            or tolerance < 0:
        raise InvalidParameter(f"the thinning tolerance must be a number of cells >= 0, got {tolerance!r}")
    path = np.asarray(path).reshape(-1, 2)
    if len(path) <= 2:
        return np.arange(len(path))
    forced = np.unique(np.r_[0, len(path) - 1, np.asarray(keep, np.int64).ravel()])
    forced = forced[(forced >= 0) & (forced < len(path))]
    candidates = np.union1d(thin_collinear(path), forced)
    if tolerance == 0:
        return candidates
    points = path[candidates].astype(float)
    kept = np.zeros(len(candidates), bool)
    anchors = np.flatnonzero(np.isin(candidates, forced))
    for a, b in zip(anchors[:-1], anchors[1:]):
        kept[a:b + 1] |= _simplify(points[a:b + 1], float(tolerance))
    return candidates[kept]


def _tolerance_cells(result: CoverResult, tolerance_m) -> float:
    if tolerance_m is None:
        return THIN_TOLERANCE_CELLS
    ok = isinstance(tolerance_m, (int, float, np.integer, np.floating)) and not isinstance(tolerance_m, bool)
    if not ok or not math.isfinite(tolerance_m) or tolerance_m < 0:
        raise InvalidParameter(f"thin tolerance must be a number of metres >= 0, got {tolerance_m!r}")
    return float(tolerance_m) / float(result.resolution)


def selected(result: CoverResult, *, thin: bool = False, tolerance_m: float | None = None) -> np.ndarray:
    """Indices of the path points written as poses: all, or thinned (:func:`thin_indices`,
    keeping both ends of every segment).

    Raises
    ------
    InvalidParameter
        A bad tolerance.

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.coverage.result import CoverResult, Segment
    >>> r = CoverResult(path=np.array([[0, 0], [0, 1], [0, 2], [0, 3]]), coverage=1.0, coverage_free=1.0,
    ...                 segments=[Segment("lane", 0, 2), Segment("transit", 2, 3)], overlap=1.0, length_m=3.0)
    >>> selected(r).tolist(), selected(r, thin=True).tolist()
    ([0, 1, 2, 3], [0, 2, 3])
    """
    path = np.asarray(result.path).reshape(-1, 2)
    if not thin:
        return np.arange(len(path))
    ends = [i for seg in result.segments for i in (seg.start, seg.end)]
    return thin_indices(path, ends, _tolerance_cells(result, tolerance_m))


def poses(result: CoverResult, *, thin: bool = False, height: int | None = None,
          tolerance_m: float | None = None) -> list[Pose]:
    """The path as ``(x, y, yaw)`` in metres and radians in the map frame.

    Parameters
    ----------
    result : CoverResult
        Its ``path`` (cells, in order), ``resolution`` and ``origin``.
    thin : bool
        Keep both ends of every segment and every turn, and drop the points within
        ``tolerance_m`` of the kept polyline (:func:`thin_indices`): what a waypoint
        follower needs.
    height : int, optional
        The map's rows; by default the height of the result's masks.
    tolerance_m : float, optional
        Thinning tolerance in metres (default half a cell).

    Returns
    -------
    list of (x, y, yaw)

    Raises
    ------
    InvalidParameter
        The path is not an (m, 2) array of cells, the map height is unknown, or a bad tolerance.

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.coverage.result import CoverResult
    >>> from antpath.io.poses import poses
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
    path = path[selected(result, thin=thin, tolerance_m=tolerance_m)]
    res = float(result.resolution)
    x = result.origin[0] + (path[:, 1] + 0.5) * res
    y = result.origin[1] + (rows - 1 - path[:, 0] + 0.5) * res
    yaw = _headings(x, y)
    return [(float(a), float(b), float(c)) for a, b, c in zip(x, y, yaw)]


def path_message(pose_list: list[Pose], frame_id: str = "map") -> dict:
    """A ``nav_msgs/Path`` as a dict: header and a ``geometry_msgs/PoseStamped`` per pose.

    Examples
    --------
    >>> from antpath.io.poses import path_message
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


def _yaml_text(pose_list: list[Pose], kinds: list[str], frame_id: str, note: str) -> str:
    """The nav_msgs/Path as YAML, one pose per line with its kind in a comment.

    Written by hand (flow mappings, fixed-point numbers that YAML reads as floats):
    ``yaml.safe_dump`` takes seconds on a real plan and puts everything on its own lines.
    """
    frame = json.dumps(frame_id)  # a JSON string is a valid YAML scalar, whatever it holds
    stamp = f"{{frame_id: {frame}, stamp: {{sec: 0, nanosec: 0}}}}"
    lines = [note, f"header: {stamp}", "poses:" if pose_list else "poses: []"]
    for (x, y, yaw), kind in zip(pose_list, kinds):
        lines.append(
            f"- {{header: {stamp}, pose: {{position: {{x: {x:.{_DECIMALS}f}, y: {y:.{_DECIMALS}f}, z: 0.0}}, "
            f"orientation: {{x: 0.0, y: 0.0, z: {math.sin(yaw / 2):.9f}, w: {math.cos(yaw / 2):.9f}}}}}}}  # {kind}")
    return "\n".join(lines) + "\n"


def check_pose_target(path: str | os.PathLike, *, inputs=(), force: bool = False) -> Path:
    """Check, before any planning, that poses can be written to ``path``.

    Raises
    ------
    UnsupportedOutput
        The extension is not .yaml, .yml, .json or .csv.
    OutputExists
        ``path`` is one of ``inputs``, or exists and is not a pose file antpath wrote.
    OutputWriteError
        Its folder is missing or cannot be written.

    Examples
    --------
    >>> check_pose_target("plan.txt")
    Traceback (most recent call last):
    ...
    antpath.errors.UnsupportedOutput: cannot write poses to plan.txt: unknown extension '.txt'; use .yaml, .yml, .json or .csv
    """
    path = Path(path)
    if path.suffix.lower() not in FORMATS:
        raise UnsupportedOutput(
            f"cannot write poses to {path}: unknown extension {path.suffix!r}; use .yaml, .yml, .json or .csv"
        )
    check_output(path, "--poses", inputs=inputs, kind="poses", force=force)
    return check_writable(path, "--poses")


def save_poses(
    result: CoverResult,
    path: str | os.PathLike,
    *,
    thin: bool = False,
    tolerance_m: float | None = None,
    labels: bool = False,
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
    thin, tolerance_m, height
        As for :func:`poses`.
    labels : bool
        CSV: a fourth column ``kind`` (lane, transit, edge). The YAML always carries the kind
        of each pose in a comment; the JSON is the bare message.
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
    OutputWriteError
        The file cannot be written (an existing one is then left as it was).
    InvalidParameter
        The map height is unknown, or a bad tolerance.

    Examples
    --------
    >>> import json, tempfile, pathlib, numpy as np
    >>> from antpath.coverage.result import CoverResult
    >>> from antpath.io.poses import save_poses
    >>> r = CoverResult(path=np.array([[0, 0], [0, 1]]), segments=[], coverage=1.0,
    ...                 coverage_free=1.0, overlap=1.0, length_m=1.0)
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "plan.json"
    >>> save_poses(r, out, height=1)
    2
    >>> json.loads(out.read_text())["poses"][1]["pose"]["position"]
    {'x': 1.5, 'y': 0.5, 'z': 0.0}
    """
    path = check_pose_target(path, force=force)
    suffix = path.suffix.lower()
    pose_list = poses(result, thin=thin, height=height, tolerance_m=tolerance_m)
    kinds = np.array(pose_kinds(result), dtype=object)[selected(result, thin=thin, tolerance_m=tolerance_m)].tolist()
    if suffix == ".csv":
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(CSV_HEADER.split(",") + (["kind"] if labels else []))
        writer.writerows([*(f"{v:.{_DECIMALS}f}" for v in pose), *([kind] if labels else [])]
                         for pose, kind in zip(pose_list, kinds))
        text = buffer.getvalue()
    elif suffix == ".json":
        text = json.dumps(path_message(pose_list, frame_id)) + "\n"
    else:
        note = (f"# {mark('poses')}: nav_msgs/Path of {len(pose_list)} poses, map {result.map_name or '?'}; "
                "the kind of each pose (lane, transit, edge) in its comment")
        text = _yaml_text(pose_list, kinds, frame_id, note)
    try:
        write_text_atomic(path, text)
    except OSError as exc:
        raise OutputWriteError(f"cannot write poses to {path}: {exc.strerror or exc}; "
                               "check that the folder exists and is writable, and the disk has room") from None
    return len(pose_list)
