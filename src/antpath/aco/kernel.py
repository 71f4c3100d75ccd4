"""The compiled colony kernel: ant walks and pheromone updates over flat arrays.

Every function here takes a few flat arrays (the neighbour table ``moves``, the
pheromone ``tau`` and the heuristic ``eta_beta`` on directed edges, shape (cells, 8)),
works in place on buffers the caller allocated once per run, and never validates,
prints or allocates. Validation happens once, in :mod:`antpath.aco.colony`.

Evaporation is lazy. Each iteration ends with a *settle*, tau <- clip(keep * tau, floor,
ceiling) on every edge; instead of sweeping the whole map, the loop appends
(keep, floor, ceiling) to ``settles`` and advances ``now``, and a cell's eight edges
catch up on the settles they missed (``epoch[cell] + 1 .. now``) the first time an ant
or a deposit touches the cell. The result is the same pheromone, bit for bit, as an
eager sweep, but an iteration costs what its ants walk, not the size of the map.
Weights tau**alpha * eta**beta are formed as the ant looks at a cell; ``eta**beta`` is
fixed for a run and computed once.
:mod:`antpath.aco.reference` holds the same steps in plain Python; the tests hold the
two equal.

Randomness comes from a xorshift64* generator whose one-word state the caller owns
(``rng_state``), so a seed fixes every walk bit for bit, and the reference can replay
the same stream.

Examples
--------
>>> import numpy as np
>>> from antpath.aco.kernel import next_uniform
>>> state = np.array([42], dtype=np.uint64)
>>> 0.0 <= next_uniform(state) < 1.0
True
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from .heuristic import GOAL_DISTANCE_FLOOR, PHI_AT_GOAL, THETA_FLOOR_DEG

SQRT2 = math.sqrt(2.0)

#: walk status codes
DEADLOCKED = 0
ARRIVED = 1
TOO_LONG = 2

_M12 = np.uint64(12)
_M25 = np.uint64(25)
_M27 = np.uint64(27)
_M11 = np.uint64(11)
_MULT = np.uint64(0x2545F4914F6CDD1D)
_INV53 = 1.0 / 9007199254740992.0  # 2**-53


@njit(cache=True, inline="always")
def next_uniform(rng_state):
    """Advance xorshift64* and return a float in [0, 1) with 53 random bits."""
    x = rng_state[0]
    x ^= x >> _M12
    x ^= x << _M25
    x ^= x >> _M27
    rng_state[0] = x
    return float((x * _MULT) >> _M11) * _INV53


@njit(cache=True, inline="always")
def catch_up(tau, epoch, settles, now, cell):
    """Apply to ``cell``'s edges the settles it missed, so its pheromone is current."""
    for m in range(epoch[cell] + 1, now + 1):
        keep = settles[m, 0]
        floor = settles[m, 1]
        ceiling = settles[m, 2]
        for d in range(8):
            t = keep * tau[cell, d]
            if t < floor:
                t = floor
            elif t > ceiling:
                t = ceiling
            tau[cell, d] = t
    epoch[cell] = now


@njit(cache=True)
def catch_up_all(tau, epoch, settles, now, initial):
    """Bring every cell up to date (for the final pheromone a report draws).

    A cell no ant or deposit ever touched (epoch -1) still holds ``initial`` on all its
    edges, so its settled value is computed once and shared: a big map whose ants
    walked a corner costs one pass, not one pass per settle.
    """
    pristine = initial
    for m in range(1, now + 1):
        t = settles[m, 0] * pristine
        if t < settles[m, 1]:
            t = settles[m, 1]
        elif t > settles[m, 2]:
            t = settles[m, 2]
        pristine = t
    for cell in range(tau.shape[0]):
        if epoch[cell] < 0:
            for d in range(8):
                tau[cell, d] = pristine
            epoch[cell] = now
        else:
            catch_up(tau, epoch, settles, now, cell)


class WalkMap(NamedTuple):
    """The map as the ants see it: ``moves[i, d]`` (target cell or -1) and eta**beta per move."""

    moves: np.ndarray  # (cells, 8) int32
    eta_beta: np.ndarray  # (cells, 8) float64


class LazyTau(NamedTuple):
    """Pheromone with lazy evaporation: tau, each cell's epoch, the settles so far, and ``now``."""

    tau: np.ndarray  # (cells, 8) float64
    epoch: np.ndarray  # (cells,) int64: settles applied to the cell (-1 = pristine)
    settles: np.ndarray  # (iterations + 1, 3) float64: keep, floor, ceiling
    now: int


class WalkRule(NamedTuple):
    """How an ant chooses and what it does to the pheromone as it goes."""

    alpha: float
    q0: float  # ACS's exploitation probability (0 = formula 1 only)
    backtrack: bool
    local_xi: float  # ACS's local update (0 = none)
    local_tau0: float
    max_steps: int


class WalkBuffers(NamedTuple):
    """Per-ant walk outputs, written by :func:`construct_walks`, and the taboo stamps."""

    cells: np.ndarray  # (ants, max_steps + 1) int32
    moves: np.ndarray  # (ants, max_steps + 1) int8
    length: np.ndarray  # (ants,) int64: cells in the walk
    n_straight: np.ndarray  # (ants,) int64
    n_diagonal: np.ndarray  # (ants,) int64
    status: np.ndarray  # (ants,) int8: ARRIVED, DEADLOCKED or TOO_LONG
    retreats: np.ndarray  # (ants,) int64: backtracking steps
    visited: np.ndarray  # (cells,) int64: stamp of the last ant that entered the cell


# construct_walks: the ants of one iteration, one walk_ant call each.
#
# Transition: with probability q0 the move of largest weight tau**alpha * eta**beta (ACS's
# pseudo-random-proportional rule), else a move drawn with probability proportional to its
# weight (formula 1). With local_xi > 0 each traversed edge gets ACS's local update
# tau <- (1 - xi) tau + xi tau0 at once.
#
# A deadlocked ant (no unvisited free neighbour) stops, as the paper has it, unless backtrack:
# then it steps back along its own walk, the dead cell staying taboo, and goes on from there
# (out.retreats[k] counts those steps). Every cell is entered at most once either way, so a
# walk ends within 2 x cells steps.
#
# out.visited holds, per cell, the stamp of the last ant that entered it, so it never needs
# clearing. Ant k's walk is out.cells[k, :out.length[k]] (cells) and
# out.moves[k, :out.length[k] - 1] (moves).
@njit(cache=True)
def construct_walks(walk_map, pheromone, rule, start, goal, n_ants, rng_state, out, stamp):
    """Walk ``n_ants`` ants from ``start`` (the rules in the comment above); returns the next free stamp."""
    weight = np.empty(8)  # once per call, reused by every step
    for k in range(n_ants):
        stamp += 1
        walk_ant(k, stamp, walk_map, pheromone, rule, start, goal, rng_state, out, weight)
    return stamp


@njit(cache=True)
def walk_ant(k, stamp, walk_map, pheromone, rule, start, goal, rng_state, out, weight):
    """Ant ``k``'s walk into row ``k`` of ``out``, avoiding the cells it stamped (its taboo list)."""
    moves, eta_beta = walk_map
    tau, epoch, settles, now = pheromone
    alpha, q0, backtrack, local_xi, local_tau0, max_steps = rule
    path_cells, path_moves, visited = out.cells, out.moves, out.visited
    cell = start
    visited[cell] = stamp
    path_cells[k, 0] = cell
    length = 1
    back = 0
    state = DEADLOCKED
    while True:
        if cell == goal:
            state = ARRIVED
            break
        if length > max_steps:
            state = TOO_LONG
            break
        if epoch[cell] != now:
            catch_up(tau, epoch, settles, now, cell)
        total = 0.0
        n_allowed = 0
        best_w = -1.0
        best_d = -1
        for d in range(8):
            j = moves[cell, d]
            if j >= 0 and visited[j] != stamp:
                if alpha == 1.0:
                    w = tau[cell, d] * eta_beta[cell, d]
                else:
                    w = tau[cell, d] ** alpha * eta_beta[cell, d]
                weight[d] = w
                total += w
                n_allowed += 1
                if w > best_w:
                    best_w = w
                    best_d = d
            else:
                weight[d] = -1.0  # not allowed
        if n_allowed == 0:
            if backtrack and length > 1:
                length -= 1
                cell = path_cells[k, length - 1]
                back += 1
                continue
            break  # deadlocked: no unvisited free neighbour
        chosen = -1
        if q0 > 0.0 and next_uniform(rng_state) < q0:
            chosen = best_d
        elif total > 0.0:
            r = next_uniform(rng_state) * total
            acc = 0.0
            for d in range(8):
                if weight[d] >= 0.0:
                    acc += weight[d]
                    chosen = d
                    if r < acc:
                        break
        else:
            # every weight underflowed to 0: choose uniformly among the allowed moves
            pick = int(next_uniform(rng_state) * n_allowed)
            for d in range(8):
                if weight[d] >= 0.0:
                    chosen = d
                    if pick == 0:
                        break
                    pick -= 1
        if local_xi > 0.0:
            tau[cell, chosen] = (1.0 - local_xi) * tau[cell, chosen] + local_xi * local_tau0
        path_moves[k, length - 1] = chosen
        cell = moves[cell, chosen]
        visited[cell] = stamp
        path_cells[k, length] = cell
        length += 1
    diagonal = 0  # odd moves are diagonal; counted once the walk is final
    for step in range(length - 1):
        diagonal += path_moves[k, step] & 1
    out.length[k], out.n_straight[k], out.n_diagonal[k] = length, length - 1 - diagonal, diagonal
    out.status[k], out.retreats[k] = state, back


@njit(cache=True)
def deposit(tau, epoch, settles, now, path_cells, path_moves, path_len, ants, amounts):
    """Add ``amounts[m]`` on every edge of ant ``ants[m]``'s walk."""
    for m in range(ants.shape[0]):
        k = ants[m]
        a = amounts[m]
        for s in range(path_len[k] - 1):
            cell = path_cells[k, s]
            if epoch[cell] != now:
                catch_up(tau, epoch, settles, now, cell)
            tau[cell, path_moves[k, s]] += a


@njit(cache=True)
def update_walk(tau, epoch, settles, now, cells, moves, n, keep, amount):
    """tau <- keep * tau + amount on every edge of one walk (``cells[:n]``, ``moves[:n - 1]``).

    The best-so-far reinforcement of formula 9 (keep = 1) and ACS's global update
    (evaporation and deposit on the best walk only) are both this.
    """
    for s in range(n - 1):
        cell = cells[s]
        if epoch[cell] != now:
            catch_up(tau, epoch, settles, now, cell)
        tau[cell, moves[s]] = keep * tau[cell, moves[s]] + amount


@njit(cache=True)
def fill_eta_beta(moves, width, goal, beta, goal_distance, directional, deviation, out):
    """eta**beta on every directed edge, the compiled twin of ``heuristic.edge_heuristic``.

    Same formulas and constants (``heuristic`` module): d is the Euclidean distance from
    the candidate j to the goal (``goal_distance``) or the step length; with
    ``directional``, eta = 1 / (d + phi) with phi = 360 / theta (formulas 4-5), else
    eta = 1 / max(d, GOAL_DISTANCE_FLOOR). 0 where there is no move.
    """
    gr = goal // width
    gc = goal % width
    # Table 1's beta = 7 is whole: repeated multiplication is several times cheaper than pow
    whole = beta == np.floor(beta) and 0.0 <= beta <= 64.0
    power = int(beta) if whole else 0
    for i in range(moves.shape[0]):
        r = i // width
        c = i % width
        for d in range(8):
            j = moves[i, d]
            if j < 0:
                out[i, d] = 0.0
                continue
            jr = j // width
            jc = j % width
            if goal_distance:
                dist = math.hypot(jr - gr, jc - gc)
            else:
                dist = SQRT2 if d & 1 else 1.0
            if directional:
                if j == goal:
                    phi = PHI_AT_GOAL
                else:
                    back_r, back_c = r - jr, c - jc
                    ahead_r, ahead_c = gr - jr, gc - jc
                    cross = back_r * ahead_c - back_c * ahead_r
                    dot = back_r * ahead_r + back_c * ahead_c
                    theta = math.degrees(math.atan2(abs(cross), dot))
                    if deviation:
                        theta = 180.0 - theta
                    phi = 360.0 / max(theta, THETA_FLOOR_DEG)
                eta = 1.0 / (dist + phi)
            else:
                eta = 1.0 / max(dist, GOAL_DISTANCE_FLOOR)
            if whole:
                value = 1.0
                for _ in range(power):
                    value *= eta
                out[i, d] = value
            else:
                out[i, d] = eta**beta
