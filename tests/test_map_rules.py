"""The map's and the metrics' rules, each against what it promises: exact lengths, named violations, cells."""

from __future__ import annotations

import math

import numpy as np
import pytest

import antpath
from antpath.grid import GridMap
from antpath.metrics import octile, path_length, validate_path

OPEN = GridMap(np.zeros((7, 9), dtype=bool))


@pytest.mark.parametrize("a, b", [((0, 0), (6, 8)), ((6, 8), (0, 0)), ((2, 7), (5, 1)), ((0, 3), (6, 4)),
                                  ((3, 3), (3, 3)), ((1, 0), (1, 8)), ((6, 2), (0, 5))])
def test_octile_is_the_exact_length_on_an_open_grid(a, b):
    assert octile(a, b) == pytest.approx(antpath.plan(OPEN, a, b, algorithm="dijkstra").length, abs=1e-12)


def test_path_length_counts_straight_and_diagonal_steps():
    assert path_length([(0, 0)]) == 0.0 and path_length([]) == 0.0
    assert path_length([(0, 0), (0, 1), (1, 2), (2, 2), (3, 1)]) == 2 + 2 * math.sqrt(2)
    with pytest.raises(antpath.InvalidParameter, match=r"cells \(0, 0\) and \(0, 2\) are not neighbours"):
        path_length([(0, 0), (0, 2)])
    with pytest.raises(antpath.InvalidParameter, match="not neighbours"):
        path_length([(0, 0), (0, 0)])


WALLED = GridMap(np.array([[0, 0, 0], [0, 1, 0], [0, 0, 0]], dtype=bool))


@pytest.mark.parametrize("path, kwargs, message", [
    ([], {}, "the path is empty"),
    ([(0, 1), (0, 2)], {}, "the path starts at (0, 1), not at the start (0, 0)"),
    ([(0, 0), (0, 1)], {}, "the path ends at (0, 1), not at the goal (0, 2)"),
    ([(0, 0), (-1, 1), (0, 2)], {}, "step 1: cell (-1, 1) is outside the map"),
    ([(0, 0), (0, 3), (0, 2)], {}, "step 1: cell (0, 3) is outside the map"),
    ([(0, 0), (1, 1), (0, 2)], {}, "step 1: cell (1, 1) is blocked"),
    ([(0, 0), (2, 0), (1, 0), (0, 1), (0, 2)], {}, "step 1: jump from (0, 0) to (2, 0)"),
    ([(0, 0), (1, 0), (0, 1), (0, 2)], {}, "step 2: the diagonal from (1, 0) to (0, 1) cuts a blocked corner"),
    ([(0, 0), (1, 0), (0, 1), (0, 2)], {"corner_cutting": True}, None),
    ([(0, 0), (1, 0), (0, 1), (0, 2)], {"corner_cutting": True, "connectivity": 4},
     "step 2: diagonal move from (1, 0) to (0, 1) under 4-connectivity"),
    ([(0, 0), (0, 1), (0, 2)], {"claimed_length": 2.0}, None),
    ([(0, 0), (0, 1), (0, 2)], {"claimed_length": 2.5}, "claimed length 2.5 but the path measures 2.0"),
    ([(0, 0), (0, 1), (0, 2)], {"claimed_length": 2.0 + 1e-12}, None),  # within rounding
    ([(0, 0), (0, 1), (0, 2)], {"claimed_length": 2.0 + 1.5e-9}, None),  # tolerance 1e-9 x the length
    ([(0, 0), (1, 0), (2, 0)], {}, "the path ends at (2, 0), not at the goal (0, 2)"),
])
def test_validate_path_names_the_first_violation(path, kwargs, message):
    assert validate_path(WALLED, path, (0, 0), (0, 2), **kwargs) == message


def test_a_diagonal_past_a_corner_on_the_other_side_is_refused_too():
    # (1, 2) -> (2, 1) passes (1, 1) blocked and (2, 2) free: still a cut corner
    assert validate_path(WALLED, [(1, 2), (2, 1)], (1, 2), (2, 1)) == \
        "step 1: the diagonal from (1, 2) to (2, 1) cuts a blocked corner"
    open3 = GridMap(np.zeros((3, 3), dtype=bool))
    assert validate_path(open3, [(0, 0), (1, 1), (2, 2)], (0, 0), (2, 2)) is None


def test_cells_inside_and_outside_the_map():
    g = GridMap(np.array([[0, 1, 0], [0, 0, 0]], dtype=bool))
    assert [g.contains(c) for c in ((0, 0), (1, 2), (2, 0), (0, 3), (-1, 0), (0, -1))] == [True, True] + [False] * 4
    assert [g.is_free(c) for c in ((0, 0), (0, 1), (1, 2), (2, 0), (0, 3), (-1, 1))] == [True, False, True] + [False] * 3
    assert g.index((1, 2)) == 5 and g.cell(5) == (1, 2) and g.corners == ((0, 0), (1, 2))


@pytest.mark.parametrize("start, goal, error, message", [
    ((2, 0), (0, 0), antpath.OutsideMap, "start 2,0 is outside the 2x3 map (rows 0-1, cols 0-2)"),
    ((0, 0), (0, 3), antpath.OutsideMap, "goal 0,3 is outside the 2x3 map (rows 0-1, cols 0-2)"),
    ((0, 1), (0, 0), antpath.StartOccupied, "start 0,1 is inside an obstacle"),
    ((0, 0), (0, 1), antpath.GoalOccupied, "goal 0,1 is inside an obstacle"),
])
def test_endpoints_outside_or_blocked_are_named(start, goal, error, message):
    g = GridMap(np.array([[0, 1, 0], [0, 0, 0]], dtype=bool))
    with pytest.raises(error) as err:
        g.check_endpoints(start, goal)
    assert str(err.value).startswith(message)
    g.check_endpoints((0, 0), (1, 2))  # both free: no error


def test_path_length_refuses_a_knight_move():
    with pytest.raises(antpath.InvalidParameter, match="not neighbours"):
        path_length([(0, 0), (1, 2)])


@pytest.mark.parametrize("blocked, message", [
    (np.zeros((0, 3)), "the map has no cells"),
    (np.array([[0, 2]]), "map cells must be 0 (free) or 1 (blocked)"),
    (np.array([["a", "b"]]), "map cells must be 0 (free) or 1 (blocked), got <U1 values"),
    ([[0, 1], [0]], "a grid map needs a 2-D array of 0/1 cells"),
])
def test_a_bad_array_is_refused_with_its_reason(blocked, message):
    with pytest.raises(antpath.InvalidMap) as err:
        GridMap(blocked)
    assert str(err.value).startswith(message)


def test_grid_fields_are_normalised_and_the_caller_array_is_copied():
    cells = np.zeros((2, 3), dtype=bool)
    g = GridMap(cells, origin=(1, 2.5))
    cells[0, 0] = True  # the caller's array stays writable and the map does not change
    assert not g.blocked[0, 0] and not g.blocked.flags.writeable
    assert g.origin == (1.0, 2.5) and all(type(v) is float for v in g.origin)
    assert g.resolution == 1.0 and g.resolution_declared is False
    declared = GridMap(cells, resolution=np.float32(0.25), name="m")
    assert declared.resolution == 0.25 and type(declared.resolution) is float and declared.resolution_declared
    for bad in (True, "0.5"):
        with pytest.raises(antpath.InvalidParameter, match=f"resolution must be a number, got {bad!r}"):
            GridMap(cells, resolution=bad)
    with pytest.raises(antpath.InvalidParameter, match="robot radius must be a number, got 'x'"):
        g.inflate("x")
    for both in ((1, 1), (None, None)):
        with pytest.raises(antpath.InvalidParameter) as err:
            g.inflate(both[0], robot_radius_m=both[1])
        assert str(err.value) == ("give the robot radius either in cells (robot_radius) or in metres (robot_radius_m), "
                                  "not both")


def test_inflated_and_cached_maps_keep_their_name_and_stay_read_only():
    g = GridMap(np.pad([[1]], 2).astype(bool), name="pad", resolution=0.5)
    grown = g.inflate(1)
    assert grown.name == "pad" and grown.resolution == 0.5 and grown is g.inflate(1)
    clearance = g.clearance()
    assert not clearance.flags.writeable and clearance is g.clearance()
    assert clearance[2, 2] == 0.0 and clearance[0, 2] == pytest.approx(1.0)  # 2 cells x 0.5 m
    table = g.neighbours()
    assert table.cells.dtype == np.int32 and table.cells.shape == (25, 8) and table.step_cost.shape == (25, 8)
    assert table is g.neighbours() and table is not g.neighbours(4)


def test_the_unknown_mask_is_a_read_only_bool_copy_of_the_map_shape():
    mask = np.array([[0, 1, 1], [0, 0, 2]])
    g = GridMap(np.zeros((2, 3), dtype=bool), unknown=mask)
    mask[0, 0] = 1
    assert g.unknown.dtype == bool and g.unknown.tolist() == [[False, True, True], [False, False, True]]
    assert not g.unknown.flags.writeable
    assert GridMap(np.zeros((2, 3), dtype=bool)).unknown is None
    with pytest.raises(antpath.InvalidMap) as err:
        GridMap(np.zeros((2, 3), dtype=bool), unknown=np.zeros((3, 2), dtype=bool))
    assert str(err.value) == "the unknown mask is (3, 2), the map (2, 3)"
    copy = GridMap(g.blocked, resolution_declared=True)
    assert copy.resolution_declared is True and copy.resolution == 1.0


@pytest.mark.parametrize("value, blocked", [
    ([[0, 2], [0, 0]], [[False, True], [False, False]]),
    (np.array([[0.0, 0.5], [1.0, 0.0]]), [[False, True], [True, False]]),
    (np.array([[True, False]]), [[True, False]]),
    ([[1, 1]], [[True, True]]),
])
def test_as_grid_reads_nonzero_as_obstacle(value, blocked):
    from antpath.grid import as_grid

    assert as_grid(value).blocked.tolist() == blocked
    g = GridMap(np.zeros((1, 1), dtype=bool))
    assert as_grid(g) is g


@pytest.mark.parametrize("value, error, message", [
    ("map.txt", antpath.InvalidParameter, "expected a GridMap or a 2-D array, got the path 'map.txt'; read a file"),
    ([[0, 1], [0]], antpath.InvalidMap, "a grid map needs a 2-D array of cells (True / nonzero = obstacle): "),
    ([["a", "b"]], antpath.InvalidMap, "a grid map needs a 2-D array of numbers or booleans (True / nonzero = obstacle), "
                                        "got <U1 values"),
    ([[0.0, float("nan")]], antpath.InvalidMap, "a grid map array holds NaN; mark each cell 0 (free) or nonzero"),
])
def test_as_grid_refuses_what_is_not_a_map(value, error, message):
    from antpath.grid import as_grid

    with pytest.raises(error) as err:
        as_grid(value)
    assert str(err.value).startswith(message)


def test_inflating_by_metres_needs_a_declared_resolution():
    g = GridMap(np.pad([[1]], 3).astype(bool), name="pad")
    with pytest.raises(antpath.InvalidParameter) as err:
        g.inflate(robot_radius_m=0.3)
    assert str(err.value) == (
        "a robot radius in metres needs the map's resolution, and pad declares none (only ROS map YAMLs do); "
        "pass --resolution M (resolution=M in load_map) or give the radius in cells with --robot-radius (robot_radius=)")
    with pytest.raises(antpath.InvalidParameter, match="and this map declares none"):
        GridMap(g.blocked).inflate(robot_radius_m=0.3)
    metric = GridMap(g.blocked, resolution=0.1)
    assert metric.inflate(robot_radius_m=0.15).blocked.tolist() == metric.inflate(1.5).blocked.tolist()
    for bad in (-1.0, float("nan"), float("inf")):
        with pytest.raises(antpath.InvalidParameter, match="robot radius must be a non-negative number"):
            g.inflate(bad)


def test_a_radius_under_one_cell_warns_that_it_grows_nothing():
    g = GridMap(np.pad([[1]], 2).astype(bool))
    from antpath.errors import AntpathWarning

    with pytest.warns(AntpathWarning, match="a robot radius of 0.5 cells"):
        assert g.inflate(0.5).blocked.sum() == 1
    empty = GridMap(np.zeros((3, 3), dtype=bool))
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert empty.inflate(0.5).blocked.sum() == 0  # nothing to grow: no warning
        assert g.inflate(0).blocked.sum() == 1 and g.inflate(1).blocked.sum() == 5


def test_a_one_cell_claim_is_held_to_1e9():
    path = [(0, 0), (0, 1)]
    assert validate_path(OPEN, path, (0, 0), (0, 1), claimed_length=1.0 + 0.5e-9) is None
    assert validate_path(OPEN, path, (0, 0), (0, 1), claimed_length=1.0 + 1.5e-9).startswith("claimed length")


def test_inflated_copies_keep_the_declared_flag_and_the_unknown_mask():
    unknown = np.zeros((5, 5), dtype=bool)
    unknown[0] = True
    g = GridMap(np.pad([[1]], 2).astype(bool), unknown=unknown)
    assert unknown.flags.writeable  # the caller's mask is copied, not frozen
    grown = g.inflate(1)
    assert grown.resolution_declared is False and np.array_equal(grown.unknown, unknown)
    assert GridMap(g.blocked, resolution=0.1).inflate(1).resolution_declared is True


def test_the_under_one_cell_warning_says_why():
    from antpath.errors import AntpathWarning

    with pytest.warns(AntpathWarning) as caught:
        GridMap(np.pad([[1]], 2).astype(bool)).inflate(0.9)
    assert str(caught[0].message) == ("a robot radius of 0.9 cells (under one cell) grows no obstacle: cells are "
                                      "blocked whole; give at least 1 cell (or a finer --resolution)")


def test_numbers_too_large_for_a_float_are_refused_by_name():
    cells = np.zeros((2, 2), dtype=bool)
    with pytest.raises(antpath.InvalidParameter, match="resolution must be a number, got 1000"):
        GridMap(cells, resolution=10**400)
    # a metric radius that overflows once divided by a tiny resolution
    with pytest.raises(antpath.InvalidParameter, match="robot radius must be a non-negative number, got inf"):
        GridMap(np.pad([[1]], 1).astype(bool), resolution=1e-300).inflate(robot_radius_m=1e300)
