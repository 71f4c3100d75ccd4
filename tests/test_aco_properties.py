"""Every preset's path is valid, never shorter than the optimum, and the same for a seed."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import antpath
from antpath.aco.presets import PRESETS
from antpath.grid import GridMap
from antpath.metrics import count_turns, path_length, validate_path
from conftest import pocket_map

PRESET_NAMES = sorted(PRESETS)


def same_history(a: dict, b: dict) -> bool:
    """Equal, key for key, with nan (no ant arrived) equal to nan."""
    return a.keys() == b.keys() and all(
        np.array_equal(np.asarray(a[k], float), np.asarray(b[k], float), equal_nan=True) for k in a
    )


@st.composite
def maps_with_endpoints(draw):
    rows, cols = draw(st.integers(2, 14)), draw(st.integers(2, 14))
    density = draw(st.sampled_from([0.0, 0.15, 0.3, 0.45]))
    seed = draw(st.integers(0, 2**31))
    blocked = np.random.default_rng(seed).random((rows, cols)) < density
    free = np.argwhere(~blocked)
    if len(free) < 2:
        blocked[0, 0] = blocked[-1, -1] = False
        free = np.argwhere(~blocked)
    i, j = draw(st.integers(0, len(free) - 1)), draw(st.integers(0, len(free) - 1))
    return GridMap(blocked), tuple(map(int, free[i])), tuple(map(int, free[j]))


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(case=maps_with_endpoints(), preset=st.sampled_from(PRESET_NAMES), seed=st.integers(0, 2**32),
       corner_cutting=st.booleans(), connectivity=st.sampled_from([8, 8, 4]))
def test_colony_paths_are_valid_and_never_beat_the_optimum(case, preset, seed, corner_cutting, connectivity):
    grid, start, goal = case
    corner_cutting = corner_cutting and connectivity == 8  # connectivity 4 has no corners to cut (refused)
    r = antpath.plan(grid, start, goal, algorithm=preset, seed=seed, ants=8, iterations=6,
                     corner_cutting=corner_cutting, connectivity=connectivity)
    exact = antpath.plan(grid, start, goal, algorithm="dijkstra",
                         corner_cutting=corner_cutting, connectivity=connectivity)
    if not exact.found:
        assert not r.found and r.path == []
        assert r.optimal_length is None
        return
    assert r.optimal_length == exact.length
    if r.found:
        problem = validate_path(grid, r.path, start, goal, corner_cutting=corner_cutting,
                                connectivity=connectivity, claimed_length=r.length)
        assert problem is None, problem
        assert r.length >= exact.length - 1e-9
        assert r.length == path_length(r.path)
        assert r.turns == count_turns(r.path)
        assert len(set(r.path)) == len(r.path), "a tabu walk never revisits a cell"
        assert r.first_best_iteration is not None and 1 <= r.first_best_iteration <= 6
        assert r.history["best_so_far"][-1] == r.length
    else:
        assert all(a == 0 for a in r.history["arrived"])


@pytest.mark.parametrize("preset", PRESET_NAMES)
def test_same_seed_same_result_bit_for_bit(preset):
    grid = antpath.load_map("demo20")
    a = antpath.plan(grid, algorithm=preset, seed=123, iterations=20)
    b = antpath.plan(grid, algorithm=preset, seed=123, iterations=20)
    assert a.path == b.path and a.length == b.length
    assert same_history(a.history, b.history)
    assert np.array_equal(a.pheromone, b.pheromone)
    c = antpath.plan(grid, algorithm=preset, seed=124, iterations=20)
    assert not same_history(c.history, a.history), "another seed should draw other walks"


def test_history_records_every_iteration():
    grid = antpath.load_map("demo20")
    r = antpath.plan(grid, algorithm="tiaco", seed=5, ants=20, iterations=15)
    h = r.history
    assert all(len(h[k]) == 15 for k in ("best", "best_so_far", "mean", "arrived", "deadlocked", "rho"))
    assert all(a + d <= 20 for a, d in zip(h["arrived"], h["deadlocked"]))
    finite = [x for x in h["best_so_far"] if x is not None and math.isfinite(x)]
    assert finite == sorted(finite, reverse=True), "best so far never gets worse"
    first = r.first_best_iteration
    assert h["best_so_far"][first - 1] == r.length
    assert first == 1 or h["best_so_far"][first - 2] > r.length
    assert r.parameters["ants"] == 20 and r.parameters["directional"] is True
    assert r.compile_seconds >= 0 and r.seconds > 0


# deadlocked ants counted and left out of the update: tests/test_aco_rules.py


def test_walk_bound_stops_long_walks():
    grid = GridMap(np.zeros((10, 10), dtype=bool))
    r = antpath.plan(grid, algorithm="aco", seed=0, ants=10, iterations=3, max_steps=3)
    assert not r.found  # the corner-to-corner path needs 9 moves
    assert all(a == 0 for a in r.history["arrived"])


@pytest.mark.parametrize(
    "bad",
    [dict(ants=0), dict(ants=-5), dict(iterations=0), dict(rho=0.0), dict(rho=1.0), dict(rho=float("nan")),
     dict(q=0), dict(q=-1), dict(alpha=-1), dict(beta=float("inf")), dict(ants=2.5), dict(lam=0),
     dict(n_ta=70, n_tb=60), dict(deposit="best"), dict(q0=1.5), dict(colour="red")],
)
def test_bad_parameters_raise_invalid_parameter(bad):
    grid = antpath.load_map("demo20")
    with pytest.raises(antpath.InvalidParameter):
        antpath.plan(grid, algorithm="tiaco", seed=0, **bad)


# the ablation switches, each turning off one rule as a run shows it: tests/test_aco_rules.py


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(case=maps_with_endpoints(), preset=st.sampled_from(PRESET_NAMES), seed=st.integers(0, 2**32))
def test_backtracking_ants_all_arrive_exactly_when_a_path_exists(case, preset, seed):
    grid, start, goal = case
    r = antpath.plan(grid, start, goal, algorithm=preset, seed=seed, ants=6, iterations=3, backtrack=True)
    exact = antpath.plan(grid, start, goal, algorithm="dijkstra")
    assert r.found == exact.found
    if exact.found and start != goal:
        assert r.history["arrived"] == [6, 6, 6] and r.history["deadlocked"] == [0, 0, 0]
        assert validate_path(grid, r.path, start, goal, claimed_length=r.length) is None
        assert len(set(r.path)) == len(r.path)


def test_backtracking_rescues_ants_from_the_pocket():
    grid, _, _ = pocket_map()
    plain = antpath.plan(grid, (3, 2), (3, 6), algorithm="aco", seed=0, ants=30, iterations=5, beta=0.0)
    rescued = antpath.plan(grid, (3, 2), (3, 6), algorithm="aco", seed=0, ants=30, iterations=5, beta=0.0,
                           backtrack=True)
    assert sum(plain.history["deadlocked"]) > 0
    assert sum(rescued.history["deadlocked"]) == 0 and sum(rescued.history["retreats"]) > 0


@pytest.mark.parametrize("preset", PRESET_NAMES)
def test_on_iteration_sees_every_iteration_and_changes_nothing(preset):
    grid = antpath.load_map("demo20")
    seen = []

    def record(view):
        seen.append((view.n, view.pheromone.copy(), list(view.walk), list(view.best), view.rho))

    watched = antpath.plan(grid, algorithm=preset, seed=9, ants=12, iterations=8, on_iteration=record)
    plain = antpath.plan(grid, algorithm=preset, seed=9, ants=12, iterations=8)
    assert same_history(watched.history, plain.history) and watched.path == plain.path
    assert np.array_equal(watched.pheromone, plain.pheromone)
    assert [n for n, *_ in seen] == list(range(1, 9))
    assert np.array_equal(seen[-1][1], plain.pheromone)
    assert seen[-1][3] == plain.path
    assert [rho for *_, rho in seen] == plain.history["rho"]  # rho is never nan
    for n, _, walk, _, _ in seen:
        best = plain.history["best"][n - 1]
        if walk:
            assert path_length(walk) == best
        else:
            assert not math.isfinite(best)
