"""The redesigned coverage stages one by one: wall passes, lanes, mop-up spots, the driven-time objective."""

from __future__ import annotations

import math

import numpy as np
import pytest

from antpath.coverage import walls
from antpath.coverage.assemble import bad_steps
from antpath.coverage.evaluate import footprint_passes, rotations
from antpath.coverage.lanes import lane_spacing
from antpath.coverage.mopup import spots
from antpath.coverage.pipeline import solve
from antpath.coverage.planner import cover
from antpath.coverage.rooms import segment_rooms
from antpath.coverage.space import configuration_space
from antpath.coverage.sweeps import room_tasks
from antpath.coverage.validate import validate_cover_path
from antpath.coverage.walls import pull_straight, wall_passes
from antpath.grid import GridMap


def office() -> GridMap:
    """A 4 x 3 m room (0.05 m cells) with a 1 x 0.6 m table and a pillar."""
    blocked = np.zeros((60, 80), bool)
    blocked[0, :] = blocked[-1, :] = blocked[:, 0] = blocked[:, -1] = True
    blocked[20:32, 30:50] = True
    blocked[45:48, 10:13] = True
    return GridMap(blocked, resolution=0.05, name="office")


def _tasks(grid, radius_m=0.15, **kw):
    space = configuration_space(grid, (5, 5), robot_radius_m=radius_m)
    labels = segment_rooms(space, "none")
    spacing = lane_spacing(space.tool_width)
    return space, room_tasks(space, labels, (0, 90), spacing, **kw), spacing


def test_wall_passes_sweep_the_strip_beside_every_wall_and_piece_of_furniture():
    space, rooms, _ = _tasks(office())
    strip = space.sweepable & ~space.reachable  # what only the boundary reaches
    walls = [t.drives[0].points for t in rooms[0].tasks if t.kind == "edge"]
    assert len(walls) == 3  # the room's walls, the table, the pillar
    swept = np.zeros(space.shape, bool)
    for pts in walls:
        swept |= footprint_passes(pts, space.shape, space.radius) > 0
    assert strip.any() and not (strip & ~swept).any()


def test_wall_passes_are_legal_closed_drives_on_the_reachable_set():
    space, rooms, _ = _tasks(office())
    for task in rooms[0].tasks:
        if task.kind != "edge":
            continue
        assert len(task.drives) == 8  # closed loops: 4 starts, either way round
        for d in task.drives:
            assert space.reachable[d.points[:, 0], d.points[:, 1]].all()
            assert len(bad_steps(d.points, space.reachable)) == 0
            assert d.entry == d.exit


def test_a_wall_beside_another_room_is_no_wall():
    room = np.zeros((12, 10), bool)
    room[1:11, 1:6] = True
    reach = room.copy()
    reach[1:11, 6:9] = True  # the next room continues on the right: no wall there
    (run,) = wall_passes(room, reach)
    assert not run.closed
    assert not (run.points[:, 1] == 5).all() and (run.points[:, 1] <= 5).all()
    assert len(run.variants()) == 2 and (run.variants()[1] == run.points[::-1]).all()


@pytest.mark.parametrize("loss", [0.0, 2.0])
def test_pulling_a_staircase_straight_turns_less_stays_legal_and_loses_little(loss, monkeypatch):
    monkeypatch.setattr(walls, "LOSS_PER_RAD", loss)
    # a diagonal wall: its boundary is a staircase, a right angle at every cell
    rows, cols = np.mgrid[:40, :40]
    blocked = cols > rows + 10  # a wall at 45 degrees, the room below it
    space = configuration_space(GridMap(blocked, resolution=0.05), (30, 5), robot_radius_m=0.15)
    strip = space.sweepable & ~space.reachable
    (trace,) = wall_passes(space.reachable, space.reachable)
    pulled = pull_straight(trace.points, space.reachable, strip, space.radius)
    assert len(bad_steps(pulled, space.reachable)) == 0 and space.reachable[pulled[:, 0], pulled[:, 1]].all()
    assert (pulled[0] == trace.points[0]).all() and (pulled[-1] == trace.points[-1]).all()
    before, after = rotations(trace.points)[1], rotations(pulled)[1]
    lost = (strip & (footprint_passes(trace.points, strip.shape, space.radius) > 0)
            & (footprint_passes(pulled, strip.shape, space.radius) == 0)).sum()
    assert lost <= loss * (before - after)
    if loss:  # allowed to give up a few cells at depth exactly r, the staircase goes
        assert after < 0.5 * before


def test_lanes_are_straight_a_tool_width_apart_and_stop_where_the_walls_took_over():
    space, rooms, spacing = _tasks(office())
    assert spacing == 6  # 0.3 m tool at 0.05 m, no overlap
    cells = [t for t in rooms[0].tasks if t.kind == "lane"]
    assert cells
    top = space.reachable.any(axis=1).argmax()
    for task in cells:
        d = task.drives[0]
        lanes = [d.points[a:b + 1] for k, a, b in d.pieces if k == "lane"]
        axis = 1 if rooms[0].angle == 90 else 0
        fixed = [int(np.unique(lane[:, axis])[0]) for lane in lanes if len(np.unique(lane[:, axis])) == 1]
        assert len(fixed) == len(lanes)  # every lane is one column (or row)
        gaps = np.diff(sorted(fixed))
        assert (gaps <= spacing).all()
        for lane in lanes:  # trimmed: no lane reaches the boundary row the wall pass drives
            assert space.reachable[lane[:, 0], lane[:, 1]].all()
            if axis == 1:
                assert lane[:, 0].min() > top


def test_lane_spacing_from_the_overlap_in_metres():
    r = cover(office(), (5, 5), robot_radius_m=0.15, lane_overlap_m=0.05, order="nn2opt", yardstick=False)
    assert r.parameters["lane_spacing_cells"] == 5 and r.parameters["lane_spacing_m"] == pytest.approx(0.25)
    assert r.coverage >= 0.99
    with pytest.raises(Exception, match="lane"):
        cover(office(), (5, 5), robot_radius_m=0.15, lane_overlap_m=0.35)


def test_mop_up_spots_reach_their_cells_and_skip_single_cells():
    left = np.zeros((9, 9), bool)
    left[0, 0:3] = True  # three cells one spot reaches
    left[8, 8] = True  # one cell alone
    reach = np.zeros((9, 9), bool)
    reach[2:7, 2:7] = True
    found = spots(left, reach, 3.0, min_cells=2)
    assert found == [((2, 2), 3)]
    assert spots(left, reach, 3.0, min_cells=1)[-1] == ((6, 6), 1)


def test_walls_first_leaves_less_to_the_lanes_than_lanes_alone():
    _, walls, _ = _tasks(office())
    _, alone, _ = _tasks(office(), edges=False)
    lanes = lambda rooms: sum(r.n_lanes for r in rooms)  # noqa: E731
    assert not any(t.kind == "edge" for t in alone[0].tasks)
    assert lanes(walls) <= lanes(alone)


@pytest.mark.parametrize("smooth", [False, True])
def test_the_objective_is_the_driven_time(smooth, check_cover):
    r = check_cover(cover(office(), (5, 5), robot_radius_m=0.15, order="aco", seed=2, smooth=smooth))
    assert r.order_cost == pytest.approx(r.execution_s)
    assert r.yardstick_cost is not None and r.order_gap == pytest.approx(r.order_cost / r.yardstick_cost - 1)
    # the model (the instance's tour cost, the same seed's tour) prices every drive, transit and
    # junction turn of the 8-connected path but not the transits' own turns: a little below what
    # that path drives; the smoothed path drives less than either
    (inst,) = r.instances
    model = solve(inst, "aco", seed=r.seed).cost
    if smooth:
        assert r.execution_s < model
    else:
        assert 0.9 * r.execution_s <= model <= r.execution_s + 1e-6


def test_smoothing_keeps_every_covered_cell_and_the_robot_in_free_space(check_cover):
    grid = office()
    steps = check_cover(cover(grid, (5, 5), robot_radius_m=0.15, order="nn2opt", yardstick=False, smooth=False))
    lines = check_cover(cover(grid, (5, 5), robot_radius_m=0.15, order="nn2opt", yardstick=False))
    assert not (steps.covered & steps.sweepable & ~lines.covered).any()  # no covered cell lost
    assert lines.rotations_30 < steps.rotations_30 and lines.execution_s < steps.execution_s
    assert len(lines.path) < len(steps.path)
    jumps = np.abs(np.diff(lines.path, axis=0)).max(1) > 1
    assert jumps.any()  # any-angle segments, each checked against the obstacles by check_cover
    assert [s.kind for s in lines.segments] == [s.kind for s in steps.segments]


def test_the_validator_refuses_a_segment_through_an_obstacle():
    blocked = np.zeros((10, 10), bool)
    blocked[4:6, 4:6] = True
    reach = np.ones((10, 10), bool)
    path = np.array([[1, 1], [8, 8], [1, 1]])
    assert validate_cover_path(path, reach, (1, 1), blocked=blocked, radius=0.5)
    around = np.array([[1, 1], [1, 8], [8, 8], [1, 1]])
    problems = validate_cover_path(around, reach, (1, 1), blocked=blocked, radius=0.5)
    assert len(problems) == 1 and "(8, 8) -> (1, 1)" in problems[0]
    assert validate_cover_path(np.array([[1, 1], [1, 8], [1, 1]]), reach, (1, 1), blocked=blocked, radius=0.5) == []


def test_stage_seconds_name_the_new_stages():
    r = cover(office(), (5, 5), robot_radius_m=0.15, order="nn2opt", yardstick=False)
    for stage in ("walls", "lanes", "mopup", "cost_matrix", "ordering", "assembly"):
        assert stage in r.stage_seconds and r.stage_seconds[stage] >= 0
    assert r.counts["wall_passes"] == 3 and r.counts["cells"] >= 1
    assert math.isfinite(r.seconds)


def test_transit_distances_are_the_same_on_one_thread_and_on_every_thread():
    import numba

    from antpath.coverage.transit import MaskGraph

    rng = np.random.default_rng(5)
    g = MaskGraph(rng.random((60, 80)) > 0.2)
    src, dst = g.cells[rng.choice(g.n_nodes, 20, replace=False)], g.cells[rng.choice(g.n_nodes, 30, replace=False)]
    threads = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        one = g.distances(src, dst)
    finally:
        numba.set_num_threads(threads)
    every = g.distances(src, dst)
    assert np.array_equal(np.where(np.isinf(one), -1, one), np.where(np.isinf(every), -1, every))
    assert np.isfinite(one).any()


def test_a_pool_forked_after_a_threaded_search_still_runs_it():
    # GNU OpenMP kills a forked child at its first parallel region; antpath picks a fork-safe layer
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    from antpath.coverage.transit import MaskGraph

    g = MaskGraph(np.ones((20, 20), bool))
    here = float(g.distances(g.cells[:10], g.cells[:5]).sum())
    # an executor, not a Pool: a killed worker raises BrokenProcessPool instead of hanging
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("fork")) as pool:
        there = list(pool.map(_distances_in_a_worker, range(2), timeout=120))
    assert there == [here, here]


def _distances_in_a_worker(_):
    from antpath.coverage.transit import MaskGraph

    g = MaskGraph(np.ones((20, 20), bool))
    return float(g.distances(g.cells[:10], g.cells[:5]).sum())
