"""GridMap: neighbour table under each move rule, inflation, immutability, errors."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from antpath.errors import GoalOccupied, InvalidMap, InvalidParameter, OutsideMap, StartOccupied
from antpath.grid import MOVES, GridMap, move_between

SQRT2 = math.sqrt(2.0)


def naive_moves(blocked: np.ndarray, cell, connectivity=8, corner_cutting=False) -> dict:
    """Allowed moves from ``cell`` by the rule in words: target -> step cost."""
    h, w = blocked.shape
    r, c = cell
    out = {}
    if blocked[r, c]:
        return out
    for dr in (-1, 0, 1):
        for dc in (-1, 0, 1):
            if dr == dc == 0:
                continue
            diagonal = dr != 0 and dc != 0
            if diagonal and connectivity == 4:
                continue
            rr, cc = r + dr, c + dc
            if not (0 <= rr < h and 0 <= cc < w) or blocked[rr, cc]:
                continue
            if diagonal and not corner_cutting and (blocked[r + dr, c] or blocked[r, c + dc]):
                continue
            out[(rr, cc)] = SQRT2 if diagonal else 1.0
    return out


def table_moves(grid: GridMap, cell, **rule) -> dict:
    table = grid.neighbours(**rule)
    i = grid.index(cell)
    return {
        grid.cell(int(j)): float(table.step_cost[i, d])
        for d, j in enumerate(table.cells[i])
        if j >= 0
    }


maps = arrays(
    bool,
    st.tuples(st.integers(1, 9), st.integers(1, 9)),
    elements=st.booleans(),
)
rules = st.sampled_from(
    [dict(connectivity=8, corner_cutting=False), dict(connectivity=8, corner_cutting=True),
     dict(connectivity=4, corner_cutting=False)]
)


@settings(max_examples=150, deadline=None)
@given(maps, rules)
def test_neighbour_table_matches_the_rule_in_words(blocked, rule):
    grid = GridMap(blocked)
    for r in range(grid.height):
        for c in range(grid.width):
            assert table_moves(grid, (r, c), **rule) == naive_moves(blocked, (r, c), **rule)


@settings(max_examples=100, deadline=None)
@given(maps, rules)
def test_moves_are_symmetric_with_equal_cost(blocked, rule):
    grid = GridMap(blocked)
    table = grid.neighbours(**rule)
    for i in range(grid.n_cells):
        for d in range(8):
            j = int(table.cells[i, d])
            if j < 0:
                assert math.isinf(table.step_cost[i, d])
                continue
            back = (d + 4) % 8
            assert int(table.cells[j, back]) == i
            assert table.step_cost[j, back] == table.step_cost[i, d]


def test_no_corner_cutting_by_default():
    # . #
    # . .   the diagonal (0,0)->(1,1) passes the blocked (0,1): refused by default
    grid = GridMap(np.array([[0, 1], [0, 0]], dtype=bool))
    assert (1, 1) not in table_moves(grid, (0, 0))
    assert (1, 1) in table_moves(grid, (0, 0), corner_cutting=True)
    # squeezing between two diagonal obstacles is corner cutting too
    grid = GridMap(np.array([[0, 1], [1, 0]], dtype=bool))
    assert table_moves(grid, (0, 0)) == {}
    assert table_moves(grid, (0, 0), corner_cutting=True) == {(1, 1): SQRT2}


def test_open_cell_has_eight_moves_and_four_under_4_connectivity():
    grid = GridMap(np.zeros((3, 3), dtype=bool))
    eight = table_moves(grid, (1, 1))
    assert len(eight) == 8
    assert sorted(eight.values()) == [1.0] * 4 + [SQRT2] * 4
    four = table_moves(grid, (1, 1), connectivity=4)
    assert four == {(0, 1): 1.0, (1, 0): 1.0, (1, 2): 1.0, (2, 1): 1.0}


def test_blocked_cells_have_no_moves():
    blocked = np.zeros((3, 3), dtype=bool)
    blocked[1, 1] = True
    grid = GridMap(blocked)
    for rule in (dict(), dict(corner_cutting=True), dict(connectivity=4)):
        table = grid.neighbours(**rule)
        assert (table.cells[grid.index((1, 1))] == -1).all()
        # and no move leads into it
        assert grid.index((1, 1)) not in set(table.cells.ravel().tolist())


def test_move_numbering_and_move_between():
    for d, (dr, dc) in enumerate(MOVES):
        assert move_between((5, 5), (5 + dr, 5 + dc)) == d
        # the opposite move is d + 4
        assert move_between((5 + dr, 5 + dc), (5, 5)) == (d + 4) % 8
    assert move_between((0, 0), (0, 2)) == -1
    assert move_between((0, 0), (0, 0)) == -1


def test_bad_connectivity_is_refused():
    with pytest.raises(InvalidParameter, match="connectivity"):
        GridMap(np.zeros((2, 2), dtype=bool)).neighbours(connectivity=6)


# -- inflation ------------------------------------------------------------------------
def brute_force_inflate(blocked: np.ndarray, radius_cells: float) -> np.ndarray:
    """Blocked where some blocked cell's centre is within the radius (a disk per obstacle)."""
    h, w = blocked.shape
    out = blocked.copy()
    obstacles = np.argwhere(blocked)
    for r in range(h):
        for c in range(w):
            if any(math.hypot(r - orow, c - ocol) <= radius_cells + 1e-9 for orow, ocol in obstacles):
                out[r, c] = True
    return out


@settings(max_examples=60, deadline=None)
@given(
    arrays(bool, st.tuples(st.integers(1, 10), st.integers(1, 10)),
           elements=st.sampled_from([False] * 6 + [True])),
    st.sampled_from([0.0, 0.5, 1.0, 1.4, 1.5, 2.0, 2.3, 3.0]),
)
def test_inflation_in_cells_matches_a_disk_around_each_obstacle(blocked, radius):
    grown = GridMap(blocked).inflate(radius).blocked
    np.testing.assert_array_equal(grown, brute_force_inflate(blocked, radius))


@pytest.mark.parametrize("resolution, radius_m", [(0.05, 0.1), (0.05, 0.12), (0.5, 0.75), (2.0, 3.0)])
def test_inflation_in_metres_uses_the_resolution(resolution, radius_m):
    rng = np.random.default_rng(7)
    blocked = rng.random((15, 12)) < 0.08
    grid = GridMap(blocked, resolution=resolution)
    grown = grid.inflate(robot_radius_m=radius_m)
    np.testing.assert_array_equal(grown.blocked, brute_force_inflate(blocked, radius_m / resolution))
    np.testing.assert_array_equal(grown.blocked, grid.inflate(radius_m / resolution).blocked)
    assert grown.resolution == resolution
    assert grown.origin == grid.origin


def test_inflation_known_counts_and_no_change_on_empty_map():
    single = GridMap(np.pad([[1]], 3).astype(bool))
    assert int(single.inflate(1).blocked.sum()) == 5  # the cross
    assert int(single.inflate(SQRT2).blocked.sum()) == 9  # the 3x3 square
    assert int(single.inflate(2).blocked.sum()) == 13
    empty = GridMap(np.zeros((4, 4), dtype=bool))
    assert not empty.inflate(3).blocked.any()


def test_inflation_returns_a_new_map_and_leaves_the_original():
    blocked = np.pad([[1]], 2).astype(bool)
    grid = GridMap(blocked)
    grown = grid.inflate(1)
    assert grown is not grid
    assert int(grid.blocked.sum()) == 1


@pytest.mark.parametrize(
    "kwargs, match",
    [(dict(robot_radius=-1), "non-negative"), (dict(robot_radius_m=-0.5), "non-negative"),
     (dict(robot_radius=math.nan), "non-negative"), (dict(), "either"),
     (dict(robot_radius=1, robot_radius_m=1), "either")],
)
def test_inflation_refuses_bad_radius(kwargs, match):
    with pytest.raises(InvalidParameter, match=match):
        GridMap(np.zeros((3, 3), dtype=bool)).inflate(**kwargs)


# -- immutability and errors ----------------------------------------------------------
def test_blocked_array_is_a_read_only_copy():
    source = np.zeros((3, 3), dtype=bool)
    grid = GridMap(source)
    source[0, 0] = True  # the caller's array is copied, not shared
    assert not grid.blocked[0, 0]
    with pytest.raises(ValueError):
        grid.blocked[1, 1] = True
    with pytest.raises(AttributeError):
        grid.resolution = 2.0  # type: ignore[misc]


def test_neighbour_table_is_read_only():
    table = GridMap(np.zeros((3, 3), dtype=bool)).neighbours()
    with pytest.raises(ValueError):
        table.cells[0, 0] = 5
    with pytest.raises(ValueError):
        table.step_cost[0, 0] = 5.0


def test_integer_arrays_of_zeros_and_ones_are_accepted():
    grid = GridMap(np.array([[0, 1], [1, 0]], dtype=np.uint8))
    assert grid.blocked.dtype == bool
    assert grid.blocked.tolist() == [[False, True], [True, False]]


@pytest.mark.parametrize(
    "array, match",
    [(np.zeros(5), "2-D"), (np.zeros((2, 2, 2)), "2-D"), (np.zeros((0, 3)), "no cells"),
     (np.array([[0, 2], [1, 0]]), "0 \\(free\\) or 1"), (np.array([[0.5, 0]]), "0 \\(free\\) or 1")],
)
def test_bad_arrays_are_refused(array, match):
    with pytest.raises(InvalidMap, match=match):
        GridMap(array)


@pytest.mark.parametrize("resolution", [0, -0.05, math.inf, math.nan])
def test_bad_resolution_is_refused(resolution):
    with pytest.raises(InvalidParameter, match="resolution"):
        GridMap(np.zeros((2, 2), dtype=bool), resolution=resolution)


def test_endpoint_checks_name_the_case():
    blocked = np.zeros((4, 5), dtype=bool)
    blocked[1, 1] = True
    grid = GridMap(blocked)
    grid.check_endpoints((0, 0), (3, 4))
    with pytest.raises(OutsideMap, match="start"):
        grid.check_endpoints((4, 0), (3, 4))
    with pytest.raises(OutsideMap, match="goal"):
        grid.check_endpoints((0, 0), (0, -1))
    with pytest.raises(StartOccupied):
        grid.check_endpoints((1, 1), (3, 4))
    with pytest.raises(GoalOccupied):
        grid.check_endpoints((0, 0), (1, 1))


def test_index_cell_round_trip_and_corners():
    grid = GridMap(np.zeros((4, 7), dtype=bool))
    for i in range(grid.n_cells):
        assert grid.index(grid.cell(i)) == i
    assert grid.cell(8) == (1, 1)
    assert grid.corners == ((0, 0), (3, 6))
    assert grid.shape == (4, 7) and grid.height == 4 and grid.width == 7


def test_clearance_in_metres():
    blocked = np.zeros((5, 5), dtype=bool)
    blocked[0, 0] = True
    grid = GridMap(blocked, resolution=0.1)
    clearance = grid.clearance()
    assert clearance[0, 0] == 0
    assert clearance[0, 3] == pytest.approx(0.3)
    assert clearance[4, 4] == pytest.approx(0.1 * math.hypot(4, 4))
