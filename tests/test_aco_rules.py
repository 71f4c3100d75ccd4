"""The colony's rules as a run shows them: rho over the iterations, formula 9's triggers, deposit sets.

Each test watches a whole run (its history and, through ``on_iteration``, the pheromone
after every update) or one update's effect on the pheromone, and checks it against the
paper's rule written out here, not against the implementation's own helpers.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import antpath
from antpath.aco import reference
from antpath.aco.heuristic import edge_heuristic
from antpath.aco.pheromone import Pheromone
from antpath.aco.presets import PRESETS, TIACO_IMPROVEMENTS
from antpath.aco.rules import BestWalk, HighQualityDeposit, Walks
from antpath.grid import GridMap, move_between
from antpath.metrics import path_length


def stagnation_and_worse(history: dict) -> tuple[list[int], list[bool]]:
    """Per iteration: iterations since the best so far last improved, and "iteration best worse than it"."""
    stagnant, worse, count, before = [], [], 0, math.inf
    for best, so_far, arrived in zip(history["best"], history["best_so_far"], history["arrived"]):
        count = 0 if so_far < before else count + 1
        stagnant.append(count)
        worse.append(arrived > 0 and best > so_far)
        before = so_far
    return stagnant, worse


def formula_6_schedule(history: dict, rho0, n_ta, n_tb, n_max, stagnation_a, stagnation_b) -> list[float]:
    """rho per iteration by formula 6 and its triggers (NOTES 3.2), read off the run's own lengths."""
    stagnant, worse = stagnation_and_worse(history)
    rho, out = rho0, []
    for n in range(1, len(stagnant) + 1):
        s, w = stagnant[n - 1], worse[n - 1]
        if n <= n_ta:
            rho = rho0
        elif n <= n_tb:
            if s >= stagnation_a:
                rho = rho0**n
        elif s >= stagnation_b or w:
            rho = rho0 ** ((n_max - n + 1) / n_max)
        out.append(rho)
    return out


SCHEDULE = dict(n_ta=3, n_tb=10, iterations=20, stagnation_a=2, stagnation_b=3)


@pytest.mark.parametrize("seed", [3, 5])
def test_rho_over_a_run_follows_formula_6_and_its_triggers(seed):
    grid = antpath.load_map("demo20")
    r = antpath.plan(grid, algorithm="tiaco", seed=seed, ants=8, **SCHEDULE)
    stagnant, worse = stagnation_and_worse(r.history)
    n_ta, n_tb = SCHEDULE["n_ta"], SCHEDULE["n_tb"]
    # the run must exercise every trigger: a reset of the stagnation count in stage 2 or 3,
    # a stage-3 iteration that only "worse" triggers, and one that neither triggers
    assert any(stagnant[n - 1] == 0 for n in range(n_ta + 2, SCHEDULE["iterations"] + 1))
    assert any(worse[n - 1] and stagnant[n - 1] < 3 for n in range(n_tb + 1, 21))
    assert any(stagnant[n - 1] < 2 for n in range(n_ta + 1, n_tb + 1))
    expected = formula_6_schedule(r.history, 0.6, n_ta, n_tb, SCHEDULE["iterations"], 2, 3)
    assert r.history["rho"] == pytest.approx(expected, rel=1e-12)


def test_fixed_evaporation_keeps_rho0_over_the_run():
    r = antpath.plan(antpath.load_map("demo20"), algorithm="tiaco", seed=3, ants=8, evaporation="fixed", rho=0.3,
                     **SCHEDULE)
    assert r.history["rho"] == [0.3] * SCHEDULE["iterations"]


def watch(grid, start, goal, preset, **kwargs):
    """A run and the pheromone before (Table 1's tau_0; not the automatic one of acs and mmas) and after every update."""
    snapshots, rhos = [], []

    def record(view):
        snapshots.append(view.pheromone.copy())
        rhos.append(view.rho)

    r = antpath.plan(grid, start, goal, algorithm=preset, on_iteration=record, **kwargs)
    tau0 = np.full_like(snapshots[0], r.parameters["initial_pheromone"])
    return r, [tau0, *snapshots], rhos


def weakened_iterations(snapshots, rhos) -> list[bool]:
    """Per iteration: did some edge end below (1 - rho) tau, i.e. get a negative deposit (formula 9)?

    Without weakening every deposit is >= 0, so each edge holds at least (1 - rho) times
    what it held (the floor only raises it).
    """
    return [bool((after < (1.0 - rho) * before).any()) for before, after, rho in zip(snapshots, snapshots[1:], rhos)]


@pytest.mark.parametrize("weaken_after", [0, 5])
def test_formula_9_applies_after_weaken_after_or_on_a_worse_iteration(weaken_after):
    grid = antpath.load_map("demo20")
    # 10 iterations: the walks still differ in length, so some walk is longer than the mean
    r, snapshots, rhos = watch(grid, None, None, "tiaco", seed=5, ants=12, iterations=10, n_ta=2, n_tb=8,
                               weaken_after=weaken_after)
    after = weaken_after or 8  # 0 means n_tb
    _, worse = stagnation_and_worse(r.history)
    expected = [n > after or worse[n - 1] for n in range(1, 11)]
    # the run holds every case: early and worse, early and not worse, late and not worse
    assert any(worse[n - 1] for n in range(1, after + 1))
    assert any(not worse[n - 1] for n in range(1, after + 1))
    assert any(not worse[n - 1] for n in range(after + 1, 11))
    assert weakened_iterations(snapshots, rhos) == expected


def test_without_weakening_no_edge_ever_loses_more_than_evaporation():
    r, snapshots, rhos = watch(antpath.load_map("demo20"), None, None, "tiaco", seed=4, ants=12, iterations=14,
                               n_ta=2, n_tb=8, weakening=False)
    assert any(stagnation_and_worse(r.history)[1])
    assert not any(weakened_iterations(snapshots, rhos))


# -- one update: formula 9's trigger "the iteration's best is worse than the best so far" --
def three_walks():
    """Three arrived walks on disjoint edges of a 12-cell strip: lengths 3, 5, 4 (mean 4, only the 5 is longer)."""
    cells = np.array([[0, 1, 2, 3, 0, 0], [4, 5, 6, 7, 8, 9], [10, 11, 0, 0, 0, 0]], np.int32)
    moves = np.array([[2, 2, 2, 0, 0, 0], [2, 2, 2, 2, 2, 0], [2, 0, 0, 0, 0, 0]], np.int8)
    steps = np.array([4, 6, 2], np.int64)
    lengths = np.array([3.0, 5.0, 4.0])
    walks = Walks(cells, moves, steps, lengths, np.arange(3))
    paths = [(cells[k, : steps[k]].tolist(), moves[k, : steps[k] - 1].tolist()) for k in range(3)]
    return walks, paths, lengths.tolist()


@pytest.mark.parametrize("n, worse, weakening, weakened", [
    (3, False, True, False),  # early and not worse: formula 8 only
    (3, True, True, True),  # early but worse: formula 9
    (61, False, True, True),  # after weaken_after: formula 9
    (61, True, False, False),  # weakening switched off: never
])
def test_one_high_quality_update_weakens_exactly_when_triggered(n, worse, weakening, weakened):
    walks, paths, lengths = three_walks()
    best = BestWalk(walks.cells[0, :4].copy(), walks.moves[0, :4].copy(), 4, 3.0)
    tau = Pheromone.from_array(np.full((12, 8), 2.0), 1)
    HighQualityDeposit(10.0, 0.7, weakening=weakening, weaken_after=60, floor=1e-6).update(
        tau, walks, best, 0.4, n, worse)
    got = tau.current()
    before = {(i, d): 2.0 for i in range(12) for d in range(8)}
    expected = reference.high_quality_update(before, paths, lengths, 0.4, 10.0, 0.7, weakened, paths[0], 3.0, 1e-6)
    assert max(abs(got[e] - t) for e, t in expected.items()) < 1e-12
    long_walk_edges = reference.edges(*paths[1])
    assert all((got[e] < 0.6 * 2.0) == weakened for e in long_walk_edges)


# -- deadlocked ants: counted, and left out of the update --------------------------------
def stub_corridor() -> GridMap:
    """A corridor (1, 0) -> (1, 6) with a one-cell-wide dead-end stub (2, 3), (3, 3) off its middle.

    An ant that turns into the stub cannot come back (its entrance is taboo): it deadlocks
    at (3, 3). Only deadlocked ants ever walk the stub's two edges.
    """
    blocked = np.ones((5, 7), dtype=bool)
    blocked[1, :] = False
    blocked[2:4, 3] = False
    return GridMap(blocked)


@pytest.mark.parametrize("preset", ["aco", "tiaco", "mmas"])
def test_deadlocked_ants_are_counted_and_left_out_of_the_update(preset):
    grid = stub_corridor()
    r, snapshots, _ = watch(grid, (1, 0), (1, 6), preset, seed=0, ants=20, iterations=5, beta=0.0)
    assert all(a + d == 20 for a, d in zip(r.history["arrived"], r.history["deadlocked"]))
    assert r.history["deadlocked"][0] > 0 and all(a > 0 for a in r.history["arrived"])
    tau = r.pheromone
    stub = [(grid.index((1, 3)), move_between((1, 3), (2, 3))), (grid.index((2, 3)), move_between((2, 3), (3, 3)))]
    corridor = [(grid.index((1, c)), move_between((1, c), (1, c + 1))) for c in range(6)]
    # no ant moves north out of (1, 3) (a wall): that edge only evaporates; so must the stub's
    untouched = tau[grid.index((1, 3)), 0]
    assert [tau[e] for e in stub] == [untouched, untouched]
    assert all(tau[e] > untouched for e in corridor)  # the arrived ants did deposit
    for after in snapshots[1:]:  # after every iteration's update, not only at the end
        assert [after[e] for e in stub] == [after[grid.index((1, 3)), 0]] * 2


# -- the ablation switches: each turns off one rule, as the run shows it --------------------
def greedy_walk(grid: GridMap, start, goal, directional: bool, reading: str = "interior") -> list:
    """The walk of an ant that always takes the move of largest eta (q0 = 1 on uniform tau)."""
    moves = grid.neighbours().cells
    eta = edge_heuristic(moves, grid.width, grid.index(goal), directional=directional, direction_reading=reading)
    cell, seen, walk = grid.index(start), {grid.index(start)}, [start]
    while cell != grid.index(goal):
        allowed = [d for d in range(8) if moves[cell, d] >= 0 and moves[cell, d] not in seen]
        d = max(allowed, key=lambda d: (eta[cell, d], -d))
        cell = int(moves[cell, d])
        seen.add(cell)
        walk.append(grid.cell(cell))
    return walk


def first_update(grid, start, goal, **change):
    """Iteration 1 of one greedy ant: its walk, the pheromone it left, and the run's rho series."""
    r, snapshots, _ = watch(grid, start, goal, "tiaco", seed=0, ants=1, iterations=12, q0=1.0, n_ta=2, n_tb=6,
                            stagnation_a=1, stagnation_b=1, **change)
    return r, snapshots[1]


def test_tiaco_ablation_switches_change_one_rule_each():
    grid = GridMap(np.zeros((6, 9), dtype=bool))
    start, goal = (0, 0), (5, 3)
    directional, plain = greedy_walk(grid, start, goal, True), greedy_walk(grid, start, goal, False)
    assert directional != plain, "the map must tell the two heuristics apart"
    runs = {name: first_update(grid, start, goal, **change) for name, change in TIACO_IMPROVEMENTS.items()}
    runs["tiaco"] = first_update(grid, start, goal)
    for name, (r, tau) in runs.items():
        heuristic_on = name != "directional"
        walk = directional if heuristic_on else plain
        assert r.history["best"][0] == pytest.approx(path_length(walk)), name
        # the deposit on the walk: rho * Q / L (formula 7, one ant of rank 1) or Q / L (formula 3)
        edge = (grid.index(walk[0]), move_between(walk[0], walk[1]))
        gained = tau[edge] - 0.4 * 8.0
        q_over_l = 10.0 / r.history["best"][0]
        assert gained == pytest.approx(q_over_l if name == "high_quality" else 0.6 * q_over_l, rel=1e-9), name
        # evaporation: rho0 throughout, or formula 6's schedule
        adaptive = name != "adaptive_rho"
        assert (len(set(r.history["rho"])) > 1) == adaptive, name
        if adaptive:
            assert r.history["rho"] == pytest.approx(formula_6_schedule(r.history, 0.6, 2, 6, 12, 1, 1)), name
    assert PRESETS["tiaco"].directional


# -- the run's wiring: what run_colony builds from a config and a move rule ----------------
def test_rho_over_a_run_of_one_ant_follows_formula_6():
    # one ant: an iteration with one arrival can be "worse", and stage 3 then moves rho
    r = antpath.plan(antpath.load_map("demo20"), algorithm="tiaco", seed=2, ants=1, n_ta=2, n_tb=6, iterations=20,
                     stagnation_a=2, stagnation_b=50)
    _, worse = stagnation_and_worse(r.history)
    assert any(worse[n - 1] for n in range(7, 21)), "a stage-3 iteration triggered by 'worse' alone"
    assert r.history["rho"] == pytest.approx(formula_6_schedule(r.history, 0.6, 2, 6, 20, 2, 50), rel=1e-12)


def test_iterations_without_arrivals_count_as_stagnant_and_never_as_worse():
    # one ant on the stub corridor deadlocks half the time; every arrived walk has the same length
    grid = stub_corridor()
    r = antpath.plan(grid, (1, 0), (1, 6), algorithm="tiaco", seed=5, ants=1, beta=0.0, n_ta=1, n_tb=8,
                     iterations=24, stagnation_a=3, stagnation_b=50)
    arrived = r.history["arrived"]
    assert arrived[:2] == [0, 0], "the run must start with two iterations without an arrival"
    assert 0 in arrived[8:] and 1 in arrived[8:]
    assert r.history["rho"] == pytest.approx(formula_6_schedule(r.history, 0.6, 1, 8, 24, 3, 50), rel=1e-12)


def test_run_colony_applies_overrides_and_checks_the_seed():
    from antpath.aco.colony import run_colony

    grid = antpath.load_map("demo20")
    r = run_colony(grid, (0, 0), (19, 19), PRESETS["aco"], seed=1, iterations=3, ants=4)
    assert len(r.history["arrived"]) == 3 and max(r.history["arrived"]) <= 4 and r.parameters["ants"] == 4
    for seed in (-1, True, 1.5, "1"):
        with pytest.raises(antpath.InvalidParameter, match="seed must be a non-negative whole number"):
            run_colony(grid, (0, 0), (19, 19), PRESETS["aco"], seed=seed)


@pytest.mark.parametrize("preset", ["aco", "tiaco", "acs"])
def test_a_colony_already_at_the_goal_reports_every_iteration(preset):
    grid = GridMap(np.zeros((4, 4), dtype=bool), resolution=0.5)
    r = antpath.plan(grid, (2, 1), (2, 1), algorithm=preset, seed=7, ants=6, iterations=5)
    assert r.found and r.path == [(2, 1)] and r.length == 0.0 and r.turns == 0 and r.seed == 7
    assert r.algorithm == preset and r.first_best_iteration == 1 and r.resolution == 0.5
    assert r.parameters["ants"] == 6 and r.seconds >= 0
    assert r.history == {"best": [0.0] * 5, "best_so_far": [0.0] * 5, "mean": [0.0] * 5,
                         "rho": [PRESETS[preset].rho] * 5, "arrived": [6] * 5, "deadlocked": [0] * 5,
                         "steps": [0] * 5, "retreats": [0] * 5}


def test_tau0_is_table_1_or_the_automatic_value():
    grid = GridMap(np.zeros((30, 30), dtype=bool))
    # ACS: Q / (n_free * L_est), L_est = the octile distance start-goal; an edge no ant touched keeps it
    acs = antpath.plan(grid, algorithm="acs", seed=0, ants=1, iterations=1)
    assert acs.pheromone[grid.index((0, 29)), 4] == pytest.approx(10.0 / (900 * 29 * math.sqrt(2)), rel=1e-12)
    # Table 1's tau_0 (any positive value, also under 1) is taken as given
    aco = antpath.plan(grid, algorithm="aco", seed=0, ants=1, iterations=1, initial_pheromone=0.5)
    assert aco.pheromone[grid.index((0, 29)), 4] == pytest.approx(0.5 * 0.4, rel=1e-12)
    # MMAS: tau_0 = Q / (rho * L_est); an untouched edge evaporates once, inside [tau_min, tau_max]
    mmas = antpath.plan(grid, algorithm="mmas", seed=0, ants=1, iterations=1)
    tau_max = 10.0 / (0.1 * mmas.length)
    root = 0.05 ** (1.0 / (len(mmas.path) - 1))
    tau_min = tau_max * (1 - root) / (3 * root)
    expected = min(max(0.9 * 10.0 / (0.1 * 29 * math.sqrt(2)), tau_min), tau_max)
    assert mmas.pheromone[grid.index((0, 29)), 4] == pytest.approx(expected, rel=1e-12)


def test_the_move_rule_reaches_the_colony():
    from antpath.aco.colony import run_colony

    # the only way from (0, 0) to (1, 1) cuts the corner between two blocked cells
    pinch = GridMap(np.array([[0, 1], [1, 0]], dtype=bool))
    assert not run_colony(pinch, (0, 0), (1, 1), PRESETS["aco"], seed=0, iterations=2).found  # default: no cutting
    cut = run_colony(pinch, (0, 0), (1, 1), PRESETS["aco"], seed=0, iterations=2, rule={"corner_cutting": True})
    assert cut.found and cut.length == pytest.approx(math.sqrt(2))
    room = GridMap(np.zeros((5, 5), dtype=bool))
    four = run_colony(room, (0, 0), (4, 4), PRESETS["aco"], seed=0, iterations=3, rule={"connectivity": 4})
    assert four.found and all(abs(a[0] - b[0]) + abs(a[1] - b[1]) == 1 for a, b in zip(four.path, four.path[1:]))
    eight = run_colony(room, (0, 0), (4, 4), PRESETS["aco"], seed=0, iterations=3)
    assert any(a[0] != b[0] and a[1] != b[1] for a, b in zip(eight.path, eight.path[1:]))


@pytest.mark.parametrize("reading", ["interior", "deviation"])
def test_the_direction_reading_reaches_the_heuristic(reading):
    grid = GridMap(np.zeros((6, 9), dtype=bool))
    start, goal = (0, 0), (5, 3)
    expected = greedy_walk(grid, start, goal, True, reading)
    other = greedy_walk(grid, start, goal, True, {"interior": "deviation", "deviation": "interior"}[reading])
    assert expected != other, "the map must tell the two readings apart"
    r = antpath.plan(grid, start, goal, algorithm="tiaco", seed=0, ants=1, iterations=1, q0=1.0,
                     direction_reading=reading)
    assert r.path == expected


def test_acs_local_update_pulls_walked_edges_back_to_tau0():
    grid = GridMap(np.zeros((6, 9), dtype=bool))
    start, goal = (0, 0), (5, 3)
    walk = greedy_walk(grid, start, goal, False)
    r, snapshots, rhos = watch(grid, start, goal, "acs", seed=0, ants=1, iterations=2, q0=1.0)
    assert r.path == walk
    tau0 = 10.0 / (54 * (2 + 3 * math.sqrt(2)))  # Q / (n_free * octile distance), ACS's automatic tau_0
    assert snapshots[1][grid.index((0, 8)), 4] == pytest.approx(tau0, rel=1e-12)  # an edge no ant walked
    gain = 0.1 * 10.0 / r.length
    edges = [(grid.index(a), move_between(a, b)) for a, b in zip(walk, walk[1:])]
    # iteration 1: the local update (tau0 -> tau0) leaves tau0, then the global one
    after_1 = 0.9 * tau0 + gain
    assert all(snapshots[1][e] == pytest.approx(after_1, rel=1e-12) for e in edges)
    # iteration 2: the same greedy walk; local update 0.9 tau + 0.1 tau0, then the global one
    after_2 = 0.9 * (0.9 * after_1 + 0.1 * tau0) + gain
    assert all(snapshots[2][e] == pytest.approx(after_2, rel=1e-12) for e in edges)


@pytest.mark.parametrize("backtrack", [False, True])
def test_history_counts_moves_retreats_and_the_mean_of_arrived_walks(backtrack):
    # one ant on the stub corridor: it walks 6 moves to the goal, or 5 into the stub and sticks;
    # backtracking out of the stub costs 2 retreats, each undoing a move: 6 + 2 x 2 = 10 moves
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no mean of an empty array (numpy's RuntimeWarning)
        r = antpath.plan(stub_corridor(), (1, 0), (1, 6), algorithm="aco", seed=3, ants=1, beta=0.0, iterations=12,
                         backtrack=backtrack)
    h = r.history
    for arrived, steps, retreats, mean, best in zip(h["arrived"], h["steps"], h["retreats"], h["mean"], h["best"]):
        if arrived:
            assert mean == best == 6.0
            assert (steps, retreats) in ({(6, 0), (10, 2)} if backtrack else {(6, 0)})
        else:
            assert math.isnan(mean) and (steps, retreats) == (5, 0)
    assert (2 in h["retreats"]) if backtrack else (0 in h["arrived"])


def test_run_colony_result_names_its_run():
    import time

    from antpath.aco.colony import run_colony

    grid = GridMap(np.zeros((8, 8), dtype=bool), resolution=0.25)
    for start, goal in (((0, 0), (7, 7)), ((3, 3), (3, 3))):  # a walk, and start at the goal
        t0 = time.perf_counter()
        r = run_colony(grid, start, goal, PRESETS["tiaco"], seed=11, ants=5, iterations=3)
        wall = time.perf_counter() - t0
        assert r.algorithm == "tiaco" and r.seed == 11 and r.resolution == 0.25 and r.found
        assert 0 <= r.seconds <= wall  # the run's own time, within the call's
    lost = run_colony(grid, (0, 0), (7, 7), PRESETS["aco"], seed=1, ants=3, iterations=2, max_steps=3)
    assert not lost.found and lost.path == [] and lost.length == math.inf and lost.turns == 0
    assert lost.first_best_iteration is None


def test_memory_guard_counts_cells_and_walk_slots(monkeypatch):
    import antpath.memory
    from antpath.aco.colony import check_memory, run_colony

    assert check_memory(10, 2, 3) == 10 * 850 + 2 * (3 + 1) * 5
    # 100 x 100 open cells, 50 ants: 10000 x 850 + 50 x 10001 x 5 = 11.0 MB; allow 10 MB
    monkeypatch.setattr(antpath.memory, "memory_budget", lambda: 10e6)
    grid = GridMap(np.zeros((100, 100), dtype=bool))
    for goal in ((99, 99), (0, 0)):  # the guard holds also when start is the goal
        with pytest.raises(antpath.MapTooLarge) as err:
            run_colony(grid, (0, 0), goal, PRESETS["aco"], seed=0)
        message = str(err.value)
        assert "10000 cells x 850 bytes + 50 ants x 10001 walk slots x 5 bytes" in message
        assert f"about {11_000_050 / 2**30:.1f} GiB" in message
    # a walk bound shrinks the walk buffers: 8.5 MB + 50 x 11 x 5 fits
    assert run_colony(grid, (0, 0), (0, 0), PRESETS["aco"], seed=0, max_steps=10).found
    # every thread beyond the first keeps its own taboo stamps: 4 bytes per cell each
    assert check_memory(10, 2, 3, walkers=3) == 10 * (850 + 2 * 4) + 2 * (3 + 1) * 5
    monkeypatch.setattr(antpath.memory, "memory_budget", lambda: 8.55e6)  # room for one walker, not four
    assert run_colony(grid, (0, 0), (0, 5), PRESETS["aco"], seed=0, max_steps=10, threads=1, ants=5).found
    with pytest.raises(antpath.MapTooLarge, match="10000 cells x 862 bytes"):
        run_colony(grid, (0, 0), (0, 5), PRESETS["aco"], seed=0, max_steps=10, threads=4, ants=5)


@pytest.mark.parametrize("preset", ["aco", "tiaco", "mmas"])
def test_a_walk_that_arrives_on_its_last_allowed_step_is_kept_whole(preset):
    # a 1x6 corridor: the only walk has 5 moves (6 cells), exactly max_steps = 5
    grid = GridMap(np.zeros((1, 6), dtype=bool))
    r = antpath.plan(grid, (0, 0), (0, 5), algorithm=preset, seed=0, ants=4, iterations=3, max_steps=5)
    assert r.found and r.path == [(0, c) for c in range(6)] and r.length == 5.0
    east = [r.pheromone[c, 2] for c in range(5)]
    assert east == [east[0]] * 5  # every ant walked every edge: one amount on each
    assert not antpath.plan(grid, (0, 0), (0, 5), algorithm=preset, seed=0, ants=4, iterations=3, max_steps=4).found


def test_kernels_load_once_and_say_how_long_it_took(monkeypatch):
    import time

    from antpath import warmup
    from antpath.aco import colony

    monkeypatch.setattr(warmup, "WARM", set())
    t0 = time.perf_counter()
    first = colony.ensure_compiled()
    assert 0 < first <= time.perf_counter() - t0
    assert colony.ensure_compiled() == 0.0  # once per process
    assert antpath.plan(antpath.load_map("demo20"), algorithm="aco", seed=0, iterations=2).compile_seconds == 0.0


@pytest.mark.parametrize("preset", ["aco", "tiaco", "acs"])  # mmas: its own tau_min bounds it (below)
def test_no_edge_ends_an_iteration_below_the_floor(preset):
    # a floor above what evaporation (aco, tiaco) or the automatic tau_0 (acs: Q / (n_free L) = 2.7e-4) gives
    grid = GridMap(np.zeros((30, 30), dtype=bool))
    floor = 1.0 if preset in ("aco", "tiaco") else 1e-2
    r, snapshots, _ = watch(grid, None, None, preset, seed=0, ants=3, iterations=8, tau_floor=floor)
    for tau in snapshots[1:]:
        assert np.isfinite(tau).all() and tau.min() >= floor
    assert (snapshots[-1] == floor).any()  # the floor is reached, not only respected


def test_mmas_evaporates_before_any_ant_arrives_and_bounds_a_one_move_walk():
    # iteration 1: the one ant deadlocks in the stub; an untouched edge keeps 0.9 tau_0
    r, snapshots, _ = watch(stub_corridor(), (1, 0), (1, 6), "mmas", seed=5, ants=1, beta=0.0, iterations=3)
    assert r.history["arrived"][0] == 0
    tau0 = 10.0 / (0.1 * 6.0)  # Q / (rho * octile distance)
    assert snapshots[1][0, 0] == pytest.approx(0.9 * tau0, rel=1e-12)
    # the floor holds before any arrival too
    _, floored, _ = watch(stub_corridor(), (1, 0), (1, 6), "mmas", seed=5, ants=1, beta=0.0, iterations=1,
                          tau_floor=1000.0)
    assert (floored[1] == 1000.0).all()
    # a one-move map: tau_max = Q / (rho L) = 100, tau_min = tau_max (1 - p) / (3 p) with p = p_best ** (1 / 1)
    pair = antpath.plan(GridMap(np.zeros((1, 2), dtype=bool)), algorithm="mmas", seed=0, ants=2, iterations=15,
                        p_best=0.5)
    assert pair.pheromone[0, 0] == pytest.approx(100.0 * 0.5 / 1.5, rel=1e-12)  # evaporated down to tau_min


def test_a_fresh_schedule_asked_late_without_a_trigger_gives_rho0():
    from antpath.aco.rules import AdaptiveEvaporation

    assert AdaptiveEvaporation(0.6, 2, 4, 6, 3, 3).rho(5, stagnant=0, worse=False) == 0.6


def test_acs_tau0_on_adjacent_cells_uses_their_distance_1():
    pair = antpath.plan(GridMap(np.zeros((1, 2), dtype=bool)), algorithm="acs", seed=0, ants=1, iterations=1)
    assert pair.pheromone[0, 0] == pytest.approx(10.0 / (2 * 1.0), rel=1e-12)  # Q / (n_free * 1): north, never walked


def test_directional_factor_is_a_float_for_a_number_and_an_array_for_an_array():
    from antpath.aco.heuristic import directional_factor

    assert type(directional_factor(90.0)) is float and directional_factor(90) == 4.0
    phi = directional_factor(np.array([90.0, 180.0, 0.0]))
    assert isinstance(phi, np.ndarray) and phi.tolist() == [4.0, 2.0, 360.0 / 1e-3]
