"""Any-angle paths: the assembled cell path shortened by line of sight (string pulling).

A path of 8-connected moves turns at every step of a staircase; a robot drives straight
lines. After assembly every segment of the path (a wall pass, a lane, a transit) is pulled
straight: from each kept vertex the path jumps to the farthest later vertex of the same
segment (at most ``SPAN`` ahead) such that

- the straight line stays in the robot's free space: every point of it is farther than r
  from every blocked or forbidden cell centre (and from the map's outside), the same exact
  test the validator applies to every segment;
- no sweepable cell the path covered becomes uncovered: the path keeps, per cell, how many
  of its segments come within r of it, and a jump is taken only when no sweepable cell's
  count falls to zero.

Vertices stay cell centres (integers), segment ends are kept, so every segment keeps its
kind; the metrics (coverage, passes, length, turns, ``execution_s``) are then computed on
the polyline. ``smooth=False`` keeps the 8-connected path.

Examples
--------
>>> import numpy as np
>>> from antpath.coverage.smooth import pull_path
>>> free = np.ones((8, 12), bool)
>>> stairs = np.array([[1, 1], [1, 2], [2, 3], [2, 4], [3, 5], [3, 6], [4, 7]])
>>> keep = pull_path(stairs, [(0, 6)], ~free, np.zeros((8, 12), bool), 1.0)
>>> stairs[keep].tolist()
[[1, 1], [4, 7]]
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

#: a jump looks at most this many vertices ahead
SPAN = 80
_EPS = 1e-9


@njit(cache=True)
def _segment_clear(blocked, ar, ac, br, bc, r2):
    """True when every point of segment a-b is farther than sqrt(r2) from every blocked centre (outside = blocked)."""
    h, w = blocked.shape
    reach = int(math.floor(math.sqrt(r2))) + 1
    lo_r, hi_r = min(ar, br) - reach, max(ar, br) + reach
    lo_c, hi_c = min(ac, bc) - reach, max(ac, bc) + reach
    dr, dc = br - ar, bc - ac
    seg2 = dr * dr + dc * dc
    for r in range(lo_r, hi_r + 1):
        for c in range(lo_c, hi_c + 1):
            outside = r < 0 or c < 0 or r >= h or c >= w
            if not outside and not blocked[r, c]:
                continue
            t = 0.0 if seg2 == 0 else min(1.0, max(0.0, ((r - ar) * dr + (c - ac) * dc) / seg2))
            if (ar + t * dr - r) ** 2 + (ac + t * dc - c) ** 2 <= r2 + _EPS:
                return False
    return True


@njit(cache=True)
def _add_segment(count, ar, ac, br, bc, r2, delta):
    """Add ``delta`` to the count of every cell within sqrt(r2) of segment a-b."""
    h, w = count.shape
    reach = int(math.floor(math.sqrt(r2))) + 1
    dr, dc = br - ar, bc - ac
    seg2 = dr * dr + dc * dc
    for r in range(max(0, min(ar, br) - reach), min(h, max(ar, br) + reach + 1)):
        for c in range(max(0, min(ac, bc) - reach), min(w, max(ac, bc) + reach + 1)):
            t = 0.0 if seg2 == 0 else min(1.0, max(0.0, ((r - ar) * dr + (c - ac) * dc) / seg2))
            if (ar + t * dr - r) ** 2 + (ac + t * dc - c) ** 2 <= r2 + _EPS:
                count[r, c] += delta


@njit(cache=True)
def _stretch_box(pts, i, j, reach, h, w):
    lo_r, hi_r, lo_c, hi_c = h, -1, w, -1
    for k in range(i, j + 1):
        lo_r, hi_r = min(lo_r, pts[k, 0]), max(hi_r, pts[k, 0])
        lo_c, hi_c = min(lo_c, pts[k, 1]), max(hi_c, pts[k, 1])
    return max(0, lo_r - reach), min(h, hi_r + reach + 1), max(0, lo_c - reach), min(w, hi_c + reach + 1)


@njit(cache=True)
def _try_jump(count, sweepable, pts, i, best, j, r2):
    """Replace the path's i -> best jump and its original steps best..j by one jump i -> j.

    Keeps it and returns True when no sweepable cell's count falls to zero; else undoes it.
    """
    _add_segment(count, pts[i, 0], pts[i, 1], pts[best, 0], pts[best, 1], r2, -1)
    for k in range(best, j):
        _add_segment(count, pts[k, 0], pts[k, 1], pts[k + 1, 0], pts[k + 1, 1], r2, -1)
    _add_segment(count, pts[i, 0], pts[i, 1], pts[j, 0], pts[j, 1], r2, 1)
    h, w = count.shape
    r0, r1, c0, c1 = _stretch_box(pts, i, j, int(math.floor(math.sqrt(r2))) + 1, h, w)
    for r in range(r0, r1):
        for c in range(c0, c1):
            if sweepable[r, c] and count[r, c] <= 0:
                _add_segment(count, pts[i, 0], pts[i, 1], pts[j, 0], pts[j, 1], r2, -1)
                for k in range(best, j):
                    _add_segment(count, pts[k, 0], pts[k, 1], pts[k + 1, 0], pts[k + 1, 1], r2, 1)
                _add_segment(count, pts[i, 0], pts[i, 1], pts[best, 0], pts[best, 1], r2, 1)
                return False
    return True


@njit(cache=True)
def _jump_ok(reach, ar, ac, br, bc):
    """A jump that is a single move obeys the move rules: no repeated point, no corner cut."""
    dr, dc = abs(br - ar), abs(bc - ac)
    if dr == 0 and dc == 0:
        return False
    if dr == 1 and dc == 1:
        return reach[ar, bc] and reach[br, ac]
    return True


@njit(cache=True)
def _pull(pts, lo, hi, blocked, reach, sweepable, count, r2, span, keep):
    """Mark in ``keep`` the vertices of pts[lo..hi] the pulled path keeps (greedy, farthest jump)."""
    i = lo
    keep[lo] = True
    while i < hi:
        best = i + 1
        misses = 0
        for j in range(i + 2, min(hi, i + span) + 1):
            if _jump_ok(reach, pts[i, 0], pts[i, 1], pts[j, 0], pts[j, 1]) and \
                    _segment_clear(blocked, pts[i, 0], pts[i, 1], pts[j, 0], pts[j, 1], r2) and \
                    _try_jump(count, sweepable, pts, i, best, j, r2):
                best = j
                misses = 0
            else:
                misses += 1
                if misses > 4:
                    break
        keep[best] = True
        i = best
    keep[hi] = True


@njit(cache=True)
def _count_all(pts, r2, count):
    for k in range(pts.shape[0] - 1):
        _add_segment(count, pts[k, 0], pts[k, 1], pts[k + 1, 0], pts[k + 1, 1], r2, 1)
    if pts.shape[0] == 1:
        _add_segment(count, pts[0, 0], pts[0, 1], pts[0, 0], pts[0, 1], r2, 1)


def pull_path(path: np.ndarray, ranges, blocked: np.ndarray, sweepable: np.ndarray, radius: float,
              reachable: np.ndarray | None = None) -> np.ndarray:
    """Which vertices of ``path`` the pulled path keeps (a bool per vertex; see the module docstring).

    ``ranges`` are the ``(start, end)`` index ranges pulled one by one (their ends are kept);
    ``blocked`` is what the robot's centre must stay farther than ``radius`` from (blocked
    and forbidden cells), ``sweepable`` the cells whose coverage must not be lost, and
    ``reachable`` (default: everything not blocked) the cells a jump of a single diagonal
    move must not cut the corner of.

    Raises
    ------
    ValueError
        When the masks differ in shape.
    """
    pts = np.ascontiguousarray(np.asarray(path, np.int64).reshape(-1, 2))
    blocked = np.ascontiguousarray(blocked, np.bool_)
    sweepable = np.ascontiguousarray(sweepable, np.bool_)
    if blocked.shape != sweepable.shape:
        raise ValueError("blocked and sweepable masks must have one shape")
    reach = ~blocked if reachable is None else np.ascontiguousarray(reachable, np.bool_)
    keep = np.zeros(len(pts), np.bool_)
    if not len(pts):
        return keep
    # collinear interior vertices first (the same polyline, so the same cells): a straight lane
    # of 80 cells is then one jump, not 80 candidates
    ends = np.zeros(len(pts), np.bool_)
    for lo, hi in ranges:
        ends[lo] = ends[hi] = True
    turn = np.ones(len(pts), np.bool_)
    if len(pts) > 2:
        d = np.diff(pts, axis=0)
        turn[1:-1] = (d[1:] != d[:-1]).any(axis=1)
    alive = np.flatnonzero(turn | ends)
    sub = np.ascontiguousarray(pts[alive])
    index = np.full(len(pts), -1, np.int64)
    index[alive] = np.arange(len(alive))
    r2 = float(radius) ** 2
    count = np.zeros(blocked.shape, np.int32)
    _count_all(sub, r2, count)
    kept = np.zeros(len(sub), np.bool_)
    for lo, hi in ranges:
        a, b = int(index[lo]), int(index[hi])
        if b > a:
            _pull(sub, a, b, blocked, reach, sweepable, count, r2, SPAN, kept)
        kept[a] = kept[b] = True
    keep[alive[kept]] = True
    return keep
