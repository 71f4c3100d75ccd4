"""A readable, pure-Python twin of the colony kernel and of each update rule.

Slow on purpose: one ant step and each pheromone update written as the paper's formulas
read, over plain lists and dicts. The tests hold the compiled kernel and
:mod:`antpath.aco.rules` equal to these on small maps (same random stream, same walks,
same pheromone).

Examples
--------
>>> from antpath.aco.reference import transition_probabilities
>>> weights = {0: 1.0, 2: 3.0}          # move -> tau^alpha * eta^beta of the allowed moves
>>> transition_probabilities(weights)
{0: 0.25, 2: 0.75}
"""

from __future__ import annotations

import math
from collections.abc import Sequence

MASK64 = (1 << 64) - 1
#: splitmix64's increment (the golden ratio in 64 bits)
GOLDEN = 0x9E3779B97F4A7C15


class XorShift64Star:
    """The kernel's generator in plain integers: the same stream for the same state."""

    def __init__(self, state: int):
        self.state = int(state) & MASK64

    def uniform(self) -> float:
        x = self.state
        x ^= x >> 12
        x ^= (x << 25) & MASK64
        x ^= x >> 27
        self.state = x
        return (((x * 0x2545F4914F6CDD1D) & MASK64) >> 11) / 9007199254740992.0


def ant_stream(seed_word: int, iteration: int, ant: int) -> XorShift64Star:
    """The generator ant ``ant`` (0-based) of iteration ``iteration`` (1-based) walks with.

    Every ant has its own stream, a splitmix64 hash of the run's seed word, the iteration
    and the ant, so its walk does not depend on the ants walked before it (or beside it).
    """
    z = (seed_word + ((iteration << 32) | ant) * GOLDEN) & MASK64
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK64
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK64
    z ^= z >> 31
    return XorShift64Star(z or GOLDEN)  # never xorshift's fixed point 0


def transition_probabilities(weights: dict[int, float], q0: float = 0.0) -> dict[int, float]:
    """P(move) of formula 1 over the allowed moves; with q0, ACS's mixed rule.

    With q0 the best move gets q0 on top of (1 - q0) times its formula-1 share.
    """
    total = sum(weights.values())
    if total > 0:
        p = {d: w / total for d, w in weights.items()}
    else:
        p = {d: 1.0 / len(weights) for d in weights}
    if q0 > 0:
        best = max(weights, key=lambda d: (weights[d], -d))
        p = {d: (1 - q0) * v + (q0 if d == best else 0.0) for d, v in p.items()}
    return p


def allowed_moves(moves, cell: int, visited: set[int]) -> list[int]:
    """Moves to free neighbours this ant has not visited (its taboo list)."""
    return [d for d in range(8) if moves[cell][d] >= 0 and moves[cell][d] not in visited]


def edge_weight(tau, eta_beta, alpha: float):
    """weight(cell, move) = tau**alpha * eta**beta, formed as the kernel forms it."""
    if alpha == 1.0:
        return lambda cell, d: tau[cell][d] * eta_beta[cell][d]
    return lambda cell, d: tau[cell][d] ** alpha * eta_beta[cell][d]


def ant_step(moves, weight, cell: int, visited: set[int], rng: XorShift64Star, q0: float = 0.0) -> int:
    """One transition, drawing from ``rng`` exactly as the kernel does; -1 if deadlocked.

    ``weight(cell, move)`` gives tau**alpha * eta**beta of an edge.
    """
    allowed = allowed_moves(moves, cell, visited)
    if not allowed:
        return -1
    # first largest weight in move order, as the kernel's strict '>' finds it
    best = allowed[0]
    for d in allowed:
        if weight(cell, d) > weight(cell, best):
            best = d
    if q0 > 0 and rng.uniform() < q0:
        return best
    total = 0.0
    for d in allowed:
        total += weight(cell, d)
    if total > 0:
        r = rng.uniform() * total
        acc = 0.0
        for d in allowed:
            acc += weight(cell, d)
            if r < acc:
                return d
        return allowed[-1]
    return allowed[int(rng.uniform() * len(allowed))]


def ant_walk(
    moves, tau, eta_beta, alpha: float, start: int, goal: int, max_steps: int, rng: XorShift64Star,
    q0: float = 0.0, local_xi: float = 0.0, local_tau0: float = 0.0, backtrack: bool = False,
) -> tuple[list[int], list[int], str]:
    """One ant's walk: (cells, moves, status) with status 'arrived', 'deadlocked' or 'too_long'.

    With ``local_xi`` each traversed edge gets ACS's local update in ``tau`` (a nested
    list, changed in place); with ``backtrack`` a stuck ant steps back along its walk
    (the dead cell stays taboo).
    """
    weight = edge_weight(tau, eta_beta, alpha)
    cells, taken = [start], []
    visited = {start}
    cell = start
    while True:
        if cell == goal:
            return cells, taken, "arrived"
        if len(cells) > max_steps:
            return cells, taken, "too_long"
        d = ant_step(moves, weight, cell, visited, rng, q0)
        if d < 0 and backtrack and len(cells) > 1:
            cells.pop()
            taken.pop()
            cell = cells[-1]
            continue
        if d < 0:
            return cells, taken, "deadlocked"
        if local_xi > 0:
            tau[cell][d] = (1.0 - local_xi) * tau[cell][d] + local_xi * local_tau0
        taken.append(d)
        cell = moves[cell][d]
        visited.add(cell)
        cells.append(cell)


def lazy_settles(tau: dict, settles) -> dict:
    """Apply a list of (keep, floor, ceiling) settles to every edge, eagerly."""
    for keep, floor, ceiling in settles:
        tau = {e: min(max(keep * t, floor), ceiling) for e, t in tau.items()}
    return tau


Edge = tuple[int, int]  # (cell, move)


def edges(cells: Sequence[int], moves: Sequence[int]) -> list[Edge]:
    return [(cells[s], moves[s]) for s in range(len(moves))]


def all_ants_update(tau: dict[Edge, float], paths, lengths, rho: float, q: float, floor: float):
    """Formulas 2-3: tau <- (1 - rho) tau + sum_k Q / L_k, then the floor."""
    new = {e: (1 - rho) * t for e, t in tau.items()}
    for (cells, moves), length in zip(paths, lengths):
        for e in edges(cells, moves):
            new[e] += q / length
    return {e: max(t, floor) for e, t in new.items()}


def high_quality_update(
    tau: dict[Edge, float], paths, lengths, rho: float, q: float, lam: float, weaken: bool,
    best_path=None, best_length: float | None = None, floor: float = 1e-6,
):
    """Formulas 7-9 read literally: rank longest = 1 ... shortest = N_max."""
    n_max = len(lengths)
    order = sorted(range(n_max), key=lambda k: (-lengths[k], k))  # longest first
    rank = {k: position + 1 for position, k in enumerate(order)}
    mean = sum(lengths) / n_max if n_max else math.nan
    delta: dict[Edge, float] = {e: 0.0 for e in tau}
    for k, ((cells, moves), length) in enumerate(zip(paths, lengths)):
        if weaken and length > mean:
            dtau = -(((n_max - rank[k] + 1) / n_max) ** lam) * q / mean  # formula 9
        else:
            dtau = (rank[k] / n_max) ** lam * q / length  # formula 8
        for e in edges(cells, moves):
            delta[e] += dtau
    if weaken and best_path is not None:
        for e in edges(*best_path):
            delta[e] += q / best_length  # formula 8 with weight (N_max / N_max)^lambda = 1
    new = {e: (1 - rho) * tau[e] + rho * delta[e] for e in tau}  # formula 7
    return {e: max(t, floor) for e, t in new.items()}


def acs_global_update(tau: dict[Edge, float], best_path, best_length: float, rho: float, q: float):
    """ACS: only the best-so-far walk's edges: tau <- (1 - rho) tau + rho Q / L_best."""
    new = dict(tau)
    for e in edges(*best_path):
        new[e] = (1 - rho) * new[e] + rho * q / best_length
    return new


def adaptive_rho(n: int, rho0: float, n_ta: int, n_tb: int, n_max: int, reading: str = "printed") -> float:
    """The value formula 6 gives at iteration n, ignoring its triggers."""
    if n <= n_ta:
        return rho0
    if n <= n_tb:
        exponent = {"printed": n, "n_over_ntb": n / n_tb, "ntb_over_n": n_tb / n}[reading]
        return rho0**exponent
    return rho0 ** ((n_max - n + 1) / n_max)


def mmas_update(tau: dict[Edge, float], paths, lengths, rho: float, q: float, best_length: float,
                best_moves: int, p_best: float, floor: float, average_choices: float = 4.0):
    """MMAS: evaporate, the iteration's best ant adds Q / L, then clamp to [tau_min, tau_max].

    tau_max = Q / (rho L_best); tau_min = tau_max (1 - p^(1/n)) / ((avg - 1) p^(1/n)),
    n = moves of the best walk so far (Stuetzle and Hoos 2000).
    """
    new = {e: (1 - rho) * t for e, t in tau.items()}
    if paths:
        k = min(range(len(lengths)), key=lambda i: (lengths[i], i))
        for e in edges(*paths[k]):
            new[e] += q / lengths[k]
    tau_max = q / (rho * best_length)
    root = p_best ** (1.0 / max(best_moves, 1))
    tau_min = max(tau_max * (1 - root) / ((average_choices - 1) * root), floor)
    return {e: min(max(t, tau_min), tau_max) for e, t in new.items()}
