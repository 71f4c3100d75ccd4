"""Lanes: spacing, placement at walls, the 4 variants' paths, coverage of a cell's strip."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from antpath.coverage.decomposition import boustrophedon
from antpath.coverage.evaluate import footprint_passes
from antpath.coverage.lanes import VARIANTS, entry_exit, lane_spacing, place_lanes, sweep_path
from antpath.coverage.space import configuration_space
from antpath.errors import InvalidParameter
from antpath.grid import GridMap


def test_spacing():
    assert lane_spacing(3, 6, 0.1) == 6  # swath of 7 rows, 10 % less, whole cells
    assert lane_spacing(6, 12, 0.1) == 11
    assert lane_spacing(3, 6, 0.0) == 7
    assert lane_spacing(0.5, 1, 0.1) == 1
    with pytest.raises(InvalidParameter):
        lane_spacing(3, 6, 1.0)


def test_lanes_on_the_walls_and_evenly_spread():
    room = np.zeros((12, 40), bool)
    room[1:11, 1:39] = True
    cell = boustrophedon(room).cells[0]
    cols = place_lanes(cell, room, 3.0, 6).columns
    assert cols[0] == 1 and cols[-1] == 38  # walls on both sides: lanes on the wall columns
    assert max(np.diff(cols)) <= 6


def test_shared_side_needs_a_lane_within_the_radius():
    reach = np.zeros((12, 40), bool)
    reach[1:11, 1:39] = True
    room = reach.copy()
    room[:, 20:] = False  # the room stops at column 19 but reachable cells go on
    cell = boustrophedon(room).cells[0]
    cols = place_lanes(cell, reach, 3.0, 6).columns
    assert cols[0] == 1  # the wall side
    # the shared side needs a lane within r only: every column within 3 of a lane
    assert all(min(abs(c - x) for x in cols) <= 3 for c in range(1, 20)) and cols[-1] >= 19 - 3
    assert max(np.diff(cols)) <= 6


def room_cells(seed: int):
    rng = np.random.default_rng(seed)
    blocked = np.zeros((30, 36), bool)
    for _ in range(4):
        r, c = rng.integers(4, 24), rng.integers(4, 30)
        blocked[r:r + rng.integers(1, 5), c:c + rng.integers(1, 5)] = True
    space = configuration_space(GridMap(blocked), robot_radius=2)
    return space, boustrophedon(space.reachable)


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 10_000))
def test_every_variant_path_stays_in_its_cell_and_joins_entry_to_exit(seed):
    space, d = room_cells(seed)
    for cell in d.cells:
        lanes = place_lanes(cell, space.reachable, space.radius, lane_spacing(2, 4), space.sweepable)
        for v in VARIANTS:
            pts, pieces = sweep_path(lanes, v)
            entry, exit_ = entry_exit(lanes, v)
            assert tuple(pts[0]) == entry and tuple(pts[-1]) == exit_
            step = np.abs(np.diff(pts, axis=0))
            assert (step.max(1) == 1).all()  # 8-connected, no repeated point
            assert (d.labels[pts[:, 0], pts[:, 1]] == cell.id).all()
            diag = np.flatnonzero(step.sum(1) == 2)  # diagonals: both orthogonal cells in the cell
            a, b = pts[diag], pts[diag + 1]
            assert (d.labels[a[:, 0], b[:, 1]] == cell.id).all() and (d.labels[b[:, 0], a[:, 1]] == cell.id).all()
            assert pieces[0][1] == 0 and pieces[-1][2] == len(pts) - 1


def test_open_room_sweep_covers_every_sweepable_cell():
    grid = GridMap(np.zeros((40, 50), bool), resolution=0.05)
    space = configuration_space(grid, robot_radius_m=0.15)
    d = boustrophedon(space.reachable)
    assert len(d.cells) == 1
    lanes = place_lanes(d.cells[0], space.reachable, space.radius, lane_spacing(3, 6), space.sweepable)
    for v in VARIANTS:
        pts, _ = sweep_path(lanes, v)
        covered = footprint_passes(pts, grid.shape, space.radius) > 0
        assert (covered | ~space.sweepable).all()
