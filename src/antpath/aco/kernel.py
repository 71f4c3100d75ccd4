"""The compiled colony kernel: ant walks and pheromone updates over flat arrays.

Every function here takes a few flat arrays (the neighbour table ``moves``, the
pheromone ``tau`` and the heuristic ``eta_beta`` on directed edges, shape (cells, 8)),
works in place on buffers the caller allocated once per run, and never validates,
prints or allocates more than a few words. Validation happens once, in
:mod:`antpath.aco.colony`.

A run touches only the cells its ants walk, so its cost is what the ants walk, not the
size of the map:

- Evaporation is lazy. Each iteration ends with a *settle*, tau <- clip(keep * tau,
  floor, ceiling) on every edge; instead of sweeping the whole map, the loop appends
  (keep, floor, ceiling) to ``settles`` and advances ``now``, and a cell's eight edges
  catch up on the settles they missed (``epoch[cell] + 1 .. now``) the first time an ant
  or a deposit touches the cell. A cell never touched (``epoch`` 0) has no row yet: it
  reads as the pristine value, tau_0 settled ``now`` times, kept in ``settles[:, 3]``.
- The heuristic is filled cell by cell: ``eta_beta[cell]`` is computed the first time an
  ant stands on the cell (``ready[cell]``), from the same formulas as
  :func:`antpath.aco.heuristic.edge_heuristic`.

Both give the same numbers, bit for bit, as an eager sweep (the tests hold them equal).

Randomness comes from a xorshift64* generator. Ant ``k`` of iteration ``n`` draws from
its own stream, started at ``ant_stream(seed_word, n, k)`` (a splitmix64 hash of the
three), so a walk depends on the seed, the iteration and the ant, never on which thread
walks it or how many ants another thread walked first. :func:`construct_walks` walks the
ants one after another; :func:`construct_walks_parallel` walks them in chunks on numba
threads (``prange``) and reads the shared pheromone and heuristic without writing them,
computing a stale cell's values on the fly; both first bring the cells of the last
iteration's walks up to date in one pass, and both give the same walks.
:mod:`antpath.aco.reference` holds the same steps in plain Python; the tests hold the
two equal.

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
from numba import njit, prange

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
#: splitmix64's increment and multipliers (Steele, Lea and Flood 2014), for ant_stream
GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_SM1 = np.uint64(0xBF58476D1CE4E5B9)
_SM2 = np.uint64(0x94D049BB133111EB)
_M30 = np.uint64(30)
_M31 = np.uint64(31)
_M32 = np.uint64(32)

#: columns of ``settles``: the settle's keep, floor and ceiling, and the pristine value after it
KEEP, FLOOR, CEILING, PRISTINE = 0, 1, 2, 3
#: epoch of a cell no ant or deposit has touched (its tau row is not written yet)
UNTOUCHED = 0
#: epoch of a run before its first settle
FIRST_EPOCH = 1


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
def ant_stream(seed_word, iteration, ant):
    """The generator state ant ``ant`` of iteration ``iteration`` starts from (never zero).

    splitmix64's finaliser of seed_word + (iteration * 2**32 + ant) * golden: distinct
    (iteration, ant) pairs get distinct, well-mixed states.
    """
    z = seed_word + ((np.uint64(iteration) << _M32) | np.uint64(ant)) * GOLDEN
    z = (z ^ (z >> _M30)) * _SM1
    z = (z ^ (z >> _M27)) * _SM2
    z = z ^ (z >> _M31)
    if z == 0:  # xorshift's one fixed point
        z = GOLDEN
    return z


@njit(cache=True, inline="always")
def ant_stamp(iteration, n_ants, ant):
    """The ant's taboo stamp, unique within a run (1, 2, ...), so ``visited`` never needs clearing."""
    return (iteration - 1) * n_ants + ant + 1


# -- lazy pheromone ---------------------------------------------------------------------
@njit(cache=True, inline="always")
def catch_up(tau, epoch, settles, now, cell):
    """Apply to ``cell``'s edges the settles it missed, so its pheromone is current."""
    if epoch[cell] == UNTOUCHED:
        pristine = settles[now, PRISTINE]
        for d in range(8):
            tau[cell, d] = pristine
    else:
        for m in range(epoch[cell] + 1, now + 1):
            # read once per settle (the compiler cannot tell tau's writes from these): twice as fast
            keep = settles[m, KEEP]
            floor = settles[m, FLOOR]
            ceiling = settles[m, CEILING]
            for d in range(8):
                t = keep * tau[cell, d]
                if t < floor:
                    t = floor
                elif t > ceiling:
                    t = ceiling
                tau[cell, d] = t
    epoch[cell] = now


@njit(cache=True)
def current_row(tau, epoch, settles, now, cell, row):
    """``cell``'s current pheromone into ``row``, writing nothing shared: catch_up's twin, the same numbers."""
    if epoch[cell] == UNTOUCHED:
        for d in range(8):
            row[d] = settles[now, PRISTINE]
        return
    for d in range(8):
        row[d] = tau[cell, d]
    for m in range(epoch[cell] + 1, now + 1):
        keep = settles[m, KEEP]
        floor = settles[m, FLOOR]
        ceiling = settles[m, CEILING]
        for d in range(8):
            t = keep * row[d]
            if t < floor:
                t = floor
            elif t > ceiling:
                t = ceiling
            row[d] = t


@njit(cache=True)
def catch_up_all(tau, epoch, settles, now):
    """Bring every cell up to date (for the final pheromone a report draws).

    A cell no ant or deposit ever touched takes the pristine value, computed once per
    settle, so a big map whose ants walked a corner costs one pass, not one per settle.
    """
    for cell in range(tau.shape[0]):
        if epoch[cell] != now:
            catch_up(tau, epoch, settles, now, cell)


# -- the heuristic, cell by cell --------------------------------------------------------
class Heuristic(NamedTuple):
    """What eta depends on besides the edge: the goal, beta and the reading of formulas 4-5."""

    width: int
    goal: int
    beta: float
    goal_distance: bool  # d = distance candidate -> goal (else the step length)
    directional: bool  # formulas 4-5's directional factor
    deviation: bool  # theta read as the deviation from the goal direction


@njit(cache=True)
def fill_eta_row(heuristic, moves, cell, row):
    """eta**beta on ``cell``'s eight edges, the compiled twin of ``heuristic.edge_heuristic``.

    Same formulas and constants (``heuristic`` module): d is the Euclidean distance from
    the candidate j to the goal (``goal_distance``) or the step length; with
    ``directional``, eta = 1 / (d + phi) with phi = 360 / theta (formulas 4-5), else
    eta = 1 / max(d, GOAL_DISTANCE_FLOOR). 0 where there is no move.
    """
    width, goal, beta, goal_distance, directional, deviation = heuristic
    gr = goal // width
    gc = goal % width
    # Table 1's beta = 7 is whole: repeated multiplication is several times cheaper than pow
    whole = beta == np.floor(beta) and 0.0 <= beta <= 64.0
    power = int(beta) if whole else 0
    r = cell // width
    c = cell % width
    for d in range(8):
        j = moves[cell, d]
        if j < 0:
            row[d] = 0.0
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
            row[d] = value
        else:
            row[d] = eta**beta


@njit(cache=True)
def fill_eta_beta(moves, heuristic, out):
    """eta**beta on every directed edge of the map at once (the eager fill; the walks fill lazily)."""
    for cell in range(moves.shape[0]):
        fill_eta_row(heuristic, moves, cell, out[cell])


class WalkMap(NamedTuple):
    """The map as the ants see it: ``moves[i, d]`` (target cell or -1) and eta**beta per move."""

    moves: np.ndarray  # (cells, 8) int32
    eta_beta: np.ndarray  # (cells, 8) float64, valid where ready
    ready: np.ndarray  # (cells,) uint8: 1 once the cell's eta**beta row is filled
    heuristic: Heuristic


class LazyTau(NamedTuple):
    """Pheromone with lazy evaporation: tau, each cell's epoch, the settles so far, and ``now``."""

    tau: np.ndarray  # (cells, 8) float64, valid where epoch > 0
    epoch: np.ndarray  # (cells,) int64: the epoch the cell's row is current at (0 = untouched)
    settles: np.ndarray  # (iterations + 2, 4) float64: keep, floor, ceiling, pristine; row m ends epoch m - 1
    now: int  # the current epoch: FIRST_EPOCH + settles so far


class WalkRule(NamedTuple):
    """How an ant chooses and what it does to the pheromone as it goes."""

    alpha: float
    q0: float  # ACS's exploitation probability (0 = formula 1 only)
    backtrack: bool
    local_xi: float  # ACS's local update (0 = none; needs construct_walks, one ant at a time)
    local_tau0: float
    max_steps: int


class WalkBuffers(NamedTuple):
    """Per-ant walk outputs, written by the walks, and the taboo stamps of each walker."""

    cells: np.ndarray  # (ants, max_steps + 1) int32
    moves: np.ndarray  # (ants, max_steps + 1) int8
    length: np.ndarray  # (ants,) int64: cells in the walk
    n_straight: np.ndarray  # (ants,) int64
    n_diagonal: np.ndarray  # (ants,) int64
    status: np.ndarray  # (ants,) int8: ARRIVED, DEADLOCKED or TOO_LONG
    retreats: np.ndarray  # (ants,) int64: backtracking steps
    visited: np.ndarray  # (walkers, cells) int32: stamp of the last ant of that walker that entered the cell
    metric: np.ndarray  # (ants,) float64: metric length of the walk, inf where it did not arrive
    arrived: np.ndarray  # (ants,) int64: the arrived ants, in ant order, first ``n_arrived``


# The walks: walk_ants walks a range of ants, one after another.
#
# Transition: with probability q0 the move of largest weight tau**alpha * eta**beta (ACS's
# pseudo-random-proportional rule), else a move drawn with probability proportional to its
# weight (formula 1). With local_xi > 0 each traversed edge gets ACS's local update
# tau <- (1 - xi) tau + xi tau0 at once (so the next ant sees it: one ant at a time).
#
# A deadlocked ant (no unvisited free neighbour) stops, as the paper has it, unless backtrack:
# then it steps back along its own walk, the dead cell staying taboo, and goes on from there
# (out.retreats[k] counts those steps). Every cell is entered at most once either way, so a
# walk ends within 2 x cells steps.
#
# visited holds, per cell, the stamp of the last ant (of this walker) that entered it, so it
# never needs clearing. Ant k's walk is out.cells[k, :out.length[k]] (cells) and
# out.moves[k, :out.length[k] - 1] (moves).
@njit(cache=True)
def construct_walks(walk_map, pheromone, rule, start, goal, n_ants, seed_word, iteration, out):
    """Walk ``n_ants`` ants one after another (the rules above); returns :func:`summarise`'s counts.

    The walks fill the heuristic and catch the pheromone up in place as they go, after one
    pass over the last iteration's cells (where these ants mostly walk: a tight loop is
    cheaper than catching up inside the walks).
    """
    refresh(walk_map, pheromone, out, n_ants)
    scratch = np.empty((3, 8))  # once per call, reused by every step
    rng_state = np.empty(1, dtype=np.uint64)
    walk_ants(0, n_ants, seed_word, iteration, n_ants, rng_state, walk_map, pheromone, rule, start, goal, out,
              out.visited[0], scratch, True)
    return summarise(out, n_ants)


@njit(cache=True, parallel=True)
def construct_walks_parallel(walk_map, pheromone, rule, start, goal, n_ants, seed_word, iteration, out):
    """The same walks in ``out.visited.shape[0]`` chunks of ants on numba threads (no local update).

    The walks only read what they share (pheromone, heuristic); a stale cell's values are
    computed on the fly. First the cells of the previous iteration's walks, where this
    iteration's ants will mostly walk, are made current (one pass, before the threads).
    """
    refresh(walk_map, pheromone, out, n_ants)
    # a prange body takes arrays and numbers, not records: unpack them here, rebuild them there
    moves, eta_beta, ready, heuristic = walk_map
    width, target, beta, goal_distance, directional, deviation = heuristic
    tau, epoch, settles, now = pheromone
    alpha, q0, backtrack, local_xi, local_tau0, max_steps = rule
    cells, taken, length, n_straight, n_diagonal, status, retreats, visited, metric, arrived = out
    chunks = visited.shape[0]
    for c in prange(chunks):
        chunk_map = WalkMap(moves, eta_beta, ready, Heuristic(width, target, beta, goal_distance, directional, deviation))
        chunk_tau = LazyTau(tau, epoch, settles, now)
        chunk_rule = WalkRule(alpha, q0, backtrack, local_xi, local_tau0, max_steps)
        chunk_out = WalkBuffers(cells, taken, length, n_straight, n_diagonal, status, retreats, visited, metric, arrived)
        scratch = np.empty((3, 8))
        rng_state = np.empty(1, dtype=np.uint64)
        walk_ants(c * n_ants // chunks, (c + 1) * n_ants // chunks, seed_word, iteration, n_ants, rng_state,
                  chunk_map, chunk_tau, chunk_rule, start, goal, chunk_out, visited[c], scratch, False)
    return summarise(out, n_ants)


@njit(cache=True)
def refresh(walk_map, pheromone, out, n_ants):
    """Catch up and fill the heuristic of every cell the walks in ``out`` stood on."""
    moves, eta_beta, ready, heuristic = walk_map
    tau, epoch, settles, now = pheromone
    for k in range(n_ants):
        for s in range(out.length[k]):
            cell = out.cells[k, s]
            if epoch[cell] != now:
                catch_up(tau, epoch, settles, now, cell)
            if ready[cell] == 0:
                fill_eta_row(heuristic, moves, cell, eta_beta[cell])
                ready[cell] = 1


@njit(cache=True)
def summarise(out, n_ants):
    """Metric lengths and the arrived ants in ant order; (arrived, deadlocked, cells, retreats, best ant).

    cells is the total over the walks; the best ant is the first arrived one of least
    length (-1 if none arrived).
    """
    n_arrived = 0
    deadlocked = 0
    cells = 0
    retreats = 0
    best = -1
    for k in range(n_ants):
        if out.status[k] == ARRIVED:
            # the same sum as metrics.path_length, so reported lengths match the path bit for bit
            out.metric[k] = out.n_straight[k] + out.n_diagonal[k] * SQRT2
            out.arrived[n_arrived] = k
            n_arrived += 1
            if best < 0 or out.metric[k] < out.metric[best]:
                best = k
        else:
            out.metric[k] = math.inf
            if out.status[k] == DEADLOCKED:
                deadlocked += 1
        cells += out.length[k]
        retreats += out.retreats[k]
    return n_arrived, deadlocked, cells, retreats, best


@njit(cache=True)
def walk_ants(lo, hi, seed_word, iteration, n_ants, rng_state, walk_map, pheromone, rule, start, goal, out, visited,
              scratch, exclusive):
    """Ants ``lo..hi - 1``: ant ``k``'s walk into row ``k`` of ``out``, avoiding the cells it stamped (its taboo list).

    One call walks many ants: unpacking the records costs a call ~300 ns. ``exclusive``:
    no other walk runs meanwhile, so stale pheromone and missing heuristic rows are
    written in place; else they are computed into ``scratch`` (same values).
    """
    moves, eta_beta, ready, heuristic = walk_map
    tau, epoch, settles, now = pheromone
    alpha, q0, backtrack, local_xi, local_tau0, max_steps = rule
    path_cells, path_moves = out.cells, out.moves
    weight, tau_scratch, eta_scratch = scratch[0], scratch[1], scratch[2]
    for k in range(lo, hi):
        rng_state[0] = ant_stream(seed_word, iteration, k)
        stamp = ant_stamp(iteration, n_ants, k)
        cell = start
        visited[cell] = stamp
        path_cells[k, 0] = cell
        length, back, state = 1, 0, DEADLOCKED
        while True:
            if cell == goal:
                state = ARRIVED
                break
            if length > max_steps:
                state = TOO_LONG
                break
            tau_in_place = eta_in_place = True  # the common step: both rows current, read in place
            if epoch[cell] != now or ready[cell] == 0:
                tau_in_place, eta_in_place = prepare_cell(walk_map, pheromone, cell, exclusive, tau_scratch, eta_scratch)
            total, n_allowed, best_w, best_d = 0.0, 0, -1.0, -1
            for d in range(8):
                j = moves[cell, d]
                if j >= 0 and visited[j] != stamp:
                    t = tau[cell, d] if tau_in_place else tau_scratch[d]
                    e = eta_beta[cell, d] if eta_in_place else eta_scratch[d]
                    w = t * e if alpha == 1.0 else t**alpha * e
                    weight[d] = w
                    total += w
                    n_allowed += 1
                    if w > best_w:
                        best_w, best_d = w, d
                else:
                    weight[d] = -1.0  # not allowed
            if n_allowed == 0:
                if backtrack and length > 1:
                    length -= 1
                    cell = path_cells[k, length - 1]
                    back += 1
                    continue
                break  # deadlocked: no unvisited free neighbour
            # the choice, written out here (a call costs the hot loop a tenth): best move with probability
            # q0, else formula 1's draw, else (every weight underflowed to 0) uniform over the allowed
            chosen = -1
            if q0 > 0.0 and next_uniform(rng_state) < q0:
                chosen = best_d
            elif total > 0.0:
                r, acc = next_uniform(rng_state) * total, 0.0
                for d in range(8):
                    if weight[d] >= 0.0:
                        acc += weight[d]
                        chosen = d
                        if r < acc:
                            break
            else:
                pick = int(next_uniform(rng_state) * n_allowed)
                for d in range(8):
                    if weight[d] >= 0.0:
                        chosen = d
                        if pick == 0:
                            break
                        pick -= 1
            if local_xi > 0.0:  # exclusive walks only: the row is current, in place
                tau[cell, chosen] = (1.0 - local_xi) * tau[cell, chosen] + local_xi * local_tau0
            path_moves[k, length - 1] = chosen
            cell = moves[cell, chosen]
            visited[cell] = stamp
            path_cells[k, length] = cell
            length += 1
        finish_walk(out, k, length, state, back)


@njit(cache=True)
def prepare_cell(walk_map, pheromone, cell, exclusive, tau_scratch, eta_scratch):
    """Make ``cell``'s pheromone and heuristic readable; (tau in place?, eta in place?).

    In place when already current, or ``exclusive`` (caught up, filled); else computed
    into the scratch rows, nothing shared written (the threads' walks).
    """
    moves, eta_beta, ready, heuristic = walk_map
    tau, epoch, settles, now = pheromone
    tau_in_place = eta_in_place = True
    if epoch[cell] != now:
        if exclusive:
            catch_up(tau, epoch, settles, now, cell)
        else:
            current_row(tau, epoch, settles, now, cell, tau_scratch)
            tau_in_place = False
    if ready[cell] == 0:
        if exclusive:
            fill_eta_row(heuristic, moves, cell, eta_beta[cell])
            ready[cell] = 1
        else:
            fill_eta_row(heuristic, moves, cell, eta_scratch)
            eta_in_place = False
    return tau_in_place, eta_in_place


@njit(cache=True, inline="always")
def finish_walk(out, k, length, state, back):
    """Ant ``k``'s counts once its walk is final; odd moves are diagonal."""
    diagonal = 0
    for step in range(length - 1):
        diagonal += out.moves[k, step] & 1
    out.length[k], out.n_straight[k], out.n_diagonal[k] = length, length - 1 - diagonal, diagonal
    out.status[k], out.retreats[k] = state, back


# -- pheromone updates (after the walks, in ant order) ----------------------------------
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
