"""The evaluator: hand-counted coverage, passes and rotations, and slow twins for both kernels."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from antpath.coverage.evaluate import evaluate, footprint_passes, rotations


def dense(path, step=1 / 64):
    """Points along the polyline at most ``step`` apart (the slow twin's sampling)."""
    pts = np.asarray(path, float)
    out = [pts[0]]
    for a, b in zip(pts[:-1], pts[1:]):
        n = max(1, int(math.ceil(np.hypot(*(b - a)) / step)))
        out.extend(a + (b - a) * t for t in np.arange(1, n + 1) / n)
    return np.array(out)


def twin_passes(path, shape, radius):
    """Passes by brute force: walk the dense samples, count outside -> inside transitions."""
    rr, cc = np.mgrid[: shape[0], : shape[1]]
    inside_before = np.zeros(shape, bool)
    passes = np.zeros(shape, int)
    for p in dense(path):
        inside = (rr - p[0]) ** 2 + (cc - p[1]) ** 2 <= radius**2
        passes += inside & ~inside_before
        inside_before = inside
    return passes


def test_straight_pass_by_hand():
    free = np.ones((5, 9), bool)
    m = evaluate(np.array([[2, c] for c in range(1, 8)]), radius=1.0, sweepable=free, free=free)
    # row 2: columns 0..8 (ends reach 1 beyond), rows 1 and 3: columns 1..7
    assert m.counts["covered"] == 9 + 7 + 7
    assert m.overlap == 1.0 and m.rotations_30 == 0 and m.total_rotation_rad == 0.0
    assert m.length_m == 6.0
    assert math.isclose(m.coverage, 23 / 45)


def test_there_and_back_counts_two_passes_where_the_footprint_left():
    passes = footprint_passes(np.array([[2, 0], [2, 8], [2, 0]]), (5, 9), 1.0)
    assert passes[2, 3] == 2  # left behind as the robot went on to column 8, met again
    assert passes[2, 8] == 1  # under the footprint all through the turn
    assert rotations(np.array([[2, 0], [2, 8], [2, 0]])) == (1, math.pi)


def test_rotations_by_hand():
    assert rotations(np.array([[0, 0], [0, 3], [3, 3]])) == (1, math.pi / 2)
    # a staircase turns 45 degrees at every vertex: all above 30
    turns, total = rotations(np.array([[0, 0], [0, 1], [1, 2], [1, 3], [2, 4]]))
    assert turns == 3 and math.isclose(total, 3 * math.pi / 4)
    # repeated points are dropped, not counted as turns
    assert rotations(np.array([[0, 0], [0, 1], [0, 1], [0, 2]])) == (0, 0.0)
    assert rotations(np.array([[0, 0], [0, 1], [0, 2]]), threshold_deg=0)[0] == 0


def test_execution_time_formula():
    free = np.ones((5, 5), bool)
    m = evaluate(np.array([[0, 0], [0, 4], [4, 4]]), radius=1.0, sweepable=free, free=free,
                 resolution=0.1, speed_mps=0.2, turn_speed_radps=0.5)
    assert math.isclose(m.length_m, 0.8)
    assert math.isclose(m.execution_s, 0.8 / 0.2 + (math.pi / 2) / 0.5)


def test_blocked_cells_under_the_footprint_are_not_counted():
    free = np.ones((3, 3), bool)
    free[0, :] = False
    m = evaluate(np.array([[1, 0], [1, 2]]), radius=1.0, sweepable=free, free=free)
    assert m.counts["covered_free"] == 6 and m.coverage == 1.0


paths = st.lists(st.tuples(st.integers(-1, 1), st.integers(-1, 1)), min_size=1, max_size=14)


@settings(max_examples=40, deadline=None)
@given(paths, st.sampled_from([0.9, 1.37, 2.21]))
def test_kernel_equals_the_slow_twin(moves, radius):
    pts = [(5, 5)]
    for dr, dc in moves:
        if dr or dc:
            pts.append((pts[-1][0] + dr, pts[-1][1] + dc))
    path = np.array(pts)
    got = footprint_passes(path, (12, 12), radius)
    want = twin_passes(path, (12, 12), radius)
    # covered: identical (exact distance vs 1/64-cell sampling, radii away from cell distances)
    assert ((got > 0) == (want > 0)).all()
    assert (got == want).all()
