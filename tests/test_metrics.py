"""Path metrics and the validator: each number by hand, each violation by name."""

from __future__ import annotations

import math

import numpy as np
import pytest

from antpath.grid import GridMap
from antpath.metrics import count_turns, min_clearance, path_length, turning_angle, validate_path

SQRT2 = math.sqrt(2.0)


def open_grid(h=5, w=5, resolution=1.0) -> GridMap:
    return GridMap(np.zeros((h, w), dtype=bool), resolution=resolution)


# -- length ---------------------------------------------------------------------------
@pytest.mark.parametrize(
    "path, straight, diagonal",
    [
        ([(0, 0)], 0, 0),
        ([(0, 0), (0, 1), (0, 2)], 2, 0),
        ([(0, 0), (1, 1), (2, 2)], 0, 2),
        ([(0, 0), (1, 1), (1, 2), (2, 3), (3, 3)], 2, 2),
        ([(4, 4), (3, 3), (3, 2), (2, 2)], 2, 1),
    ],
)
def test_length_counts_straight_and_diagonal_steps(path, straight, diagonal):
    assert path_length(path) == pytest.approx(straight + diagonal * SQRT2, abs=1e-12)


def test_length_of_equal_move_multisets_is_bit_equal():
    a = [(0, 0), (1, 1), (1, 2), (2, 3), (2, 4)]
    b = [(0, 0), (0, 1), (1, 2), (1, 3), (2, 4)]
    assert path_length(a) == path_length(b)


def test_paper_corner_to_corner_lengths():
    # 16 straight + 11 diagonal moves: the paper's 20x20 optimum 31.5563
    path = [(0, 0)]
    for _ in range(11):
        path.append((path[-1][0] + 1, path[-1][1] + 1))
    for _ in range(8):
        path.append((path[-1][0] + 1, path[-1][1]))
    for _ in range(8):
        path.append((path[-1][0], path[-1][1] + 1))
    assert path[-1] == (19, 19)
    assert round(path_length(path), 4) == 31.5563


def test_length_refuses_a_jump():
    with pytest.raises(ValueError, match="not neighbours"):
        path_length([(0, 0), (0, 2)])
    with pytest.raises(ValueError, match="not neighbours"):
        path_length([(0, 0), (0, 0)])


# -- turns and turning angle ----------------------------------------------------------
@pytest.mark.parametrize(
    "path, turns, angle",
    [
        ([(0, 0)], 0, 0.0),
        ([(0, 0), (0, 1)], 0, 0.0),
        ([(0, 0), (0, 1), (0, 2), (0, 3)], 0, 0.0),
        ([(0, 0), (0, 1), (1, 2)], 1, 45.0),  # E then SE
        ([(0, 0), (0, 1), (1, 1)], 1, 90.0),  # E then S
        ([(0, 0), (0, 1), (1, 0)], 1, 135.0),  # E then SW
        ([(0, 1), (0, 2), (0, 1)], 1, 180.0),  # E then W: a reversal
        ([(0, 0), (0, 1), (1, 1), (1, 2), (2, 2)], 3, 270.0),  # staircase E S E S
        ([(2, 0), (1, 1), (0, 2), (0, 3), (1, 4)], 2, 90.0),  # NE NE E SE
        ([(1, 0), (0, 1), (1, 2)], 1, 90.0),  # NE then SE, across the N/E boundary of the numbering
        ([(0, 1), (1, 0), (0, 0)], 1, 135.0),  # SW then N: wraps past move 7
    ],
)
def test_turns_and_turning_angle(path, turns, angle):
    assert count_turns(path) == turns
    assert turning_angle(path) == angle


def test_turning_angle_is_symmetric_under_reversal():
    path = [(0, 0), (1, 1), (1, 2), (2, 2), (3, 1), (3, 0)]
    assert turning_angle(path) == turning_angle(path[::-1])
    assert count_turns(path) == count_turns(path[::-1])


# -- clearance ------------------------------------------------------------------------
def test_clearance_is_in_metres_and_takes_the_closest_cell():
    blocked = np.zeros((6, 6), dtype=bool)
    blocked[0, 5] = True
    for resolution in (1.0, 0.05, 0.25):
        grid = GridMap(blocked, resolution=resolution)
        path = [(5, 0), (4, 1), (3, 2), (2, 3)]
        # the closest path cell to (0, 5) is (2, 3): sqrt(4 + 4) cells away
        assert min_clearance(grid, path) == pytest.approx(resolution * math.hypot(2, 2))


def test_clearance_without_obstacles_is_infinite_and_empty_path_nan():
    grid = open_grid()
    assert math.isinf(min_clearance(grid, [(0, 0), (1, 1)]))
    assert math.isnan(min_clearance(grid, []))


def test_clearance_next_to_a_wall_is_one_cell():
    blocked = np.zeros((3, 4), dtype=bool)
    blocked[1, :] = True
    blocked[1, 3] = False
    grid = GridMap(blocked, resolution=0.5)
    assert min_clearance(grid, [(0, 0), (0, 1), (0, 2), (0, 3), (1, 3), (2, 3)]) == pytest.approx(0.5)


# -- validator ------------------------------------------------------------------------
@pytest.fixture
def walled() -> GridMap:
    # row 1 is blocked at columns 1 and 2
    blocked = np.zeros((3, 4), dtype=bool)
    blocked[1, 1:3] = True
    return GridMap(blocked)


def test_a_valid_path_gives_none(walled):
    path = [(0, 0), (1, 0), (2, 0), (2, 1), (2, 2), (2, 3)]
    assert validate_path(walled, path, (0, 0), (2, 3)) is None
    assert validate_path(walled, path, (0, 0), (2, 3), claimed_length=5.0) is None


def test_validator_reports_a_blocked_cell(walled):
    message = validate_path(walled, [(0, 0), (0, 1), (1, 1), (2, 1)], (0, 0), (2, 1))
    assert message is not None and "blocked" in message and "(1, 1)" in message


def test_validator_reports_a_cell_outside_the_map(walled):
    message = validate_path(walled, [(0, 0), (-1, 0), (0, 0)], (0, 0), (0, 0))
    assert message is not None and "outside" in message


def test_validator_reports_a_jump(walled):
    message = validate_path(walled, [(0, 0), (0, 2), (0, 3)], (0, 0), (0, 3))
    assert message is not None and "jump" in message and "(0, 2)" in message


def test_validator_reports_a_corner_cut(walled):
    path = [(0, 0), (0, 1), (0, 2), (0, 3), (1, 3), (2, 2)]
    message = validate_path(walled, path, (0, 0), (2, 2))
    assert message is not None and "corner" in message
    assert validate_path(walled, path, (0, 0), (2, 2), corner_cutting=True) is None


def test_validator_reports_a_diagonal_under_4_connectivity():
    grid = open_grid()
    message = validate_path(grid, [(0, 0), (1, 1)], (0, 0), (1, 1), connectivity=4)
    assert message is not None and "4-connectivity" in message
    assert validate_path(grid, [(0, 0), (1, 1)], (0, 0), (1, 1)) is None


def test_validator_reports_a_wrong_start(walled):
    message = validate_path(walled, [(0, 1), (0, 2)], (0, 0), (0, 2))
    assert message is not None and "start" in message


def test_validator_reports_a_wrong_end(walled):
    message = validate_path(walled, [(0, 0), (0, 1)], (0, 0), (0, 2))
    assert message is not None and "goal" in message


def test_validator_reports_a_length_mismatch(walled):
    path = [(0, 0), (0, 1), (0, 2)]
    message = validate_path(walled, path, (0, 0), (0, 2), claimed_length=2.5)
    assert message is not None and "length" in message
    assert validate_path(walled, path, (0, 0), (0, 2), claimed_length=2.0) is None


def test_validator_reports_an_empty_path(walled):
    assert "empty" in validate_path(walled, [], (0, 0), (0, 0))
