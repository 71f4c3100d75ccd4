"""Cross-planner properties on small random maps (hypothesis).

``tests/test_aco_properties.py`` holds each colony preset alone (valid walk, never below
the optimum, same seed same result on demo20). Here every planner of
:func:`antpath.planner.algorithm_names` runs on the *same* map and endpoints and the
results are held against each other and against an independent oracle, a plain Dijkstra
written below on the move rule itself (not on the neighbour table the planners share):

- every returned path is valid under the map's move rule and measures its claimed length;
- the exact planners find a path exactly when the oracle does, of the oracle's length;
  a colony's path exists only when the oracle finds one, and is never shorter;
- the same seed gives the same result for every planner;
- inflating obstacles (radius 0, 0.5, 1, 1.5, 2 cells) only removes free cells and never
  makes the exact path shorter; relaxing the move rule (4 -> 8 neighbours -> corner
  cutting) never makes it longer.
"""

from __future__ import annotations

import heapq
import math

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import antpath
from antpath.grid import GridMap
from antpath.metrics import validate_path
from antpath.planner import algorithm_names, colony_presets

SQRT2 = math.sqrt(2.0)
COLONY = set(colony_presets())
SMALL_COLONY = dict(ants=8, iterations=5)
EXACT = ("dijkstra", "astar")
TOLERANCE = 1e-9


def oracle_length(blocked: np.ndarray, start, goal, connectivity: int, corner_cutting: bool) -> float:
    """Shortest path length by a textbook Dijkstra on the move rule; inf when unreachable."""
    h, w = blocked.shape

    def free(r: int, c: int) -> bool:
        return 0 <= r < h and 0 <= c < w and not blocked[r, c]

    best = {start: 0.0}
    queue = [(0.0, start)]
    while queue:
        d, (r, c) = heapq.heappop(queue)
        if (r, c) == goal:
            return d
        if d > best[(r, c)]:
            continue
        for dr in (-1, 0, 1):
            for dc in (-1, 0, 1):
                if (dr, dc) == (0, 0) or not free(r + dr, c + dc):
                    continue
                diagonal = dr != 0 and dc != 0
                if diagonal and connectivity == 4:
                    continue
                if diagonal and not corner_cutting and not (free(r + dr, c) and free(r, c + dc)):
                    continue
                nd = d + (SQRT2 if diagonal else 1.0)
                if nd < best.get((r + dr, c + dc), math.inf):
                    best[(r + dr, c + dc)] = nd
                    heapq.heappush(queue, (nd, (r + dr, c + dc)))
    return math.inf


@st.composite
def cases(draw):
    """A small random map, two free cells on it, and a move rule."""
    rows, cols = draw(st.integers(1, 10)), draw(st.integers(1, 10))
    density = draw(st.sampled_from([0.0, 0.2, 0.35, 0.5]))
    blocked = np.random.default_rng(draw(st.integers(0, 2**32 - 1))).random((rows, cols)) < density
    free = np.argwhere(~blocked)
    if len(free) == 0:
        blocked[0, 0] = False
        free = np.argwhere(~blocked)
    start = tuple(int(v) for v in free[draw(st.integers(0, len(free) - 1))])
    goal = tuple(int(v) for v in free[draw(st.integers(0, len(free) - 1))])
    rule = dict(connectivity=draw(st.sampled_from([8, 8, 4])), corner_cutting=draw(st.booleans()))
    return blocked, start, goal, rule


def run_all(grid, start, goal, rule, seed):
    results = {}
    for name in algorithm_names():
        params = SMALL_COLONY if name in COLONY else {}
        results[name] = antpath.plan(grid, start, goal, algorithm=name, seed=seed, **rule, **params)
    return results


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(case=cases(), seed=st.integers(0, 2**31 - 1))
def test_every_planner_against_the_oracle_and_each_other(case, seed):
    blocked, start, goal, rule = case
    grid = GridMap(blocked)
    truth = oracle_length(blocked, start, goal, **rule)
    exists = math.isfinite(truth)
    results = run_all(grid, start, goal, rule, seed)
    for name, r in results.items():
        # the optimum every result carries is the oracle's, whatever the planner
        if exists:
            assert r.optimal_length is not None and abs(r.optimal_length - truth) <= TOLERANCE, name
        else:
            assert r.optimal_length is None, name
        if r.found:
            assert exists, f"{name} found a path where none exists"
            problem = validate_path(grid, r.path, start, goal, claimed_length=r.length, **rule)
            assert problem is None, f"{name}: {problem}"
            assert r.length >= truth - TOLERANCE, f"{name} beat the optimum"
        else:
            assert r.path == [], name
        if name in EXACT:
            assert r.found == exists, f"{name}: found={r.found} but a path {'exists' if exists else 'does not'}"
            if exists:
                assert abs(r.length - truth) <= TOLERANCE, name
    if start == goal:
        assert all(r.found and r.path == [start] and r.length == 0 for r in results.values())
    # the same seed, the same result, for every planner
    again = run_all(grid, start, goal, rule, seed)
    for name, r in results.items():
        a = again[name]
        assert (a.found, a.path, a.length, a.turns) == (r.found, r.path, r.length, r.turns), name
        if name in COLONY:
            assert a.seed == r.seed == seed, name
            np.testing.assert_equal(a.history, r.history, err_msg=name)  # NaN means equal NaN here


RADII = (0, 0.5, 1, 1.5, 2)


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(case=cases())
def test_inflation_never_makes_the_exact_path_shorter(case):
    blocked, start, goal, rule = case
    grid = GridMap(blocked)
    previous_blocked = grid.blocked
    previous_length = 0.0
    still_reachable = True
    for radius in RADII:
        inflated = grid.inflate(radius)
        # inflation only adds obstacles, and more with each radius
        assert not (previous_blocked & ~inflated.blocked).any(), radius
        previous_blocked = inflated.blocked
        if not (inflated.is_free(start) and inflated.is_free(goal)):
            break  # the endpoints are swallowed: nothing to compare from here on
        r = antpath.plan(inflated, start, goal, algorithm="dijkstra", **rule)
        truth = oracle_length(inflated.blocked, start, goal, **rule)
        assert r.found == math.isfinite(truth), radius
        if not r.found:
            still_reachable = False
            continue
        assert still_reachable, f"radius {radius} reconnected what a smaller radius cut"
        assert r.length >= previous_length - TOLERANCE, f"radius {radius}: {r.length} < {previous_length}"
        # a path on the inflated map is valid on the original one
        assert validate_path(grid, r.path, start, goal, **rule) is None
        previous_length = r.length
    assert grid.inflate(0).blocked.tolist() == grid.blocked.tolist()


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(case=cases())
def test_relaxing_the_move_rule_never_makes_the_exact_path_longer(case):
    blocked, start, goal, _ = case
    grid = GridMap(blocked)
    lengths = []
    for rule in (dict(connectivity=4), dict(connectivity=8), dict(connectivity=8, corner_cutting=True)):
        r = antpath.plan(grid, start, goal, algorithm="astar", **rule)
        lengths.append(r.length if r.found else math.inf)
    four, eight, cutting = lengths
    assert four >= eight - TOLERANCE and eight >= cutting - TOLERANCE, lengths
