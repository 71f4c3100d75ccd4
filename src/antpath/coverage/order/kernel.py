"""The compiled kernel of the ordering colony: tour construction and deposits on a dense matrix.

Pheromone ``tau`` and the heuristic ``eta_beta`` = (1 / (cost + ETA_OFFSET))**beta live on
directed node pairs (n x n: n is tens to a few hundred nodes, so a dense matrix is the
simplest and fastest layout). Each iteration the caller forms ``choice`` = tau**alpha *
eta**beta once (:func:`fill_choice`), then every ant reads it. Functions here work in place
on buffers the colony allocated once per run; nothing is allocated, validated or printed.

Randomness: the project's xorshift64* generator (:func:`antpath.aco.kernel.next_uniform`)
on a one-word state the caller seeds, so a seed fixes every tour bit for bit.

Examples
--------
>>> import numpy as np
>>> from antpath.coverage.order.kernel import construct_tours
>>> choice = np.ones((3, 3)); cluster = np.array([0, 1, 2]); cost = np.ones((3, 3))
>>> tours = np.zeros((2, 3), dtype=np.int64); lengths = np.zeros(2)
>>> stamp = construct_tours(choice, cost, cluster, 3, 2, 0.0, np.array([7], dtype=np.uint64),
...                         np.zeros(3, dtype=np.int64), 0, tours, lengths)
>>> stamp, sorted(tours[0].tolist()), lengths.tolist()
(2, [0, 1, 2], [3.0, 3.0])
"""

from __future__ import annotations

from numba import njit

from ...aco.kernel import next_uniform

#: metres added to every transit in the heuristic, so a zero-length transit has a finite eta
ETA_OFFSET = 0.01


@njit(cache=True)
def fill_choice(tau, eta_beta, alpha, choice):
    """choice = tau**alpha * eta_beta (alpha == 1 skips the power)."""
    n = tau.shape[0]
    for i in range(n):
        for j in range(n):
            if alpha == 1.0:
                choice[i, j] = tau[i, j] * eta_beta[i, j]
            else:
                choice[i, j] = tau[i, j] ** alpha * eta_beta[i, j]


@njit(cache=True)
def _pick(choice, cluster, i, mark, stamp, q0, rng_state):
    """Next node from ``i`` among nodes of unmarked clusters (ACS rule with q0, else roulette)."""
    n = choice.shape[0]
    total = 0.0
    best_j = -1
    best_w = -1.0
    for j in range(n):
        if mark[cluster[j]] == stamp:
            continue
        w = choice[i, j]
        total += w
        if w > best_w:
            best_w = w
            best_j = j
    if q0 > 0.0 and next_uniform(rng_state) < q0:
        return best_j
    if not total > 0.0:  # every weight zero (impossible transits): the first candidate
        return best_j
    r = next_uniform(rng_state) * total
    acc = 0.0
    last = best_j
    for j in range(n):
        if mark[cluster[j]] == stamp:
            continue
        acc += choice[i, j]
        last = j
        if acc > r:
            return j
    return last  # rounding left r beyond the running sum


@njit(cache=True)
def construct_tours(choice, cost, cluster, n_clusters, n_ants, q0, rng_state, mark, stamp, tours, lengths):
    """Build one tour per ant from the dock (node 0) into ``tours`` and their costs into ``lengths``.

    ``mark[c] == stamp`` flags cluster c as visited by the current ant, so nothing is reset
    between ants; returns the last stamp used.
    """
    for a in range(n_ants):
        stamp += 1
        mark[0] = stamp
        i = 0
        tours[a, 0] = 0
        total = 0.0
        for p in range(1, n_clusters):
            j = _pick(choice, cluster, i, mark, stamp, q0, rng_state)
            tours[a, p] = j
            mark[cluster[j]] = stamp
            total += cost[i, j]
            i = j
        lengths[a] = total + cost[i, 0]
    return stamp


@njit(cache=True)
def deposit_tour(tau, tour, k, amount):
    """Add ``amount`` on every edge of the closed tour ``tour[:k]``."""
    for p in range(k - 1):
        tau[tour[p], tour[p + 1]] += amount
    tau[tour[k - 1], tour[0]] += amount


@njit(cache=True)
def settle(tau, low, high):
    """Clamp every entry to [low, high] in place."""
    n = tau.shape[0]
    for i in range(n):
        for j in range(n):
            t = tau[i, j]
            if t < low:
                tau[i, j] = low
            elif t > high:
                tau[i, j] = high
