"""The ordering solvers (exact, nn2opt, yardstick) against brute force, and the entry point's checks."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from antpath.coverage.order.exact import solve_exact
from antpath.coverage.order.generate import coverage_instance, random_instance
from antpath.coverage.order.instance import GTSPInstance
from antpath.coverage.order.nn2opt import local_search, mirrors, nearest_neighbour
from antpath.coverage.order.reference import brute_force
from antpath.coverage.order.solve import solve_order, yardstick
from antpath.errors import InstanceTooLarge, InvalidParameter, NoPath

TINY = st.tuples(st.integers(0, 10**6), st.integers(1, 6), st.integers(1, 4))


def tiny(seed: int, clusters: int, max_nodes: int) -> GTSPInstance:
    """A random asymmetric instance small enough for brute force (<= 6 clusters x <= 4 nodes)."""
    if clusters == 6:
        max_nodes = min(max_nodes, 2)  # 6! x 4**6 tours would take too long in Python
    return random_instance(seed, clusters, max_nodes)


def assert_valid(inst: GTSPInstance, result) -> None:
    assert result.tour[0] == 0
    assert sorted(int(inst.cluster[t]) for t in result.tour) == list(range(inst.n_clusters))
    assert result.cost == pytest.approx(inst.tour_cost(result.tour), abs=1e-9)


@settings(max_examples=60, deadline=None)
@given(TINY)
def test_exact_equals_brute_force(case):
    inst = tiny(*case)
    best, _ = brute_force(inst)
    r = solve_order(inst, "exact")
    assert_valid(inst, r)
    assert r.optimal
    assert r.cost == pytest.approx(best, abs=1e-9)


@settings(max_examples=60, deadline=None)
@given(TINY)
def test_nn2opt_is_a_valid_tour_no_better_than_the_optimum(case):
    inst = tiny(*case)
    best, _ = brute_force(inst)
    r = solve_order(inst, "nn2opt")
    assert_valid(inst, r)
    assert r.cost >= best - 1e-9
    assert not r.optimal
    assert solve_order(inst, "nn2opt").tour == r.tour  # deterministic


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 10**6), st.integers(3, 25))
def test_local_search_never_worsens_a_tour(seed, clusters):
    # an asymmetric 2-opt that kept the forward costs of a reversed segment would accept
    # moves that make the tour longer: the re-costed result would then exceed the input
    inst = random_instance(seed, clusters, 3)
    rng = np.random.default_rng(seed)
    order = rng.permutation(np.arange(1, inst.n_clusters))
    tour = [0] + [int(rng.choice(inst.members[c])) for c in order]
    improved = local_search(inst, tour)
    assert inst.tour_cost(improved) <= inst.tour_cost(tour) + 1e-9
    assert sorted(int(inst.cluster[t]) for t in improved) == list(range(inst.n_clusters))


def test_two_opt_uses_the_reversed_directions():
    # one-way street: 0->1->2->3->0 costs 4, everything against the arrows costs 10; the
    # reversed tour 0->3->2->1->0 would cost 40, and nn2opt must not "improve" into it
    c = np.full((4, 4), 10.0)
    for a in range(4):
        c[a, (a + 1) % 4] = 1.0
    np.fill_diagonal(c, 0.0)
    inst = GTSPInstance(cost=c, cluster=np.arange(4))
    assert local_search(inst, [0, 1, 2, 3]) == [0, 1, 2, 3]
    assert local_search(inst, [0, 3, 2, 1]) == [0, 1, 2, 3]


def test_node_reselection_picks_each_clusters_best_node():
    # clusters {1, 2} and {3, 4}: the order is fixed (two clusters), only nodes 2 and 4 are cheap
    c = np.full((5, 5), 5.0)
    np.fill_diagonal(c, 0.0)
    c[0, 2] = c[2, 4] = c[4, 0] = 1.0
    inst = GTSPInstance(cost=c, cluster=np.array([0, 1, 1, 2, 2]))
    assert local_search(inst, [0, 1, 3]) == [0, 2, 4]


def test_nearest_neighbour_takes_the_nearest_node_of_an_unvisited_cluster():
    c = np.array([[0, 3, 1, 2], [1, 0, 1, 1], [5, 4, 0, 9], [1, 1, 1, 0.]])
    inst = GTSPInstance(cost=c, cluster=np.array([0, 1, 2, 2]))
    # from 0: node 2 (cluster 2, cost 1); cluster 2 done, so node 1 follows
    assert nearest_neighbour(inst) == [0, 2, 1]


def test_exact_refuses_large_instances_with_a_clear_error():
    with pytest.raises(InstanceTooLarge, match="at most 20 clusters besides the dock, this instance has 21"):
        solve_order(random_instance(0, 21, 1), "exact")
    with pytest.raises(InstanceTooLarge, match=r"would take about 3.1e\+09 steps \(2\*\*19 subsets x 77\*\*2 nodes\)"):
        solve_order(coverage_instance(seed=5, n_clusters=19, variants=4), "exact")
    with pytest.raises(InstanceTooLarge, match=r"would need a 612 MiB table"):
        solve_order(coverage_instance(seed=5, n_clusters=19, variants=8), "exact")
    with pytest.raises(InstanceTooLarge, match="at most 3 clusters"):
        solve_order(random_instance(0, 4, 1), "exact", max_clusters=3)


def test_exact_on_the_dock_alone_and_one_cluster():
    alone = GTSPInstance(cost=np.zeros((1, 1)), cluster=np.array([0]))
    assert solve_exact(alone).tour == [0]
    one = GTSPInstance(cost=np.array([[0, 2, 1], [4, 0, 9], [9, 9, 0.]]), cluster=np.array([0, 1, 1]))
    assert (solve_exact(one).tour, solve_exact(one).cost) == ([0, 1], 6.0)


def test_yardstick_is_exact_when_small():
    inst = coverage_instance(seed=5, n_clusters=7, variants=4)
    r = yardstick(inst)
    assert (r.method, r.optimal) == ("yardstick-exact", True)
    assert r.cost == pytest.approx(solve_order(inst, "exact").cost)


def test_yardstick_uses_ortools_beyond_exact_and_is_never_worse_than_nn2opt():
    inst = coverage_instance(seed=6, n_clusters=22, variants=4)
    r = solve_order(inst, "yardstick", solution_limit=50, time_limit_s=2.0)
    assert r.method in ("yardstick-ortools", "yardstick-nn2opt")
    assert not r.optimal
    assert_valid(inst, r)
    assert r.cost <= solve_order(inst, "nn2opt").cost + 1e-9


@pytest.mark.parametrize(
    ("method", "kwargs", "match"),
    [
        ("tabu", {}, "method must be one of aco, nn2opt, yardstick, exact"),
        ("nn2opt", {"ants": 3}, "nn2opt takes no parameter 'ants'"),
        ("exact", {"max_clusters": 0}, r"max_clusters must be a whole number in \[1, 20\], got 0"),
        ("yardstick", {"time_limit_s": -1.0}, r"time_limit_s must be a number in \[0.01, 86400.0\]"),
        ("yardstick", {"solution_limit": 2.5}, "solution_limit must be a whole number"),
        ("nn2opt", {"seed": -1}, "seed must be a whole number >= 0"),
        ("aco", {"seed": True}, "seed must be a whole number >= 0"),
    ],
)
def test_bad_parameters_are_rejected_in_one_line(method, kwargs, match):
    with pytest.raises(InvalidParameter, match=match) as info:
        solve_order(random_instance(0, 3), method, **kwargs)
    assert "\n" not in str(info.value)


def test_solve_order_wants_an_instance():
    with pytest.raises(InvalidParameter, match="instance must be a GTSPInstance"):
        solve_order(np.ones((3, 3)), "nn2opt")


def test_generated_instances_are_coverage_shaped():
    inst = coverage_instance(seed=2, n_clusters=10, variants=8)
    assert inst.n_nodes == 81
    assert all(len(m) == 8 for m in inst.members[1:])
    assert (inst.cost != inst.cost.T).any()
    with pytest.raises(InvalidParameter, match="variants must be 4 or 8"):
        coverage_instance(seed=0, n_clusters=3, variants=5)


@pytest.mark.parametrize("method", ["aco", "nn2opt", "yardstick", "exact"])
def test_degenerate_instances(method):
    alone = GTSPInstance(cost=np.zeros((1, 1)), cluster=np.array([0]))
    assert (solve_order(alone, method, seed=0).tour, solve_order(alone, method, seed=0).cost) == ([0], 0.0)
    free = GTSPInstance(cost=np.zeros((4, 4)), cluster=np.array([0, 1, 1, 2]))  # every transit free
    r = solve_order(free, method, seed=0)
    assert_valid(free, r)
    assert r.cost == 0.0


def test_impossible_transits():
    c = np.array([[0, 1, np.inf], [np.inf, 0, 1], [np.inf, np.inf, 0.0]])  # no way home from node 2
    inst = GTSPInstance(cost=c, cluster=np.arange(3))
    assert solve_order(inst, "nn2opt").cost == np.inf
    assert solve_order(inst, "aco", seed=0, iterations=3).cost == np.inf
    with pytest.raises(NoPath, match="no ordering has a finite transit cost"):
        solve_order(inst, "exact")


def test_mirrors_are_the_same_cell_swept_from_the_other_end():
    inst = coverage_instance(seed=8, n_clusters=9, variants=8)
    m = mirrors(inst)
    nodes = np.arange(1, inst.n_nodes)
    assert (inst.cluster[m] == inst.cluster).all() and (m[nodes] != nodes).all()
    # b's mirror enters where b leaves and leaves where b enters: both transits are empty
    assert inst.cost[nodes, m[nodes]].max() < 1e-9 and inst.cost[m[nodes], nodes].max() < 1e-9
