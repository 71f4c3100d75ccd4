"""The bundled maps: exact corner-to-corner optima and a trap that stops a greedy walk."""

from __future__ import annotations

import math

import numpy as np
import pytest

from antpath.exact import dijkstra, distances_to
from antpath.io import bundled_names, bundled_path, load_map

SQRT2 = math.sqrt(2.0)

#: name -> (shape, straight moves, diagonal moves) of the optimal corner-to-corner path
EXPECTED = {
    "demo20": ((20, 20), 16, 11),
    "demo30": ((30, 30), 16, 21),
}


def greedy_walk(grid, start, goal):
    """Step to the free unvisited neighbour nearest (Euclidean) to the goal; never backtrack.

    Uses the planners' move rule (8-connected, no corner cutting). Returns the visited
    cells and whether the goal was reached; the walk stops when it has nowhere new to go.
    """
    table = grid.neighbours()
    current, target = grid.index(start), grid.index(goal)
    visited = [current]
    seen = {current}
    while current != target:
        options = [int(j) for j in table.cells[current] if j >= 0 and int(j) not in seen]
        if not options:
            return [grid.cell(i) for i in visited], False
        # ties go to the lowest move number, so the walk is deterministic
        current = min(options, key=lambda j: math.dist(grid.cell(j), goal))
        seen.add(current)
        visited.append(current)
    return [grid.cell(i) for i in visited], True


def test_bundled_names_lists_both_demos():
    assert bundled_names() == ["demo20", "demo30"]
    for name in bundled_names():
        assert bundled_path(name).is_file()
        assert bundled_path(name).name == f"{name}.txt"


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_shape_name_and_blocked_share(name):
    grid = load_map(name)
    shape, _, _ = EXPECTED[name]
    assert grid.shape == shape
    assert grid.name == name
    # a believable room: neither empty nor a maze
    assert 0.20 <= grid.blocked.mean() <= 0.30


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_corner_to_corner_optimum_is_exact(name):
    grid = load_map(name)
    _, straight, diagonal = EXPECTED[name]
    start, goal = grid.corners
    assert start == (0, 0) and goal == (grid.height - 1, grid.width - 1)
    assert grid.is_free(start) and grid.is_free(goal)
    result = dijkstra(grid, start, goal)
    assert result.found
    assert abs(result.length - (straight + diagonal * SQRT2)) < 1e-9
    steps = list(zip(result.path, result.path[1:]))
    assert sum(a[0] != b[0] and a[1] != b[1] for a, b in steps) == diagonal
    assert len(steps) == straight + diagonal


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_free_space_is_mostly_one_room_system(name):
    grid = load_map(name)
    reach = np.isfinite(distances_to(grid, grid.corners[1]))
    free = ~grid.blocked
    # the goal is reachable from nearly every free cell (the niche trap is reachable too)
    assert reach[free].mean() > 0.95


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_greedy_walk_dead_ends_in_the_bay(name):
    grid = load_map(name)
    start, goal = grid.corners
    walk, reached = greedy_walk(grid, start, goal)
    assert not reached, f"greedy walk reached the goal of {name}: the trap does not work"
    stuck = walk[-1]
    # it is stuck for real: every free neighbour is already visited ...
    table = grid.neighbours()
    options = [grid.cell(int(j)) for j in table.cells[grid.index(stuck)] if j >= 0]
    assert options and set(options) <= set(walk)
    # ... yet the goal is reachable from there: a trap, not a sealed room
    assert dijkstra(grid, stuck, goal).found
    # the dead end lies inside a pocket walled on three sides (a U opening north)
    r, c = stuck
    assert grid.blocked[r + 1, c] and grid.blocked[r, c - 1] and grid.blocked[r, c + 1]


def test_greedy_walk_reaches_goal_on_an_empty_room():
    # the twin check: the walker itself is not broken
    from antpath.grid import GridMap

    grid = GridMap(np.zeros((10, 10), dtype=bool))
    walk, reached = greedy_walk(grid, (0, 0), (9, 9))
    assert reached and len(walk) == 10
