"""The compiled kernel equals its pure-Python twin, step for step and update for update."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from antpath.aco import kernel, reference
from antpath.aco.colony import seed_state
from antpath.aco.heuristic import edge_heuristic
from antpath.aco.pheromone import Pheromone
from antpath.aco.rules import (
    ACSDeposit,
    AllAntsDeposit,
    BestWalk,
    HighQualityDeposit,
    MaxMinDeposit,
    Walks,
)
from antpath.grid import GridMap
from antpath.metrics import path_length


def random_grid(seed: int, size: int = 8, density: float = 0.25) -> GridMap:
    rng = np.random.default_rng(seed)
    blocked = rng.random((size, size)) < density
    blocked[0, 0] = blocked[-1, -1] = False
    return GridMap(blocked)


def walk_buffers(ants: int, max_steps: int, n_cells: int, walkers: int = 1):
    return dict(
        path_cells=np.zeros((ants, max_steps + 1), np.int32),
        path_moves=np.zeros((ants, max_steps + 1), np.int8),
        path_len=np.zeros(ants, np.int64),
        n_straight=np.zeros(ants, np.int64),
        n_diagonal=np.zeros(ants, np.int64),
        status=np.zeros(ants, np.int8),
        retreats=np.zeros(ants, np.int64),
        visited=np.zeros((walkers, n_cells), np.int32),
        metric=np.zeros(ants),
        arrived=np.zeros(ants, np.int64),
    )


def test_generator_matches_reference_stream():
    state = seed_state(7)
    twin = reference.XorShift64Star(int(state[0]))
    for _ in range(1000):
        assert kernel.next_uniform(state) == twin.uniform()
    assert int(state[0]) == twin.state


def test_every_ant_has_its_own_stream_as_the_reference_derives_it():
    word = int(seed_state(7)[0])
    states = set()
    for iteration in (1, 2, 80, 10_000_000):
        for ant in (0, 1, 49, 999_999):
            state = int(kernel.ant_stream(np.uint64(word), iteration, ant))
            assert state == reference.ant_stream(word, iteration, ant).state
            states.add(state)
    assert len(states) == 16, "distinct (iteration, ant) pairs start distinct streams"
    # the one input splitmix64 sends to 0, xorshift's fixed point, starts from the golden ratio instead
    zero = (-((1 << 32) * reference.GOLDEN)) & reference.MASK64
    assert int(kernel.ant_stream(np.uint64(zero), 1, 0)) == reference.ant_stream(zero, 1, 0).state == reference.GOLDEN
    assert reference.ant_stream(zero, 1, 1).state not in (0, reference.GOLDEN)


def test_ant_stamps_are_unique_within_a_run():
    stamps = [kernel.ant_stamp(n, 5, k) for n in range(1, 4) for k in range(5)]
    assert stamps == list(range(1, 16))


STATUS = {kernel.ARRIVED: "arrived", kernel.DEADLOCKED: "deadlocked", kernel.TOO_LONG: "too_long"}
#: a heuristic the walks below never evaluate: every row of their eta**beta is ready
UNUSED = kernel.Heuristic(1, 0, 1.0, True, False, False)


def walk(moves, tau, eta_beta, alpha, start, goal, ants, max_steps, seed_word, buffers,
         q0=0.0, backtrack=False, local_xi=0.0, local_tau0=0.0, iteration=1):
    """The kernel's walks with every cell's pheromone current and its heuristic filled.

    One walker (``buffers["visited"]`` has one row) walks the ants one after another;
    more walk them on threads, in that many chunks.
    """
    n_cells = tau.shape[0]
    epoch = np.full(n_cells, kernel.FIRST_EPOCH, np.int64)
    settles = np.array([[1.0, -math.inf, math.inf, 0.0]] * 2)
    out = kernel.WalkBuffers(
        buffers["path_cells"], buffers["path_moves"], buffers["path_len"], buffers["n_straight"],
        buffers["n_diagonal"], buffers["status"], buffers["retreats"], buffers["visited"], buffers["metric"],
        buffers["arrived"],
    )
    rule = kernel.WalkRule(float(alpha), float(q0), bool(backtrack), float(local_xi), float(local_tau0), int(max_steps))
    walk_map = kernel.WalkMap(moves, eta_beta, np.ones(n_cells, np.uint8), UNUSED)
    construct = kernel.construct_walks if buffers["visited"].shape[0] == 1 else kernel.construct_walks_parallel
    return construct(walk_map, kernel.LazyTau(tau, epoch, settles, kernel.FIRST_EPOCH), rule, start, goal, ants,
                     np.uint64(seed_word), iteration, out)


@settings(max_examples=40, deadline=None)
@given(
    map_seed=st.integers(0, 10_000),
    rng_seed=st.integers(0, 2**32),
    q0=st.sampled_from([0.0, 0.5, 0.9]),
    local_xi=st.sampled_from([0.0, 0.1]),
    alpha=st.sampled_from([1.0, 2.0]),
    max_steps=st.sampled_from([5, 64]),
    backtrack=st.booleans(),
    iteration=st.integers(1, 100),
    walkers=st.sampled_from([1, 1, 2, 3]),
)
def test_kernel_walks_equal_reference_walks(map_seed, rng_seed, q0, local_xi, alpha, max_steps, backtrack,
                                            iteration, walkers):
    walkers = 1 if local_xi > 0 else walkers  # the local update needs one ant at a time (the colony's rule)
    grid = random_grid(map_seed)
    moves = grid.neighbours().cells
    rng = np.random.default_rng(map_seed)
    tau = rng.uniform(0.1, 3.0, (grid.n_cells, 8))
    eta_beta = rng.uniform(0.0, 2.0, (grid.n_cells, 8))
    ref_tau = tau.tolist()
    ants = 6
    buffers = walk_buffers(ants, max_steps, grid.n_cells, walkers)
    word = int(seed_state(rng_seed)[0])
    counts = walk(moves, tau, eta_beta, alpha, 0, grid.n_cells - 1, ants, max_steps, word, buffers,
                  q0=q0, backtrack=backtrack, local_xi=local_xi, local_tau0=1.5, iteration=iteration)
    arrived = []
    for k in range(ants):
        cells, taken, status = reference.ant_walk(
            moves.tolist(), ref_tau, eta_beta.tolist(), alpha, 0, grid.n_cells - 1, max_steps,
            reference.ant_stream(word, iteration, k), q0=q0, local_xi=local_xi, local_tau0=1.5, backtrack=backtrack,
        )
        n = int(buffers["path_len"][k])
        assert buffers["path_cells"][k, :n].tolist() == cells
        assert buffers["path_moves"][k, : n - 1].tolist() == taken
        assert STATUS[int(buffers["status"][k])] == status
        assert buffers["n_diagonal"][k] == sum(d % 2 for d in taken)
        assert buffers["n_straight"][k] == len(taken) - sum(d % 2 for d in taken)
        arrived += [k] if status == "arrived" else []
    np.testing.assert_allclose(tau, np.array(ref_tau), rtol=1e-12)
    # the walks' summary: the arrived ants in ant order, their lengths, the first shortest
    lengths = [float(buffers["metric"][k]) for k in arrived]
    assert counts[0] == len(arrived) and buffers["arrived"][: len(arrived)].tolist() == arrived
    assert counts[1] == sum(1 for k in range(ants) if buffers["status"][k] == kernel.DEADLOCKED)
    assert counts[2] == int(buffers["path_len"].sum()) and counts[3] == int(buffers["retreats"].sum())
    assert counts[4] == (arrived[lengths.index(min(lengths))] if arrived else -1)
    assert all(math.isinf(buffers["metric"][k]) for k in range(ants) if k not in arrived)
    assert lengths == [path_length([divmod(int(c), grid.width) for c in buffers["path_cells"][k, : buffers["path_len"][k]]])
                       for k in arrived]


def aged_pheromone(seed: int, n_cells: int) -> Pheromone:
    """A pheromone five iterations old: cells touched at various epochs, some never touched."""
    rng = np.random.default_rng(seed)
    tau = Pheromone(n_cells, 6, 2.0)
    for _ in range(5):
        cells = rng.choice(n_cells, size=n_cells // 3, replace=False).astype(np.int32)
        tau.update_walk(cells, rng.integers(0, 8, len(cells)).astype(np.int8), len(cells), float(rng.uniform(0, 2)))
        tau.settle(float(rng.uniform(0.3, 0.9)), 0.05, 3.0)
    return tau


@settings(max_examples=25, deadline=None)
@given(map_seed=st.integers(0, 10_000), rng_seed=st.integers(0, 2**32), walkers=st.sampled_from([1, 2, 3]),
       directional=st.booleans(), alpha=st.sampled_from([1.0, 2.0]), backtrack=st.booleans())
def test_walks_over_stale_and_unfilled_cells_equal_walks_over_current_ones(map_seed, rng_seed, walkers, directional,
                                                                          alpha, backtrack):
    """Lazy set-up: pheromone caught up and heuristic filled as ants arrive, in place or on the fly (threads)."""
    grid = random_grid(map_seed, size=10, density=0.15)
    moves, n = grid.neighbours().cells, grid.n_cells
    heuristic = kernel.Heuristic(grid.width, n - 1, 3.0, True, directional, False)
    rule = kernel.WalkRule(alpha, 0.0, backtrack, 0.0, 0.0, 40)
    word = np.uint64(seed_state(rng_seed)[0])
    eager_tau, lazy_tau = aged_pheromone(map_seed, n), aged_pheromone(map_seed, n)
    eager_tau.touch_all()
    assert (lazy_tau.epoch == kernel.UNTOUCHED).any() and ((lazy_tau.epoch > 0) & (lazy_tau.epoch < lazy_tau.now)).any()
    eager_map = kernel.WalkMap(moves, np.empty((n, 8)), np.ones(n, np.uint8), heuristic)
    kernel.fill_eta_beta(moves, heuristic, eager_map.eta_beta)
    lazy_map = kernel.WalkMap(moves, np.full((n, 8), np.nan), np.zeros(n, np.uint8), heuristic)  # nan: never read
    runs = []
    for walk_map, tau, construct, rows in ((eager_map, eager_tau, kernel.construct_walks, 1),
                                           (lazy_map, lazy_tau, kernel.construct_walks_parallel, walkers),
                                           (lazy_map, lazy_tau, kernel.construct_walks, 1)):
        b = walk_buffers(8, 40, n, rows)
        out = kernel.WalkBuffers(b["path_cells"], b["path_moves"], b["path_len"], b["n_straight"], b["n_diagonal"],
                                 b["status"], b["retreats"], b["visited"], b["metric"], b["arrived"])
        passes = []
        for iteration in (3, 4):  # the second pass starts from the first's walks (the threads' refresh)
            counts = construct(walk_map, tau.lazy(), rule, 0, n - 1, 8, word, iteration, out)
            passes.append((counts, [b["path_cells"][k, : b["path_len"][k]].tolist() for k in range(8)],
                           b["status"].tolist()))
        runs.append(passes)
    assert runs[1] == runs[0] and runs[2] == runs[0]
    # the rows filled are those of cells the ants stood on: each cell a walk left from, no cell none reached
    # (a backtracking ant also stood on the dead ends it retreated from, which its walk no longer holds)
    left_from = {c for _, walks, _ in runs[0] for w in walks for c in w[:-1]}
    reached = {c for _, walks, _ in runs[0] for w in walks for c in w}
    filled = set(np.flatnonzero(lazy_map.ready).tolist())
    assert left_from <= filled and (backtrack or filled <= reached)
    rows = sorted(filled)
    assert np.array_equal(lazy_map.eta_beta[rows], eager_map.eta_beta[rows])
    assert np.array_equal(np.asarray(lazy_tau), np.asarray(eager_tau))


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 10_000), iterations=st.integers(1, 12), mmas_like=st.booleans())
def test_lazy_settles_equal_eager_sweeps(seed, iterations, mmas_like):
    """Cells that catch up late hold exactly what sweeping every edge each iteration gives."""
    rng = np.random.default_rng(seed)
    n_cells = 14  # walks cover at most 9 of them: some stay untouched to the end
    lazy = Pheromone(n_cells, iterations, 2.0)
    eager = {(i, d): 2.0 for i in range(n_cells) for d in range(8)}
    for _ in range(iterations):
        # deposit on a random walk over a few cells, then settle
        k = int(rng.integers(2, 10))
        walk_cells = rng.choice(n_cells - 4, size=k, replace=False).astype(np.int32)
        walk_moves = rng.integers(0, 8, size=k).astype(np.int8)
        amount = float(rng.uniform(-1, 3))
        lazy.update_walk(walk_cells, walk_moves, k, amount)
        for s in range(k - 1):
            eager[(int(walk_cells[s]), int(walk_moves[s]))] += amount
        keep = float(rng.uniform(0.05, 1.0))
        floor = float(rng.uniform(0.0, 0.5))
        ceiling = float(rng.uniform(2.0, 6.0)) if mmas_like else math.inf
        lazy.settle(keep, floor, ceiling)
        eager = reference.lazy_settles(eager, [(keep, floor, ceiling)])
    assert (lazy.epoch[-4:] == kernel.UNTOUCHED).all()
    got = lazy.current()
    assert max(abs(got[i, d] - t) for (i, d), t in eager.items()) == 0.0


def _walks_on_grid(seed: int):
    """A few arrived walks on a small grid, as kernel buffers and as reference paths."""
    grid = random_grid(seed, size=6, density=0.1)
    moves = grid.neighbours().cells
    tau = np.ones((grid.n_cells, 8))
    # a goal-seeking weight, so most ants arrive
    eta_beta = edge_heuristic(moves, grid.width, grid.n_cells - 1) ** 3
    ants = 8
    buffers = walk_buffers(ants, grid.n_cells, grid.n_cells)
    walk(moves, tau, eta_beta, 1.0, 0, grid.n_cells - 1, ants, grid.n_cells, int(seed_state(seed)[0]), buffers)
    arrived = np.flatnonzero(buffers["status"] == kernel.ARRIVED)
    lengths = np.full(ants, np.inf)
    lengths[arrived] = buffers["n_straight"][arrived] + buffers["n_diagonal"][arrived] * math.sqrt(2)
    walks = Walks(buffers["path_cells"], buffers["path_moves"], buffers["path_len"], lengths, arrived)
    paths = [
        (buffers["path_cells"][k, : buffers["path_len"][k]].tolist(),
         buffers["path_moves"][k, : buffers["path_len"][k] - 1].tolist())
        for k in arrived
    ]
    return grid, walks, paths, lengths[arrived].tolist()


def apply(rule, tau, walks, best, rho, n=1, worse=False):
    """A deposit rule and its settle, as the colony runs them; ``tau`` gets the result."""
    pheromone = Pheromone.from_array(tau, 1)
    rule.update(pheromone, walks, best, rho, n, worse)
    tau[:] = pheromone.current()


def _as_dict(tau: np.ndarray) -> dict:
    return {(i, d): float(tau[i, d]) for i in range(tau.shape[0]) for d in range(8)}


@pytest.mark.parametrize("seed", [1, 2, 3, 4])
def test_all_ants_deposit_equals_formulas_2_3(seed):
    grid, walks, paths, lengths = _walks_on_grid(seed)
    assert paths, "the walk fixture should produce arrivals"
    rng = np.random.default_rng(seed)
    tau = rng.uniform(0.5, 2, (grid.n_cells, 8))
    expected = reference.all_ants_update(_as_dict(tau), paths, lengths, 0.3, 10.0, 1e-6)
    apply(AllAntsDeposit(10.0, 1e-6), tau, walks, None, 0.3)
    got = _as_dict(tau)
    assert max(abs(got[e] - expected[e]) for e in expected) < 1e-12


@pytest.mark.parametrize("seed", [1, 2, 3, 4])
@pytest.mark.parametrize("weaken", [False, True])
def test_high_quality_deposit_equals_formulas_7_9(seed, weaken):
    grid, walks, paths, lengths = _walks_on_grid(seed)
    assert len(paths) >= 3, "the walk fixture should produce several arrivals"
    if weaken:
        assert max(lengths) > sum(lengths) / len(lengths), "formula 9 needs a walk longer than the mean"
    rng = np.random.default_rng(seed)
    tau = rng.uniform(0.5, 2, (grid.n_cells, 8))
    k_best = int(np.argmin(lengths))
    best = BestWalk(np.array(paths[k_best][0], np.int32), np.array(paths[k_best][1], np.int8),
                    len(paths[k_best][0]), lengths[k_best])
    expected = reference.high_quality_update(
        _as_dict(tau), paths, lengths, 0.4, 10.0, 0.7, weaken, paths[k_best], lengths[k_best], 1e-6
    )
    # weaken_after=0 with n=1 makes the rule weaken exactly when asked to
    rule = HighQualityDeposit(10.0, 0.7, weakening=weaken, weaken_after=0, floor=1e-6)
    apply(rule, tau, walks, best, 0.4)
    got = _as_dict(tau)
    assert max(abs(got[e] - expected[e]) for e in expected) < 1e-12
    assert tau.min() >= 1e-6


def test_acs_global_update_touches_only_the_best_walk():
    grid, walks, paths, lengths = _walks_on_grid(2)
    tau = np.full((grid.n_cells, 8), 0.5)
    k_best = int(np.argmin(lengths))
    best = BestWalk(np.array(paths[k_best][0], np.int32), np.array(paths[k_best][1], np.int8),
                    len(paths[k_best][0]), lengths[k_best])
    expected = reference.acs_global_update(_as_dict(tau), paths[k_best], lengths[k_best], 0.1, 10.0)
    apply(ACSDeposit(10.0, 1e-6), tau, walks, best, 0.1)
    got = _as_dict(tau)
    assert max(abs(got[e] - expected[e]) for e in expected) < 1e-12
    changed = {e for e in got if got[e] != 0.5}
    assert changed == set(reference.edges(*paths[k_best]))


@pytest.mark.parametrize("distance", ["goal", "step"])
@pytest.mark.parametrize("directional", [False, True])
@pytest.mark.parametrize("reading", ["interior", "deviation"])
def test_compiled_heuristic_equals_the_numpy_heuristic(distance, directional, reading):
    grid = random_grid(5, size=12, density=0.2)
    moves = grid.neighbours().cells
    goal = grid.index((7, 9))
    out = np.empty((grid.n_cells, 8))
    heuristic = kernel.Heuristic(grid.width, goal, 7.0, distance == "goal", directional, reading == "deviation")
    kernel.fill_eta_beta(moves, heuristic, out)
    eta = edge_heuristic(moves, grid.width, goal, distance=distance, directional=directional,
                         direction_reading=reading)
    np.testing.assert_allclose(out, eta**7.0, rtol=1e-12, atol=0)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_mmas_deposit_equals_its_reference(seed):
    grid, walks, paths, lengths = _walks_on_grid(seed)
    rng = np.random.default_rng(seed)
    tau = rng.uniform(0.05, 2, (grid.n_cells, 8))
    k_best = int(np.argmin(lengths))
    best = BestWalk(np.array(paths[k_best][0], np.int32), np.array(paths[k_best][1], np.int8),
                    len(paths[k_best][0]), lengths[k_best])
    expected = reference.mmas_update(_as_dict(tau), paths, lengths, 0.1, 10.0, lengths[k_best],
                                     len(paths[k_best][1]), 0.05, 1e-6)
    apply(MaxMinDeposit(10.0, 0.1, 0.05, 1e-6), tau, walks, best, 0.1)
    got = _as_dict(tau)
    assert max(abs(got[e] - expected[e]) for e in expected) < 1e-12
    tau_max = 10.0 / (0.1 * lengths[k_best])
    assert tau.max() <= tau_max and tau.min() > 1e-6  # bounded, and the floor lifted to tau_min


@pytest.mark.parametrize("weights", ["ties", "zeros"])
@pytest.mark.parametrize("q0", [0.0, 0.5])
def test_kernel_and_reference_agree_on_ties_and_underflowed_weights(weights, q0):
    # every weight equal (the best move is the first of the ties) or 0 (the choice falls back to
    # uniform); walks start mid-map so cell 0 can be a target like any other
    grid = random_grid(3, size=6, density=0.1)
    moves = grid.neighbours().cells
    tau = np.ones((grid.n_cells, 8))
    eta_beta = np.ones((grid.n_cells, 8)) if weights == "ties" else np.zeros((grid.n_cells, 8))
    start = grid.index((2, 2))
    assert not grid.blocked[2, 2] and not grid.blocked[0, 0]
    ants, max_steps = 12, 40
    buffers = walk_buffers(ants, max_steps, grid.n_cells)
    word = int(seed_state(5)[0])
    walk(moves, tau, eta_beta, 1.0, start, 0, ants, max_steps, word, buffers, q0=q0)
    ref_tau = tau.tolist()  # one pheromone for all ants, as the kernel's
    for k in range(ants):
        twin = reference.ant_stream(word, 1, k)
        if q0 == 0.0:  # the reference's defaults: q0 0, no local update, no backtracking
            cells, taken, status = reference.ant_walk(moves.tolist(), ref_tau, eta_beta.tolist(), 1.0, start, 0,
                                                      max_steps, twin)
        else:
            cells, taken, status = reference.ant_walk(moves.tolist(), ref_tau, eta_beta.tolist(), 1.0, start, 0,
                                                      max_steps, twin, q0=q0)
        n = int(buffers["path_len"][k])
        assert buffers["path_cells"][k, :n].tolist() == cells
        assert STATUS[int(buffers["status"][k])] == status
    assert any(buffers["path_cells"][k, : buffers["path_len"][k]][-1] == 0 for k in range(ants)), "some ant reaches cell 0"


def test_transition_probabilities_with_q0_and_without_weight():
    assert reference.transition_probabilities({0: 1.0, 2: 3.0}) == {0: 0.25, 2: 0.75}
    mixed = reference.transition_probabilities({0: 1.0, 2: 3.0}, q0=0.5)
    assert mixed == pytest.approx({0: 0.5 * 0.25, 2: 0.5 * 0.75 + 0.5})
    # ties: the best move is the first in move order; no weight at all: uniform
    assert reference.transition_probabilities({1: 2.0, 5: 2.0}, q0=0.9) == pytest.approx({1: 0.05 + 0.9, 5: 0.05})
    assert reference.transition_probabilities({3: 0.0, 4: 0.0, 6: 0.0, 7: 0.0}) == {3: 0.25, 4: 0.25, 6: 0.25, 7: 0.25}
    assert sum(reference.transition_probabilities({3: 0.0, 4: 0.0}, q0=0.3).values()) == pytest.approx(1.0)


def test_reference_updates_at_their_defaults_and_edges():
    assert reference.adaptive_rho(30, 0.6, 20, 60, 80) == pytest.approx(0.6**30)  # the printed stage 2
    tau = {(0, 2): 0.5, (1, 2): 0.5, (2, 2): 1e-7}
    # no arrived walk: evaporation and the floor (1e-6 by default) only
    assert reference.high_quality_update(tau, [], [], 0.4, 10.0, 0.7, True) == pytest.approx(
        {(0, 2): 0.3, (1, 2): 0.3, (2, 2): 1e-6})
    one = reference.high_quality_update(tau, [([0, 1], [2])], [1.0], 0.4, 10.0, 0.7, False)
    assert one == pytest.approx({(0, 2): 0.3 + 0.4 * 10.0, (1, 2): 0.3, (2, 2): 1e-6})
    # MMAS with a one-move best walk: p_best ** (1 / 1)
    bounded = reference.mmas_update(tau, [([0, 1], [2])], [1.0], 0.1, 10.0, 1.0, 1, 0.5, 1e-6)
    tau_max = 10.0 / (0.1 * 1.0)
    tau_min = tau_max * (1 - 0.5) / (3 * 0.5)
    assert bounded == pytest.approx({(0, 2): tau_min, (1, 2): tau_min, (2, 2): tau_min})  # 10.45 lifted to tau_min


def test_one_reference_step_at_its_default_q0_draws_formula_1():
    moves = random_grid(3, size=6, density=0.0).neighbours().cells.tolist()
    weight = lambda cell, d: float(d + 1)  # noqa: E731
    a, b = reference.XorShift64Star(99), reference.XorShift64Star(99)
    steps = [reference.ant_step(moves, weight, 14, {14}, a) for _ in range(50)]
    assert steps == [reference.ant_step(moves, weight, 14, {14}, b, q0=0.0) for _ in range(50)]
    assert len(set(steps)) > 2  # a draw, not the best move every time
