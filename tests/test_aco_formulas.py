"""The paper's formulas on hand-sized cases, computed by hand beside the code."""

from __future__ import annotations

import math

import numpy as np
import pytest

from antpath.aco import kernel, reference
from antpath.aco.colony import seed_state
from antpath.aco.heuristic import (
    GOAL_DISTANCE_FLOOR,
    PHI_AT_GOAL,
    THETA_FLOOR_DEG,
    candidate_angle,
    edge_heuristic,
)
from antpath.aco.pheromone import Pheromone
from antpath.aco.rules import AdaptiveEvaporation, HighQualityDeposit, rank_weights
from antpath.grid import GridMap

# a 5x5 open room, goal at the bottom-right corner (4, 4)
ROOM = GridMap(np.zeros((5, 5), dtype=bool))
GOAL = (4, 4)
N, NE, E, SE, S, SW, W, NW = range(8)


def eta_tiaco():
    return edge_heuristic(ROOM.neighbours().cells, 5, ROOM.index(GOAL), directional=True)


def by_hand_eta(i, j, goal=GOAL):
    """Formulas 4-5 by hand: eta = 1/(d + phi), d = |j E|, theta at j between j->i and j->E."""
    if j == goal:
        return 1.0 / (0.0 + 0.1)
    back = (i[0] - j[0], i[1] - j[1])
    ahead = (goal[0] - j[0], goal[1] - j[1])
    cos = (back[0] * ahead[0] + back[1] * ahead[1]) / (math.hypot(*back) * math.hypot(*ahead))
    theta = math.degrees(math.acos(max(-1.0, min(1.0, cos))))
    # acos near 1 returns ~1e-6 degrees for a true 0: treat that as 0, floored
    phi = 360.0 / theta if theta > 1e-2 else 360.0 / THETA_FLOOR_DEG
    return 1.0 / (math.hypot(*ahead) + phi)


def test_directional_heuristic_equals_formulas_4_5_on_every_edge():
    eta = eta_tiaco()
    moves = ROOM.neighbours().cells
    for i in range(ROOM.n_cells):
        for d in range(8):
            j = moves[i, d]
            if j < 0:
                assert eta[i, d] == 0
                continue
            expected = by_hand_eta(ROOM.cell(i), ROOM.cell(j))
            assert eta[i, d] == pytest.approx(expected, rel=1e-6), (ROOM.cell(i), d)  # acos loses digits near 180


def test_heading_straight_for_the_goal_gives_phi_2():
    # from (1,1) SE to (2,2): i, j, E on a line with j between, theta = 180, phi = 2
    eta = eta_tiaco()
    d = math.hypot(2, 2)
    assert eta[ROOM.index((1, 1)), SE] == pytest.approx(1 / (d + 2))
    # moving straight away from the goal, (2,2) NW to (1,1): true 0 degrees, tiny but positive
    away = eta[ROOM.index((2, 2)), NW]
    assert 0 < away < 1e-4
    assert away == pytest.approx(1 / (math.hypot(3, 3) + 360 / THETA_FLOOR_DEG))


def test_candidate_is_the_goal_gets_phi_0_1():
    eta = eta_tiaco()
    assert eta[ROOM.index((3, 3)), SE] == pytest.approx(1 / PHI_AT_GOAL)
    assert eta[ROOM.index((3, 4)), S] == pytest.approx(1 / PHI_AT_GOAL)


def test_deviation_reading_is_the_supplement():
    i, j, goal = (1, 1), (1, 2), (4, 4)
    interior = candidate_angle(i, j, goal)
    deviation = candidate_angle(i, j, goal, "deviation")
    assert interior + deviation == pytest.approx(180.0)
    # j -> i points west, j -> E points (3, 2): the angle between them by hand
    assert interior == pytest.approx(math.degrees(math.acos(-2 / math.hypot(3, 2))))


def test_basic_heuristics():
    moves = ROOM.neighbours().cells
    goal_eta = edge_heuristic(moves, 5, ROOM.index(GOAL))
    assert goal_eta[ROOM.index((0, 0)), E] == pytest.approx(1 / math.hypot(4, 3))
    assert goal_eta[ROOM.index((3, 3)), SE] == pytest.approx(1 / GOAL_DISTANCE_FLOOR)
    step_eta = edge_heuristic(moves, 5, ROOM.index(GOAL), distance="step")
    assert step_eta[ROOM.index((2, 2)), E] == pytest.approx(1.0)
    assert step_eta[ROOM.index((2, 2)), SE] == pytest.approx(1 / math.sqrt(2))


# -- formula 1: one step's transition probabilities -----------------------------------
def empirical_step(moves, weight, cell, visited, q0, draws=20000, seed=3):
    """The compiled kernel's choice frequencies for one step from ``cell``: ``draws`` one-step walks.

    ``weight[c][d]`` is tau**alpha * eta**beta of each edge (given as tau, with eta**beta = 1);
    the cells in ``visited`` are taboo (their moves taken out of the table, as the kernel's
    taboo list would). Each ant stops after one move (``max_steps = 1``).
    """
    table = np.array(moves, dtype=np.int32)
    for d in range(8):
        if table[cell, d] in visited and table[cell, d] != cell:
            table[cell, d] = -1
    tau = np.array(weight, dtype=float)
    n_cells = table.shape[0]
    out = kernel.WalkBuffers(
        np.zeros((draws, 2), np.int32), np.zeros((draws, 2), np.int8), np.zeros(draws, np.int64),
        np.zeros(draws, np.int64), np.zeros(draws, np.int64), np.zeros(draws, np.int8), np.zeros(draws, np.int64),
        np.zeros((1, n_cells), np.int32), np.zeros(draws), np.zeros(draws, np.int64),
    )
    current = np.full(n_cells, kernel.FIRST_EPOCH, np.int64)
    lazy = kernel.LazyTau(tau, current, np.array([[1.0, -math.inf, math.inf, 0.0]] * 2), kernel.FIRST_EPOCH)
    rule = kernel.WalkRule(1.0, float(q0), False, 0.0, 0.0, 1)
    walk_map = kernel.WalkMap(table, np.ones_like(tau), np.ones(n_cells, np.uint8),
                              kernel.Heuristic(1, 0, 1.0, True, False, False))  # every row ready: never evaluated
    kernel.construct_walks(walk_map, lazy, rule, cell, -1, draws, np.uint64(seed_state(seed)[0]), 1, out)
    assert (out.length == 2).all(), "every ant takes exactly one step"
    return np.bincount(out.moves[:, 0], minlength=8) / draws


def formula_1_by_hand(weight, cell, allowed):
    total = sum(weight[cell][d] for d in allowed)
    return {d: weight[cell][d] / total for d in allowed}


def test_one_step_probabilities_equal_formula_1():
    moves = ROOM.neighbours().cells.tolist()
    eta = eta_tiaco()
    tau = np.full_like(eta, 8.0)
    tau[ROOM.index((2, 2)), E] = 20.0  # some learnt pheromone
    weight = (tau * eta**7).tolist()
    cell = ROOM.index((2, 2))
    visited = {ROOM.index((1, 1)), cell}  # came from NW
    allowed = [d for d in range(8) if moves[cell][d] not in visited]
    assert NW not in allowed and len(allowed) == 7
    by_hand = formula_1_by_hand(weight, cell, allowed)
    assert reference.transition_probabilities({d: weight[cell][d] for d in allowed}) == pytest.approx(by_hand)
    freq = empirical_step(moves, weight, cell, visited, q0=0.0)
    for d in allowed:
        assert freq[d] == pytest.approx(by_hand[d], abs=0.015)
    assert freq[NW] == 0


def test_one_move_left_is_taken_with_probability_one():
    # a corridor cell whose only unvisited neighbour is straight away from the goal
    blocked = np.ones((3, 5), dtype=bool)
    blocked[1, :] = False
    grid = GridMap(blocked)
    moves = grid.neighbours().cells
    goal = grid.index((1, 4))
    eta = edge_heuristic(moves, 5, goal, directional=True)
    weight = (8.0 * eta**7).tolist()
    cell = grid.index((1, 2))
    visited = {cell, grid.index((1, 3))}  # east already visited: only west is left
    assert eta[cell, W] > 0
    freq = empirical_step(moves.tolist(), weight, cell, visited, q0=0.0, draws=500)
    assert freq[W] == 1.0


def test_ant_next_to_goal_takes_it_almost_surely():
    moves = ROOM.neighbours().cells.tolist()
    weight = (8.0 * eta_tiaco() ** 7).tolist()
    cell = ROOM.index((3, 3))
    p = formula_1_by_hand(weight, cell, [d for d in range(8) if moves[cell][d] >= 0])
    assert p[SE] > 0.999


def test_acs_rule_takes_best_move_with_probability_q0_plus_share():
    moves = ROOM.neighbours().cells.tolist()
    weight = (8.0 * eta_tiaco() ** 2).tolist()
    cell = ROOM.index((2, 2))
    visited = {cell}
    allowed = [d for d in range(8)]
    share = formula_1_by_hand(weight, cell, allowed)
    best = max(allowed, key=lambda d: weight[cell][d])
    freq = empirical_step(moves, weight, cell, visited, q0=0.9)
    assert freq[best] == pytest.approx(0.9 + 0.1 * share[best], abs=0.015)


def test_underflowed_weights_fall_back_to_uniform_choice():
    moves = ROOM.neighbours().cells.tolist()
    weight = [[0.0] * 8 for _ in range(ROOM.n_cells)]
    cell = ROOM.index((2, 2))
    freq = empirical_step(moves, weight, cell, {cell}, q0=0.0, draws=8000)
    assert freq == pytest.approx(np.full(8, 1 / 8), abs=0.02)


# -- formula 6: adaptive evaporation ----------------------------------------------------
@pytest.mark.parametrize("reading", ["printed", "n_over_ntb", "ntb_over_n"])
def test_rho_follows_formula_6_in_each_stage_when_triggered(reading):
    rho0, n_ta, n_tb, n_max = 0.6, 20, 60, 80
    schedule = AdaptiveEvaporation(rho0, n_ta, n_tb, n_max, 3, 3, reading)
    stage2 = {"printed": lambda n: rho0**n, "n_over_ntb": lambda n: rho0 ** (n / n_tb),
              "ntb_over_n": lambda n: rho0 ** (n_tb / n)}[reading]
    for n in range(1, n_max + 1):
        rho = schedule.rho(n, stagnant=10, worse=False)
        if n <= n_ta:
            assert rho == rho0
        elif n <= n_tb:
            assert rho == pytest.approx(stage2(n))
        else:
            assert rho == pytest.approx(rho0 ** ((n_max - n + 1) / n_max))
        assert rho == pytest.approx(reference.adaptive_rho(n, rho0, n_ta, n_tb, n_max, reading))


def test_rho_keeps_its_last_value_until_a_trigger_holds():
    schedule = AdaptiveEvaporation(0.6, 2, 5, 8, stagnation_a=3, stagnation_b=2)
    assert schedule.rho(1, 0, False) == 0.6
    assert schedule.rho(3, stagnant=2, worse=False) == 0.6  # stage 2, not stagnant long enough
    assert schedule.rho(4, stagnant=3, worse=False) == pytest.approx(0.6**4)  # triggered
    assert schedule.rho(5, stagnant=0, worse=False) == pytest.approx(0.6**4)  # kept
    assert schedule.rho(6, stagnant=1, worse=False) == pytest.approx(0.6**4)  # stage 3 not yet
    assert schedule.rho(7, stagnant=0, worse=True) == pytest.approx(0.6 ** (2 / 8))  # worse
    assert schedule.rho(8, stagnant=2, worse=False) == pytest.approx(0.6 ** (1 / 8))  # stagnant


# -- formulas 7-9: ranks, deposits, weakening, floor ------------------------------------
def test_ranks_run_from_longest_1_to_shortest_n_max():
    lengths = np.array([30.0, 40.0, 35.0, 30.0])
    ranks, weights = rank_weights(lengths, 0.7)
    assert ranks.tolist() == [3, 1, 2, 4]  # ties keep ant order
    assert weights == pytest.approx((ranks / 4) ** 0.7)


def test_deposit_amounts_equal_formulas_8_and_9():
    rule = HighQualityDeposit(q=10.0, lam=0.7, weakening=True, weaken_after=60, floor=1e-6)
    lengths = np.array([32.0, 40.0, 36.0])  # ranks 3, 1, 2; mean 36
    plain = rule.amounts(lengths, weaken=False)
    assert plain == pytest.approx([(3 / 3) ** 0.7 * 10 / 32, (1 / 3) ** 0.7 * 10 / 40, (2 / 3) ** 0.7 * 10 / 36])
    weakened = rule.amounts(lengths, weaken=True)
    # only the walk longer than the mean (40, rank 1) turns negative: -((3 - 1 + 1)/3)^0.7 Q / L_N
    assert weakened == pytest.approx([plain[0], -((3 / 3) ** 0.7) * 10 / 36, plain[2]])


def test_pheromone_never_goes_below_its_floor():
    cells = np.array([[0, 1, 2, 3]], np.int32)
    moves = np.array([[2, 2, 2, 0]], np.int8)
    pheromone = Pheromone(4, 1, 1e-3)
    pheromone.deposit(cells, moves, np.array([4]), np.array([0]), np.array([-5.0]))
    assert pheromone.tau[:3].min() < 0  # the rows the deposit wrote (cell 3's is not written yet)
    pheromone.settle(0.5, 1e-6)
    assert pheromone.current().min() == 1e-6
