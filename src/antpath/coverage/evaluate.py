"""The metrics of a coverage path, exactly as the contract defines them (docs/coverage.md).

One evaluator scores every method. The path is the polyline through its cells' centres.

- *covered*: a cell whose centre lies within ``r`` of some point of the polyline. The
  distance from a centre to each segment is computed exactly (point-segment distance),
  which is the limit of sampling the polyline ever more finely: a cell a quarter-cell
  sampling calls covered is covered here too, and a cell covered here is within ``r`` plus
  at most an eighth of a cell of a quarter-cell sample.
- *passes*: the number of times a cell enters the footprint (the disk of radius ``r`` about
  the moving centre) along the path. The footprint meets a segment in one interval of it,
  so a cell's inside-intervals are joined along the path and counted; one straight pass
  counts 1. ``overlap`` = mean passes over covered cells.
- *rotations*: the turn at each vertex of the polyline (repeated points dropped);
  ``rotations_30`` counts turns over 30 degrees, ``total_rotation_rad`` sums ``|turn|``.
- *execution time* = length / speed + total rotation / turn speed (0.3 m/s, 0.52 rad/s).

Examples
--------
>>> import numpy as np
>>> from antpath.coverage.evaluate import footprint_passes, rotations
>>> passes = footprint_passes(np.array([[2, 1], [2, 5]]), (5, 7), 1.0)
>>> int((passes > 0).sum()), int(passes.max())
(17, 1)
>>> rotations(np.array([[0, 0], [0, 2], [2, 2]]))
(1, 1.5707963267948966)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

EPS = 1e-9


@dataclass(frozen=True)
class Metrics:
    """Every figure of one path (lengths in metres, angles in radians, time in seconds)."""

    coverage: float
    coverage_free: float
    overlap: float
    length_m: float
    rotations_30: int
    total_rotation_rad: float
    execution_s: float
    covered: np.ndarray
    passes: np.ndarray
    counts: dict


@njit(cache=True)
def _passes_kernel(points, h, w, radius, out):  # pragma: no cover - compiled
    last_end = np.full((h, w), -1.0)
    r2 = radius * radius + EPS
    reach = int(math.floor(radius)) + 1
    n = points.shape[0]
    for k in range(max(1, n - 1)):
        ar, ac = points[k, 0], points[k, 1]
        br, bc = (points[k + 1, 0], points[k + 1, 1]) if n > 1 else (ar, ac)
        dr, dc = br - ar, bc - ac
        seg2 = dr * dr + dc * dc
        for r in range(max(0, min(ar, br) - reach), min(h, max(ar, br) + reach + 1)):
            for c in range(max(0, min(ac, bc) - reach), min(w, max(ac, bc) + reach + 1)):
                # the footprint meets the segment where |a + t (b - a) - p|^2 <= r^2, t in [0, 1]
                pr, pc = ar - r, ac - c
                if seg2 == 0:
                    if pr * pr + pc * pc > r2:
                        continue
                    t0, t1 = 0.0, 1.0
                else:
                    b = 2.0 * (pr * dr + pc * dc)
                    cc = pr * pr + pc * pc - r2
                    disc = b * b - 4.0 * seg2 * cc
                    if disc < 0:
                        continue
                    sq = math.sqrt(disc)
                    t0 = max(0.0, (-b - sq) / (2.0 * seg2))
                    t1 = min(1.0, (-b + sq) / (2.0 * seg2))
                    if t0 > t1:
                        continue
                s0, s1 = k + t0, k + t1
                if last_end[r, c] < s0 - EPS:
                    out[r, c] += 1  # a new entry into the footprint
                if s1 > last_end[r, c]:
                    last_end[r, c] = s1


@njit(cache=True)
def _swept_kernel(points, radius, out):  # pragma: no cover - compiled
    h, w = out.shape
    r2 = radius * radius + EPS
    reach = int(math.floor(radius)) + 1
    n = points.shape[0]
    for k in range(max(1, n - 1)):
        ar, ac = points[k, 0], points[k, 1]
        br, bc = (points[k + 1, 0], points[k + 1, 1]) if n > 1 else (ar, ac)
        dr, dc = br - ar, bc - ac
        seg2 = dr * dr + dc * dc
        for r in range(max(0, min(ar, br) - reach), min(h, max(ar, br) + reach + 1)):
            for c in range(max(0, min(ac, bc) - reach), min(w, max(ac, bc) + reach + 1)):
                if out[r, c]:
                    continue
                t = 0.0 if seg2 == 0 else min(1.0, max(0.0, ((r - ar) * dr + (c - ac) * dc) / seg2))
                if (ar + t * dr - r) ** 2 + (ac + t * dc - c) ** 2 <= r2:
                    out[r, c] = True


def swept(path: np.ndarray, shape: tuple[int, int], radius: float, out: np.ndarray | None = None) -> np.ndarray:
    """Cells within ``radius`` of the path polyline (the same test as :func:`footprint_passes` > 0), OR-ed into ``out``.

    Cheaper than counting passes: no per-cell entry bookkeeping, nothing allocated but ``out``.

    Examples
    --------
    >>> import numpy as np
    >>> int(swept(np.array([[1, 0], [1, 4]]), (3, 5), 0.5).sum())
    5
    """
    if out is None:
        out = np.zeros(shape, np.bool_)
    points = np.ascontiguousarray(np.asarray(path, np.int64).reshape(-1, 2))
    if len(points):
        _swept_kernel(points, float(radius), out)
    return out


def footprint_passes(path: np.ndarray, shape: tuple[int, int], radius: float) -> np.ndarray:
    """Passes per cell of the disk footprint along the path (0 = never covered).

    Examples
    --------
    >>> import numpy as np
    >>> there_and_back = np.array([[1, 0], [1, 4], [1, 0]])
    >>> int(footprint_passes(there_and_back, (3, 5), 0.5)[1, 2])
    2
    """
    points = np.ascontiguousarray(np.asarray(path, np.int64).reshape(-1, 2))
    out = np.zeros(shape, np.int64)
    if len(points):
        _passes_kernel(points, shape[0], shape[1], float(radius), out)
    return out


def rotations(path: np.ndarray, threshold_deg: float = 30.0) -> tuple[int, float]:
    """(turns over ``threshold_deg``, total |turn| in radians) at the polyline's vertices.

    Examples
    --------
    >>> import numpy as np
    >>> rotations(np.array([[0, 0], [0, 1], [0, 0]]))   # a reversal is a turn of pi
    (1, 3.141592653589793)
    """
    pts = np.asarray(path, float).reshape(-1, 2)
    if len(pts) > 1:
        keep = np.concatenate([[True], (np.diff(pts, axis=0) != 0).any(1)])
        pts = pts[keep]
    if len(pts) < 3:
        return 0, 0.0
    step = np.diff(pts, axis=0)
    heading = np.arctan2(-step[:, 0], step[:, 1])  # rows grow downward: y = -row
    turn = np.abs((np.diff(heading) + math.pi) % (2 * math.pi) - math.pi)
    # a reversal maps to -pi by the modulo; its magnitude is pi either way
    return int((turn > math.radians(threshold_deg) + 1e-9).sum()), float(turn.sum())


def path_length_cells(path: np.ndarray) -> float:
    """Polyline length in cells."""
    pts = np.asarray(path, float).reshape(-1, 2)
    return float(np.hypot(*np.diff(pts, axis=0).T).sum()) if len(pts) > 1 else 0.0


def evaluate(path: np.ndarray, *, radius: float, sweepable: np.ndarray, free: np.ndarray,
             resolution: float = 1.0, speed_mps: float = 0.3, turn_speed_radps: float = 0.52) -> Metrics:
    """Score a path against the contract (see the module docstring).

    Parameters
    ----------
    path : (m, 2) int
        The robot centre's cells in order.
    radius : float
        Robot radius in cells.
    sweepable, free : bool arrays
        The contract's sweepable cells and all free (non-blocked, non-forbidden) cells.

    Raises
    ------
    ValueError
        Never for arrays of the map's shape.

    Examples
    --------
    >>> import numpy as np
    >>> free = np.ones((3, 5), bool)
    >>> m = evaluate(np.array([[1, 0], [1, 4]]), radius=1.0, sweepable=free, free=free)
    >>> m.coverage, m.overlap, m.length_m
    (1.0, 1.0, 4.0)
    """
    passes = footprint_passes(path, sweepable.shape, radius)
    covered = (passes > 0) & free  # blocked cells under the footprint are not floor
    n_sweep = int(sweepable.sum())
    n_free = int(free.sum())
    hit = covered & sweepable
    length = path_length_cells(path) * resolution
    turns, total = rotations(path)
    counts = {"free": n_free, "sweepable": n_sweep, "covered": int(hit.sum()),
              "covered_free": int(covered.sum())}
    return Metrics(
        coverage=float(hit.sum() / n_sweep) if n_sweep else 1.0,
        coverage_free=float(covered.sum() / n_free) if n_free else 1.0,
        overlap=float(passes[covered].mean()) if covered.any() else 0.0,
        length_m=length,
        rotations_30=turns,
        total_rotation_rad=total,
        execution_s=length / speed_mps + total / turn_speed_radps,
        covered=covered,
        passes=passes,
        counts=counts,
    )
