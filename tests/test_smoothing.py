"""plan(smooth=True): line of sight between cell centres, against a brute-force twin; the smoothed path."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest

import antpath
from antpath.errors import InvalidParameter
from antpath.metrics import path_length
from antpath.smoothing import line_of_sight, polyline_length, polyline_turns, smooth_path


def _cells_at(x: Fraction) -> list[int]:
    """The cell indices a coordinate lies in: two on a border (x - 1/2 whole)."""
    if (x - Fraction(1, 2)).denominator == 1:
        return [int(x - Fraction(1, 2)), int(x + Fraction(1, 2))]
    return [math.floor(x + Fraction(1, 2))]


def sampled_sight(blocked, a, b, corner_cutting=False):
    """The obvious twin, in exact fractions: every border crossing and every point between two is a sample."""
    h, w = blocked.shape
    dr, dc = b[0] - a[0], b[1] - a[1]
    n = 4 * max(1, abs(dr)) * max(1, abs(dc))
    for k in range(n + 1):
        t = Fraction(k, n)
        rows, cols = _cells_at(a[0] + t * dr), _cells_at(a[1] + t * dc)
        if corner_cutting and len(rows) == 2 and len(cols) == 2:
            # exactly on a grid corner: the cells beside it are the two the segment runs between
            cells = [(rows[0], cols[0]), (rows[1], cols[1])] if dr * dc > 0 else [(rows[0], cols[1]), (rows[1], cols[0])]
        else:
            cells = [(i, j) for i in rows for j in cols]
        for i, j in cells:
            if not (0 <= i < h and 0 <= j < w) or blocked[i, j]:
                return False
    return True


@pytest.mark.parametrize("corner_cutting", [False, True])
def test_line_of_sight_equals_its_brute_force_twin(corner_cutting):
    rng = np.random.default_rng(3)
    for _ in range(400):
        blocked = rng.random((12, 12)) < 0.2
        a, b = tuple(rng.integers(0, 12, 2)), tuple(rng.integers(0, 12, 2))
        blocked[a] = blocked[b] = False
        assert line_of_sight(blocked, a, b, corner_cutting) == sampled_sight(blocked, a, b, corner_cutting), (a, b)


def test_a_corner_between_two_obstacles_blocks_the_diagonal_unless_corner_cutting():
    blocked = np.array([[0, 1], [1, 0]], bool)
    assert not line_of_sight(blocked, (0, 0), (1, 1))
    assert line_of_sight(blocked, (0, 0), (1, 1), corner_cutting=True)


def test_the_smoothed_path_is_shorter_sees_every_jump_and_keeps_its_ends():
    rng = np.random.default_rng(11)
    for _ in range(30):
        blocked = rng.random((25, 25)) < 0.2
        blocked[0, 0] = blocked[-1, -1] = False
        r = antpath.plan(blocked, algorithm="astar", smooth=True)
        if not r.found:
            continue
        s = r.smoothed_path
        assert s[0] == r.path[0] and s[-1] == r.path[-1]
        assert all(line_of_sight(blocked, a, b) for a, b in zip(s[:-1], s[1:]))
        assert r.smoothed_length <= path_length(r.path) + 1e-9
        assert r.smoothed_length == pytest.approx(polyline_length(s)) and r.smoothed_turns == polyline_turns(s)


def test_plan_smooth_in_the_result_json_and_the_table(capsys):
    grid = antpath.load_map("demo30")
    r = antpath.plan(grid, algorithm="astar", smooth=True)
    d = r.to_dict()
    assert d["smoothed_length"] < d["length"] and d["smoothed_turns"] < d["turns"]
    assert antpath.plan(grid, algorithm="astar").smoothed_path is None
    with pytest.raises(InvalidParameter):
        antpath.plan(grid, algorithm="astar", smooth="yes")
    from antpath.cli import main

    assert main(["plan", "demo30", "--smooth"]) == 0
    header = capsys.readouterr().out.splitlines()[0].split()
    assert "smoothed" in header and header.count("turns") == 2


def test_smoothing_an_open_diagonal_is_one_segment():
    free = np.zeros((6, 6), bool)
    assert smooth_path(free, [(0, 0), (0, 1), (1, 2), (2, 3), (3, 4), (4, 5)]) == [(0, 0), (4, 5)]
