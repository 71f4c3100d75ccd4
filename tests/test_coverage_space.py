"""Configuration space: admissible, reachable, sweepable, keepout, default start, typed errors."""

from __future__ import annotations

import numpy as np
import pytest

from antpath.coverage.space import configuration_space, load_keepout
from antpath.errors import (
    AntpathError,
    InvalidParameter,
    KeepoutMismatch,
    NothingAdmissible,
    OutsideMap,
    StartNotReachable,
)
from antpath.grid import GridMap
from antpath.io.ros import save_ros


def test_open_room_by_hand():
    # 7x9 free: the outside is blocked, so with r = 1 the outer ring is not admissible
    space = configuration_space(GridMap(np.zeros((7, 9), bool)), (3, 4), robot_radius=1)
    assert space.admissible.sum() == 5 * 7
    assert space.reachable.sum() == 5 * 7
    # sweepable: free cells within 1 of a reachable centre = all but the 4 corners
    assert space.sweepable.sum() == 7 * 9 - 4
    assert not space.start_is_default


def test_radius_exactly_at_clearance_is_not_admissible():
    blocked = np.zeros((5, 5), bool)
    blocked[2, 0] = True
    space = configuration_space(GridMap(blocked), (2, 3), robot_radius=1.0)
    # (2, 2) is 2 from the blocked cell, 3 from the outside east: admissible; (2, 1) is 1 away: not
    assert space.admissible[2, 2] and not space.admissible[2, 1]


def test_metres_and_cells_agree():
    grid = GridMap(np.zeros((20, 20), bool), resolution=0.05)
    a = configuration_space(grid, robot_radius_m=0.15)
    b = configuration_space(grid, robot_radius=3)
    assert a.radius == 3.0 and (a.admissible == b.admissible).all()
    assert configuration_space(grid).radius == 3.0  # default 0.15 m


def test_reachable_never_cuts_a_corner():
    # two free blocks touching only diagonally: not reachable from one another
    blocked = np.ones((6, 6), bool)
    blocked[1:3, 1:3] = False
    blocked[3:5, 3:5] = False
    space = configuration_space(GridMap(blocked), (1, 1), robot_radius=0)
    assert space.reachable[1:3, 1:3].all() and not space.reachable[3:5, 3:5].any()


def test_default_start_is_reachable_in_the_largest_component():
    blocked = np.zeros((10, 20), bool)
    blocked[:, 5] = True  # a small left part, a large right part
    space = configuration_space(GridMap(blocked), robot_radius=1)
    assert space.start_is_default
    assert space.start[1] > 5 and space.reachable[space.start]


def test_start_too_close_names_the_nearest_reachable_cell():
    with pytest.raises(StartNotReachable, match=r"nearest reachable cell is 1,1") as info:
        configuration_space(GridMap(np.zeros((7, 7), bool)), (0, 0), robot_radius=1)
    assert isinstance(info.value, AntpathError) and isinstance(info.value, ValueError)


def test_start_outside_the_map():
    with pytest.raises(OutsideMap):
        configuration_space(GridMap(np.zeros((4, 4), bool)), (9, 0), robot_radius=0)


def test_radius_too_large_says_what_fits():
    grid = GridMap(np.zeros((7, 7), bool), resolution=0.05)
    with pytest.raises(NothingAdmissible, match=r"use a radius below 0.2 m \(4 cells\)"):
        configuration_space(grid, robot_radius_m=0.5)


def test_bad_radius_and_start_syntax():
    grid = GridMap(np.zeros((4, 4), bool))
    with pytest.raises(InvalidParameter):
        configuration_space(grid, robot_radius=-1)
    with pytest.raises(InvalidParameter):
        configuration_space(grid, robot_radius=1, robot_radius_m=1)
    with pytest.raises(InvalidParameter):
        configuration_space(grid, (1.5, 1), robot_radius=0)


def test_keepout_is_blocked_for_centre_and_footprint():
    keep = np.zeros((9, 15), bool)
    keep[:, 7] = True  # a no-go line splits the room
    space = configuration_space(GridMap(np.zeros((9, 15), bool)), (4, 2), robot_radius=1, keepout=keep)
    assert not space.sweepable[:, 7].any() and not space.free[:, 7].any()
    assert not space.reachable[:, 8:].any()  # the far side is not reachable any more
    assert not space.admissible[:, 6].any()  # within r of the forbidden cells


def test_keepout_of_another_shape():
    with pytest.raises(KeepoutMismatch, match="4x5 but the map is 4x4"):
        configuration_space(GridMap(np.zeros((4, 4), bool)), robot_radius=0, keepout=np.zeros((4, 5), bool))


def test_load_keepout_from_a_nav2_yaml(tmp_path):
    mask = np.zeros((6, 8), bool)
    mask[2:4, 3:5] = True
    save_ros(GridMap(mask, resolution=0.05), tmp_path / "keepout.yaml")
    got = load_keepout(tmp_path / "keepout.yaml", like=GridMap(np.zeros((6, 8), bool), resolution=0.05))
    assert (got == mask).all()
    with pytest.raises(KeepoutMismatch):
        load_keepout(tmp_path / "keepout.yaml", like=GridMap(np.zeros((6, 9), bool)))


def test_real_depot_keepout(benchmarks_dir):
    from antpath.io import load_map

    folder = benchmarks_dir / "floorplans" / "nav2"
    if not (folder / "depot_keepout.yaml").exists():
        pytest.skip("nav2 depot keepout mask not in ../shared/benchmarks/floorplans")
    grid = load_map(folder / "depot.yaml")
    mask = load_keepout(folder / "depot_keepout.yaml", like=grid)
    assert mask.shape == grid.shape and mask.sum() > grid.blocked.sum()
