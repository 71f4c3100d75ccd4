"""Exact planners against published optima (MovingAI) and against each other (Hypothesis).

The MovingAI scenario files print the optimal 8-connected, no-corner-cutting length of
every problem; Dijkstra must reproduce every one of them on the small maps below. A* is
checked on a sample of the same problems and against Dijkstra on random maps.
"""

from __future__ import annotations

import math
from collections import defaultdict

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from antpath.exact import astar, dijkstra, distances_to
from antpath.grid import GridMap
from antpath.io.movingai import load_movingai_map, read_scen, scen_map_path
from antpath.metrics import octile, path_length, validate_path

#: (folder under movingai/, scenario file) for the small maps checked scenario by scenario
SCENARIO_FILES = [
    ("dao", "arena.map.scen"),
    *[
        ("mapf", f"{name}-{kind}-1.scen")
        for name in ("empty-32-32", "random-32-32-10", "maze-32-32-2", "room-32-32-4")
        for kind in ("even", "random")
    ],
]
#: every A_STAR_EVERY-th scenario of each file is also solved by A*
A_STAR_EVERY = 7


def tolerance(scenario) -> dict:
    # files with 8 decimals are exact to print precision; the older HOG2 files print
    # 6 significant digits, so only a relative match is meaningful there
    if scenario.decimals >= 8:
        return dict(abs=1e-4, rel=0)
    return dict(rel=1e-5, abs=0)


def load_scenarios(benchmarks_dir, folder, scen_name):
    scen_path = benchmarks_dir / "movingai" / folder / scen_name
    if not scen_path.is_file():
        pytest.skip(f"{scen_path} not found")
    scenarios = read_scen(scen_path)
    assert scenarios, f"{scen_path} holds no scenarios"
    map_paths = {scen_map_path(scen_path, s) for s in scenarios}
    assert len(map_paths) == 1, f"{scen_path} names several maps: {map_paths}"
    grid = load_movingai_map(map_paths.pop())
    return grid, scenarios


@pytest.mark.parametrize("folder, scen_name", SCENARIO_FILES, ids=[s for _, s in SCENARIO_FILES])
def test_dijkstra_matches_every_published_optimum(benchmarks_dir, folder, scen_name):
    grid, scenarios = load_scenarios(benchmarks_dir, folder, scen_name)
    by_goal = defaultdict(list)
    for s in scenarios:
        assert (s.height, s.width) == grid.shape, "scenario and map disagree on the size"
        by_goal[s.goal].append(s)
    mismatches = []
    for goal, group in by_goal.items():
        # one Dijkstra per goal serves every scenario ending there
        dist = distances_to(grid, goal)
        for s in group:
            got = float(dist[s.start])
            if got != pytest.approx(s.optimal, **tolerance(s)):
                mismatches.append(f"{s.start}->{s.goal}: published {s.optimal}, got {got}")
    assert not mismatches, f"{len(mismatches)}/{len(scenarios)} differ: " + "; ".join(mismatches[:5])


@pytest.mark.parametrize("folder, scen_name", SCENARIO_FILES, ids=[s for _, s in SCENARIO_FILES])
def test_astar_and_dijkstra_paths_match_a_sample_of_optima(benchmarks_dir, folder, scen_name):
    grid, scenarios = load_scenarios(benchmarks_dir, folder, scen_name)
    for s in scenarios[::A_STAR_EVERY]:
        for planner in (astar, dijkstra):
            result = planner(grid, s.start, s.goal)
            assert result.found, f"{planner.__name__} found no path for {s}"
            assert result.length == pytest.approx(s.optimal, **tolerance(s)), s
            assert validate_path(grid, result.path, s.start, s.goal, claimed_length=result.length) is None


# -- random maps ----------------------------------------------------------------------
RULES = [
    dict(connectivity=8, corner_cutting=False),
    dict(connectivity=8, corner_cutting=True),
    dict(connectivity=4, corner_cutting=False),
]


@st.composite
def problems(draw):
    h = draw(st.integers(1, 25))
    w = draw(st.integers(1, 25))
    density = draw(st.floats(0.0, 0.6))
    seed = draw(st.integers(0, 2**32 - 1))
    blocked = np.random.default_rng(seed).random((h, w)) < density
    start = (draw(st.integers(0, h - 1)), draw(st.integers(0, w - 1)))
    goal = (draw(st.integers(0, h - 1)), draw(st.integers(0, w - 1)))
    blocked[start] = blocked[goal] = False
    return GridMap(blocked), start, goal, draw(st.sampled_from(RULES))


@settings(max_examples=300, deadline=None)
@given(problems())
def test_astar_length_equals_dijkstra_length_and_both_paths_are_valid(problem):
    grid, start, goal, rule = problem
    d = dijkstra(grid, start, goal, **rule)
    a = astar(grid, start, goal, **rule)
    assert a.found == d.found
    dist = distances_to(grid, goal, **rule)[start]
    if not d.found:
        assert math.isinf(d.length) and math.isinf(a.length) and math.isinf(dist)
        assert d.path == [] and a.path == []
        return
    assert a.length == pytest.approx(d.length, abs=1e-9)
    assert dist == pytest.approx(d.length, abs=1e-9)
    for result in (d, a):
        assert validate_path(grid, result.path, start, goal, claimed_length=result.length, **rule) is None
        assert result.length == path_length(result.path)


@settings(max_examples=100, deadline=None)
@given(problems())
def test_length_is_never_below_the_free_space_lower_bound(problem):
    grid, start, goal, rule = problem
    result = dijkstra(grid, start, goal, **rule)
    assume(result.found)
    dr, dc = abs(start[0] - goal[0]), abs(start[1] - goal[1])
    bound = dr + dc if rule["connectivity"] == 4 else octile(start, goal)
    assert result.length >= bound - 1e-9


def test_open_grid_length_is_the_octile_distance():
    grid = GridMap(np.zeros((20, 30), dtype=bool))
    for goal in [(19, 29), (0, 29), (19, 0), (7, 13)]:
        expected = abs(goal[1] - goal[0]) + min(goal) * math.sqrt(2)
        assert dijkstra(grid, (0, 0), goal).length == pytest.approx(expected)
        assert astar(grid, (0, 0), goal).length == pytest.approx(expected)
        # under 4-connectivity it is the Manhattan distance
        assert astar(grid, (0, 0), goal, connectivity=4).length == goal[0] + goal[1]


def test_wall_means_no_path_with_infinite_length():
    blocked = np.zeros((5, 5), dtype=bool)
    blocked[:, 2] = True
    grid = GridMap(blocked)
    for planner in (dijkstra, astar):
        result = planner(grid, (0, 0), (4, 4))
        assert not result.found and result.path == [] and math.isinf(result.length)
    assert np.isinf(distances_to(grid, (4, 4))[:, :2]).all()


def test_corner_cutting_only_helps_where_the_rule_bites():
    # two diagonal obstacles: the diagonal between them is a corner cut
    blocked = np.array([[0, 1], [1, 0]], dtype=bool)
    grid = GridMap(blocked)
    assert not dijkstra(grid, (0, 0), (1, 1)).found
    cut = astar(grid, (0, 0), (1, 1), corner_cutting=True)
    assert cut.found and cut.length == pytest.approx(math.sqrt(2))


def test_start_equal_to_goal_is_a_one_cell_path():
    grid = GridMap(np.zeros((3, 3), dtype=bool))
    for planner in (dijkstra, astar):
        result = planner(grid, (1, 1), (1, 1))
        assert result.found and result.path == [(1, 1)] and result.length == 0 and result.turns == 0
