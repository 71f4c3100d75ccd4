"""The ordering colony: against brute force, reproducible, and its rules watched on the pheromone."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from antpath.coverage.order.colony import ColonyRun, make_params
from antpath.coverage.order.generate import coverage_instance, random_instance
from antpath.coverage.order.instance import GTSPInstance
from antpath.coverage.order.reference import brute_force
from antpath.coverage.order.solve import solve_order
from antpath.errors import InvalidParameter

#: three arc-disjoint tours through 5 single-node clusters, of lengths 10, 20 and 30
CYCLES = ([0, 1, 2, 3, 4], [0, 2, 4, 1, 3], [0, 3, 1, 4, 2])
LENGTHS = (10.0, 20.0, 30.0)


def three_tours() -> GTSPInstance:
    c = np.full((5, 5), 100.0)
    np.fill_diagonal(c, 0.0)
    for tour, length in zip(CYCLES, LENGTHS):
        for a, b in zip(tour, tour[1:] + tour[:1]):
            c[a, b] = length / 5
    return GTSPInstance(cost=c, cluster=np.arange(5))


def arcs(tour):
    return list(zip(tour, tour[1:] + tour[:1]))


def staged(**params) -> ColonyRun:
    """A run on :func:`three_tours` whose three ants walked CYCLES, tau = 0.05 everywhere."""
    defaults = {"ants": 3, "rho": 0.2, "lam": 0.7, "q": 1.0, "p_best": 0.999, "adaptive_rho": False}
    run = ColonyRun(three_tours(), make_params(**(defaults | params)), seed=0)
    run.tours[:] = np.array(CYCLES)
    run.lengths[:] = LENGTHS
    run.tau[:] = 0.05
    return run


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 10**6), st.integers(1, 6), st.integers(1, 3))
def test_colony_gives_valid_tours_no_better_than_the_optimum(seed, clusters, max_nodes):
    inst = random_instance(seed, clusters, 2 if clusters == 6 else max_nodes)
    best, _ = brute_force(inst)
    r = solve_order(inst, "aco", seed=seed % 1000, iterations=20)
    assert r.tour[0] == 0
    assert sorted(int(inst.cluster[t]) for t in r.tour) == list(range(inst.n_clusters))
    assert r.cost == pytest.approx(inst.tour_cost(r.tour))
    assert r.cost >= best - 1e-9


@pytest.mark.parametrize("seed", range(12))
def test_colony_reaches_the_optimum_on_small_instances(seed):
    inst = random_instance(seed, 2 + seed % 4, 3)
    best, _ = brute_force(inst)
    assert solve_order(inst, "aco", seed=seed).cost == pytest.approx(best, abs=1e-9)


@pytest.mark.parametrize("params", [{}, {"local_search": False, "q0": 0.3, "alpha": 2.0}])
def test_same_seed_same_tour_bit_for_bit(params):
    inst = coverage_instance(seed=3, n_clusters=15, variants=8)
    a = solve_order(inst, "aco", seed=7, iterations=30, **params)
    b = solve_order(inst, "aco", seed=7, iterations=30, **params)
    assert (a.tour, a.cost, a.history) == (b.tour, b.cost, b.history)
    assert a.seed == 7
    free = solve_order(inst, "aco", iterations=5)
    assert solve_order(inst, "aco", seed=free.seed, iterations=5).tour == free.tour


def test_history_compile_time_and_parameters_are_recorded():
    inst = coverage_instance(seed=1, n_clusters=12, variants=4)
    r = solve_order(inst, "aco", seed=1, iterations=25)
    assert len(r.history) == 25
    so_far = [h["best_so_far"] for h in r.history]
    assert so_far == sorted(so_far, reverse=True) and so_far[-1] == r.cost
    assert all(h["best"] >= h["best_so_far"] for h in r.history)
    assert r.compile_seconds >= 0.0 and r.seconds > 0.0
    assert r.parameters["iterations"] == 25 and r.parameters["n_tb"] == 18


STAGE2 = {"printed": lambda r, n, tb: r**n, "n_over_ntb": lambda r, n, tb: r ** (n / tb),
          "ntb_over_n": lambda r, n, tb: r ** (tb / n)}


def expected_rho(history, rho0, n_ta, n_tb, n_max, ta, tb, stage2="printed"):
    """Formula 6 with its triggers, replayed from the recorded bests (NOTES 3.2)."""
    out, current, stagnant, best = [], rho0, 0, math.inf
    for n, h in enumerate(history, start=1):
        stagnant = 0 if h["best"] < best else stagnant + 1
        best = min(best, h["best"])
        if n <= n_ta:
            current = rho0
        elif n <= n_tb:
            current = STAGE2[stage2](rho0, n, n_tb) if stagnant >= ta else current
        elif stagnant >= tb or h["best"] > best:
            current = rho0 ** ((n_max - n + 1) / n_max)
        out.append(current)
    return out


def test_adaptive_rho_follows_formula_6():
    inst = random_instance(2, 5, 2)
    r = solve_order(inst, "aco", seed=3, iterations=40, rho=0.3, n_ta=10, n_tb=30, adaptive_rho=True)
    rho = [h["rho"] for h in r.history]
    assert rho == pytest.approx(expected_rho(r.history, 0.3, 10, 30, 40, 3, 3))
    assert rho[:10] == [0.3] * 10 and min(rho[10:30]) < 1e-5 and max(rho[30:]) > 0.9  # all three stages
    fixed = solve_order(inst, "aco", seed=3, iterations=40, rho=0.3)  # the default: fixed rho
    assert {h["rho"] for h in fixed.history} == {0.3}


@pytest.mark.parametrize("stage2", ["n_over_ntb", "ntb_over_n"])
def test_adaptive_rho_other_stage2_readings(stage2):
    r = solve_order(random_instance(2, 5, 2), "aco", seed=3, iterations=40, rho=0.3, n_ta=10, n_tb=30,
                    adaptive_rho=True, stage2=stage2)
    assert [h["rho"] for h in r.history] == pytest.approx(expected_rho(r.history, 0.3, 10, 30, 40, 3, 3, stage2))


def test_adaptive_rho_sets_the_evaporation_of_untouched_edges():
    # stage 3 (n > nTb, stagnant): rho = rho0**((nmax - n + 1) / nmax) = 0.2**(1/10)
    run = staged(adaptive_rho=True, iterations=10, n_ta=2, n_tb=5)
    run.stagnant, run.best_length, run.best_tour = 5, 10.0, np.array(CYCLES[0])
    rho = run.update(10, 0)
    assert rho == pytest.approx(0.2**0.1)
    assert run.tau[0, 4] == pytest.approx(0.05 * (1 - rho))  # no tour uses 0 -> 4


def test_high_quality_update_is_rank_weighted():
    run = staged(weakening=False)
    run.update(1, 0)
    keep = 0.8 * 0.05
    for tour, length, rank in zip(CYCLES, LENGTHS, (3, 2, 1)):  # N_k: 1 = longest
        for a, b in arcs(tour):
            assert run.tau[a, b] == pytest.approx(keep + 0.2 * (rank / 3) ** 0.7 / length)
    assert run.tau[0, 4] == pytest.approx(keep)


def test_weakening_lowers_long_tours_and_reinforces_the_best():
    run = staged(weaken_after=1)
    run.update(2, 0)  # n = 2 > weaken_after: formula 9
    keep = 0.8 * 0.05
    for a, b in arcs(CYCLES[2]):  # 30 > mean 20, rank 1: -((3 - 1 + 1) / 3)**0.7 * Q / L_N
        assert run.tau[a, b] == pytest.approx(keep - 0.2 * 1.0 / 20.0)
    for a, b in arcs(CYCLES[1]):  # 20 is not above the mean: formula 8 as before
        assert run.tau[a, b] == pytest.approx(keep + 0.2 * (2 / 3) ** 0.7 / 20.0)
    for a, b in arcs(CYCLES[0]):  # the best: its own deposit, then once more with weight 1
        assert run.tau[a, b] == pytest.approx(keep + 0.2 / 10.0 + 0.2 / 10.0)


def test_base_deposit_feeds_the_iteration_best_only():
    run = staged(high_quality=False)
    run.update(1, 0)
    for a, b in arcs(CYCLES[0]):
        assert run.tau[a, b] == pytest.approx(0.8 * 0.05 + 0.2 / 10.0)
    for a, b in arcs(CYCLES[1]) + arcs(CYCLES[2]):
        assert run.tau[a, b] == pytest.approx(0.8 * 0.05)


def test_pheromone_stays_inside_the_max_min_bounds():
    run = staged(weakening=False, p_best=0.05)
    run.update(1, 0)
    assert run.tau.max() <= 1.0 / 10.0 + 1e-12  # tau_max = Q / L_best
    assert run.tau.min() > 0.0


def test_switching_high_quality_changes_the_deposit_only():
    on, off = staged(weaken_after=1), staged(weaken_after=1, high_quality=False)
    assert on.update(2, 0) == off.update(2, 0)  # the same rho
    assert not np.allclose(on.tau, off.tau)


def test_switching_adaptive_rho_changes_the_schedule_only():
    a = staged(adaptive_rho=True, iterations=10, n_ta=2, n_tb=5)
    a.stagnant, a.best_length, a.best_tour = 5, 10.0, np.array(CYCLES[0])
    rho = a.update(10, 0)
    f = staged(rho=rho, iterations=10)  # a fixed rho of the same value: the same pheromone
    f.best_length, f.best_tour = 10.0, np.array(CYCLES[0])
    f.update(10, 0)
    assert rho != 0.2
    np.testing.assert_allclose(a.tau, f.tau)
    early_a, early_f = staged(adaptive_rho=True, iterations=10, n_ta=2, n_tb=5), staged(iterations=10)
    assert early_a.update(1, 0) == early_f.update(1, 0) == 0.2  # n <= nTa: rho0 either way


def test_switching_weakening_changes_only_the_late_update():
    for n, differs in ((1, False), (3, True)):
        on, off = staged(weaken_after=2), staged(weaken_after=2, weakening=False)
        on.update(n, 0)
        off.update(n, 0)
        assert (not np.allclose(on.tau, off.tau)) == differs


def test_switching_local_search_changes_only_the_polished_ant():
    inst = coverage_instance(seed=4, n_clusters=20, variants=8)
    on = ColonyRun(inst, make_params(ants=8), seed=5)
    off = ColonyRun(inst, make_params(ants=8, local_search=False), seed=5)
    on.construct()
    off.construct()
    same = [bool((on.tours[a] == off.tours[a]).all()) for a in range(8)]
    assert same.count(False) <= 1 and same.count(True) >= 7
    changed = [a for a in range(8) if not same[a]]
    assert all(on.lengths[a] < off.lengths[a] for a in changed)


@pytest.mark.parametrize(
    ("params", "match"),
    [
        ({"ants": 0}, r"ants must be a whole number in \[1, 10000\], got 0"),
        ({"iterations": 2.5}, "iterations must be a whole number"),
        ({"rho": 1.0}, r"rho must be a number in \[1e-06, 0.999999\], got 1.0"),
        ({"alpha": -1}, r"alpha must be a number in \[0.0, 10.0\]"),
        ({"beta": float("nan")}, "beta must be a number"),
        ({"q0": 1.5}, r"q0 must be a number in \[0.0, 1.0\]"),
        ({"lam": 0}, "lam must be a number"),
        ({"adaptive_rho": 1}, "adaptive_rho must be True or False"),
        ({"n_ta": 50, "n_tb": 10}, "n_ta must be <= n_tb"),
        ({"colour": "red"}, "aco takes no parameter 'colour'"),
        ({"stage2": "sqrt"}, "stage2 must be one of printed, n_over_ntb, ntb_over_n, got 'sqrt'"),
        ({"ls_ants": 0}, r"ls_ants must be a whole number in \[1, 10000\]"),
    ],
)
def test_bad_colony_parameters_are_rejected(params, match):
    with pytest.raises(InvalidParameter, match=match) as info:
        solve_order(random_instance(0, 3), "aco", seed=0, **params)
    assert "\n" not in str(info.value)
