"""The colony's pluggable rules: evaporation schedule and pheromone deposit.

Each rule is a small object the colony loop calls once per iteration; the per-edge work
is done by the kernel. A deposit rule adds its amounts to the :class:`Pheromone`, then
records the iteration's settle (evaporation and bounds), which cells apply lazily; it
adds ``amount / keep`` so that, once settled, an edge holds keep * tau + amount. The formulas are the paper's (NOTES sections 2-3):

- :class:`FixedEvaporation`: a constant rho (basic ACO).
- :class:`AdaptiveEvaporation`: rho(n) of formula 6, with its triggers.
- :class:`AllAntsDeposit`: tau <- (1 - rho) tau + sum_k Q / L_k (formulas 2-3).
- :class:`HighQualityDeposit`: rank-weighted deposit with weakening (formulas 7-9).
- :class:`ACSDeposit`: Ant Colony System's global update on the best-so-far walk.
- :class:`MaxMinDeposit`: Max-Min Ant System, iteration-best deposit inside [tau_min, tau_max].

Examples
--------
>>> from antpath.aco.rules import AdaptiveEvaporation
>>> schedule = AdaptiveEvaporation(rho0=0.6, n_ta=2, n_tb=4, n_max=6, stagnation_a=1,
...                                stagnation_b=1)
>>> [round(schedule.rho(n, stagnant=1, worse=False), 4) for n in range(1, 7)]
[0.6, 0.6, 0.216, 0.1296, 0.8434, 0.9184]
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .pheromone import Pheromone


# -- evaporation ----------------------------------------------------------------------
@dataclass
class FixedEvaporation:
    """rho stays rho0 for the whole run."""

    rho0: float

    def rho(self, n: int, stagnant: int, worse: bool) -> float:
        return self.rho0


@dataclass
class AdaptiveEvaporation:
    """rho(n) of formula 6, applied only when its trigger holds (NOTES 3.2).

    - n <= nTa: rho0.
    - nTa < n <= nTb, once the best length has not improved for ``stagnation_a``
      consecutive iterations: the stage-2 value, by reading ``stage2``:
      ``printed`` rho0**n, ``n_over_ntb`` rho0**(n/nTb), ``ntb_over_n`` rho0**(nTb/n).
    - n > nTb, once the best has not improved for ``stagnation_b`` iterations or the
      iteration's best is worse than the best so far: rho0**((nmax - n + 1)/nmax).
    - otherwise rho keeps its last value.
    """

    rho0: float
    n_ta: int
    n_tb: int
    n_max: int
    stagnation_a: int
    stagnation_b: int
    stage2: str = "printed"
    current: float = field(default=math.nan)

    def __post_init__(self) -> None:
        self.current = self.rho0

    def stage2_value(self, n: int) -> float:
        if self.stage2 == "printed":
            return self.rho0**n
        if self.stage2 == "n_over_ntb":
            return self.rho0 ** (n / self.n_tb)
        return self.rho0 ** (self.n_tb / n)

    def stage3_value(self, n: int) -> float:
        return self.rho0 ** ((self.n_max - n + 1) / self.n_max)

    def rho(self, n: int, stagnant: int, worse: bool) -> float:
        """rho for iteration ``n`` (1-based); ``stagnant`` = iterations without a better best."""
        if n <= self.n_ta:
            self.current = self.rho0
        elif n <= self.n_tb:
            if stagnant >= self.stagnation_a:
                self.current = self.stage2_value(n)
        elif stagnant >= self.stagnation_b or worse:
            self.current = self.stage3_value(n)
        return self.current


# -- deposit --------------------------------------------------------------------------
@dataclass
class Walks:
    """This iteration's walks, as the kernel left them (views on the run's buffers)."""

    cells: np.ndarray
    moves: np.ndarray
    length_steps: np.ndarray  # number of cells in each walk
    lengths: np.ndarray  # metric length of each walk (inf where it did not arrive)
    arrived: np.ndarray  # indices of the ants that reached the goal


@dataclass
class BestWalk:
    """The best walk so far (copied out of the buffers when it improves)."""

    cells: np.ndarray
    moves: np.ndarray
    n: int
    length: float


def rank_weights(lengths: np.ndarray, lam: float) -> tuple[np.ndarray, np.ndarray]:
    """Ranks N_k (1 = longest ... N_max = shortest) and (N_k / N_max)**lambda (formula 8).

    Ties keep the ants' order, so the ranking is deterministic.
    """
    order = np.argsort(-lengths, kind="stable")
    ranks = np.empty(len(lengths), dtype=np.int64)
    ranks[order] = np.arange(1, len(lengths) + 1)
    return ranks, (ranks / len(lengths)) ** lam


class AllAntsDeposit:
    """Basic ACO (formulas 2-3): evaporate everywhere, then each arrived ant adds Q / L_k."""

    def __init__(self, q: float, floor: float):
        self.q, self.floor = q, floor

    def update(self, tau: Pheromone, walks: Walks, best: BestWalk | None, rho: float, n: int, worse: bool) -> None:
        keep = 1.0 - rho
        if len(walks.arrived):
            amounts = self.q / walks.lengths[walks.arrived]
            tau.deposit(walks.cells, walks.moves, walks.length_steps, walks.arrived, amounts / keep)
        tau.settle(keep, self.floor)


class HighQualityDeposit:
    """The paper's high-quality ant update (formulas 7-9).

    tau <- (1 - rho) tau + rho * sum_k dtau_k over the ants that arrived (deadlocked
    ants are dropped), dtau_k = (N_k / N_max)**lambda * Q / L_k with N_k the rank
    (longest = 1). Once n > ``weaken_after`` or the iteration's best is worse than the
    best so far (and ``weakening`` is on), walks longer than the mean L_N get
    dtau_k = -((N_max - N_k + 1) / N_max)**lambda * Q / L_N instead, and the best walk
    so far is reinforced again with weight 1. Pheromone is then clamped to the floor.
    """

    def __init__(self, q: float, lam: float, weakening: bool, weaken_after: int, floor: float):
        self.q, self.lam = q, lam
        self.weakening, self.weaken_after, self.floor = weakening, weaken_after, floor

    def amounts(self, lengths: np.ndarray, weaken: bool) -> np.ndarray:
        """dtau_k of formulas 8-9 for the arrived ants' ``lengths`` (before the factor rho)."""
        ranks, weights = rank_weights(lengths, self.lam)
        dtau = weights * self.q / lengths
        if weaken:
            n_max = len(lengths)
            mean = lengths.mean()
            longer = lengths > mean
            dtau[longer] = -(((n_max - ranks[longer] + 1) / n_max) ** self.lam) * self.q / mean
        return dtau

    def update(self, tau: Pheromone, walks: Walks, best: BestWalk | None, rho: float, n: int, worse: bool) -> None:
        keep = 1.0 - rho
        if len(walks.arrived):
            weaken = self.weakening and (n > self.weaken_after or worse)
            dtau = self.amounts(walks.lengths[walks.arrived], weaken)
            tau.deposit(walks.cells, walks.moves, walks.length_steps, walks.arrived, rho * dtau / keep)
            if weaken and best is not None:
                tau.update_walk(best.cells, best.moves, best.n, rho * self.q / best.length / keep)
        tau.settle(keep, self.floor)


class ACSDeposit:
    """Ant Colony System's global update: only the best-so-far walk, evaporated and fed.

    tau <- (1 - rho) tau + rho * Q / L_best on the best walk's edges; the local update
    runs inside the kernel's walk (``local_xi``).
    """

    def __init__(self, q: float, floor: float):
        self.q, self.floor = q, floor

    def update(self, tau: Pheromone, walks: Walks, best: BestWalk | None, rho: float, n: int, worse: bool) -> None:
        if best is not None:
            tau.update_walk(best.cells, best.moves, best.n, rho * self.q / best.length, keep=1.0 - rho)
        tau.settle(1.0, self.floor)


class MaxMinDeposit:
    """Max-Min Ant System: evaporate, the iteration's best ant adds Q / L, clamp to bounds.

    tau_max = Q / (rho * L_best); tau_min = tau_max * (1 - p**(1/n)) / ((avg - 1) * p**(1/n))
    with p = ``p_best``, n = moves of the best walk and avg = 4 choices per step
    (Stuetzle and Hoos 2000, section 3.3).
    """

    AVERAGE_CHOICES = 4.0

    def __init__(self, q: float, rho: float, p_best: float, floor: float):
        self.q, self.rho, self.p_best, self.floor = q, rho, p_best, floor

    def bounds(self, best: BestWalk) -> tuple[float, float]:
        tau_max = self.q / (self.rho * best.length)
        root = self.p_best ** (1.0 / max(best.n - 1, 1))
        tau_min = tau_max * (1.0 - root) / ((self.AVERAGE_CHOICES - 1.0) * root)
        return max(tau_min, self.floor), tau_max

    def update(self, tau: Pheromone, walks: Walks, best: BestWalk | None, rho: float, n: int, worse: bool) -> None:
        keep = 1.0 - rho
        if len(walks.arrived):
            k = int(np.argmin(walks.lengths[walks.arrived]))
            winner = walks.arrived[k : k + 1]
            tau.deposit(walks.cells, walks.moves, walks.length_steps, winner, self.q / walks.lengths[winner] / keep)
        if best is None:
            tau.settle(keep, self.floor)
        else:
            tau.settle(keep, *self.bounds(best))
