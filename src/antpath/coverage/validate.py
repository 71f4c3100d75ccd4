"""Checks every coverage path must pass: moves (or clear straight segments), corners, reachable cells, dock to dock.

Examples
--------
>>> import numpy as np
>>> from antpath.coverage.validate import validate_cover_path
>>> reachable = np.ones((3, 3), bool); reachable[0, 1] = False
>>> validate_cover_path(np.array([[1, 1], [1, 2], [1, 1]]), reachable, dock=(1, 1))
[]
>>> validate_cover_path(np.array([[1, 1], [0, 2], [1, 1]]), reachable, dock=(1, 1))[0]
'step 0: (1, 1) -> (0, 2) cuts the corner of (0, 1)'
"""

from __future__ import annotations

import numpy as np

from ..errors import InvalidCoverPath
from .smooth import _segment_clear

__all__ = ["InvalidCoverPath", "validate_cover_path"]


def validate_cover_path(path, reachable: np.ndarray, dock=None, *, forbidden: np.ndarray | None = None,
                        limit: int = 20, raise_: bool = False, blocked: np.ndarray | None = None,
                        radius: float | None = None) -> list[str]:
    """Problems of a coverage path (empty when it is valid).

    Checks: every step goes to one of the 8 neighbours (no jump, no repeated point); a
    diagonal step has both orthogonal cells reachable (no corner cutting); every point is
    reachable (so never blocked, forbidden or non-admissible) and not forbidden; the path
    starts and ends at the dock. With ``blocked`` (blocked and forbidden cells) and
    ``radius`` (cells), a longer straight step (an any-angle path, :mod:`.smooth`) is valid
    when every point of it is farther than ``radius`` from every blocked cell centre and
    from the map's outside, the exact test the robot's disk needs.

    Parameters
    ----------
    path : (m, 2) int
    reachable : bool array
    dock : (row, col), optional
        Default: the path's first point.
    forbidden : bool array, optional
        Keepout cells, checked on their own as well.
    limit : int
        At most this many problems are listed (then a count of the rest).
    raise_ : bool
        Raise :class:`InvalidCoverPath` listing them instead of returning.

    Raises
    ------
    InvalidCoverPath
        With ``raise_=True`` when there is a problem.

    Examples
    --------
    >>> import numpy as np
    >>> validate_cover_path(np.array([[0, 0], [0, 2]]), np.ones((1, 3), bool))[0]
    'step 0: (0, 0) -> (0, 2) is not a move to an 8-neighbour'
    """
    pts = np.asarray(path, np.int64).reshape(-1, 2)
    problems: list[str] = []
    if len(pts) == 0:
        problems.append("the path is empty")
    else:
        h, w = reachable.shape
        inside = (pts[:, 0] >= 0) & (pts[:, 0] < h) & (pts[:, 1] >= 0) & (pts[:, 1] < w)
        for i in np.flatnonzero(~inside)[:limit]:
            problems.append(f"point {i}: {tuple(pts[i].tolist())} is outside the map")
        ok = np.zeros(len(pts), bool)
        ok[inside] = reachable[pts[inside, 0], pts[inside, 1]]
        bad_forbidden = np.zeros(len(pts), bool)
        if forbidden is not None:
            bad_forbidden[inside] = forbidden[pts[inside, 0], pts[inside, 1]]
        for i in np.flatnonzero(inside & (~ok | bad_forbidden))[:limit]:
            what = "forbidden (keepout)" if bad_forbidden[i] else "not reachable (blocked or too close to an obstacle)"
            problems.append(f"point {i}: {tuple(pts[i].tolist())} is {what}")
        problems += _steps(pts, reachable, inside, limit, blocked, radius)
        if dock is not None:
            dock = (int(dock[0]), int(dock[1]))
            for where, p in (("starts", pts[0]), ("ends", pts[-1])):
                if tuple(p.tolist()) != dock:
                    problems.append(f"the path {where} at {tuple(p.tolist())}, not at the dock {dock}")
    if len(problems) > limit:
        problems = problems[:limit] + [f"... and {len(problems) - limit} more"]
    if raise_ and problems:
        raise InvalidCoverPath("invalid coverage path: " + "; ".join(problems))
    return problems


def _steps(pts: np.ndarray, reachable: np.ndarray, inside: np.ndarray, limit: int,
           blocked: np.ndarray | None = None, radius: float | None = None) -> list[str]:
    out: list[str] = []
    if len(pts) < 2:
        return out
    step = np.diff(pts, axis=0)
    big = np.abs(step).max(1)
    segments = blocked is not None and radius is not None
    for i in np.flatnonzero(big != 1):
        a, b = tuple(pts[i].tolist()), tuple(pts[i + 1].tolist())
        if big[i] == 0:
            out.append(f"step {i}: {a} -> {b} repeats the point")
        elif not segments:
            out.append(f"step {i}: {a} -> {b} is not a move to an 8-neighbour")
        elif not _segment_clear(np.ascontiguousarray(blocked, np.bool_), a[0], a[1], b[0], b[1], float(radius) ** 2):
            out.append(f"step {i}: the segment {a} -> {b} passes within the robot's radius of an obstacle")
        if len(out) >= limit:
            break
    diag = np.flatnonzero((np.abs(step) == 1).all(1) & inside[:-1] & inside[1:])
    a, b = pts[diag], pts[diag + 1]
    corner1 = reachable[a[:, 0], b[:, 1]]
    corner2 = reachable[b[:, 0], a[:, 1]]
    for k in np.flatnonzero(~(corner1 & corner2))[:limit]:
        i = diag[k]
        cut = (int(a[k, 0]), int(b[k, 1])) if not corner1[k] else (int(b[k, 0]), int(a[k, 1]))
        out.append(f"step {i}: {tuple(pts[i].tolist())} -> {tuple(pts[i + 1].tolist())} cuts the corner of {cut}")
    return out
