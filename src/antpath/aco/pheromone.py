"""Pheromone on directed edges, (cells x 8), with lazy evaporation.

:class:`Pheromone` owns the tau array and the record of settles (the per-iteration
tau <- clip(keep * tau, floor, ceiling)) that cells catch up on when they are next
touched (see :mod:`antpath.aco.kernel`). Deposit rules call its methods; the walk
kernel reads its arrays.

Examples
--------
>>> from antpath.aco.pheromone import Pheromone
>>> tau = Pheromone(n_cells=2, iterations=3, initial=8.0)
>>> tau.settle(0.5, floor=1.0)            # iteration 1: evaporate half, floor 1
>>> tau.settle(0.5, floor=1.0)            # iteration 2
>>> float(tau.current()[0, 0])            # 8 * 0.5 * 0.5
2.0
"""

from __future__ import annotations

import math

import numpy as np

from . import kernel


class Pheromone:
    """tau on every directed edge, current once :meth:`current` is called."""

    def __init__(self, n_cells: int, iterations: int, initial: float):
        self.initial = float(initial)
        self.tau = np.full((n_cells, 8), self.initial)
        # last settle each cell has applied; -1: never touched, still ``initial`` everywhere
        self.epoch = np.full(n_cells, -1, dtype=np.int64)
        # row m: keep, floor, ceiling of settle m; row 0 is the identity (for epoch -1)
        self.settles = np.zeros((iterations + 1, 3))
        self.settles[0] = (1.0, -math.inf, math.inf)
        self.now = 0  # settles recorded so far

    @classmethod
    def from_array(cls, tau: np.ndarray, iterations: int) -> Pheromone:
        """A pheromone holding a given (cells x 8) array, every cell current."""
        pheromone = cls(tau.shape[0], iterations, 0.0)
        pheromone.tau[:] = tau
        pheromone.epoch[:] = 0
        return pheromone

    def settle(self, keep: float, floor: float, ceiling: float = math.inf) -> None:
        """End of an iteration: tau <- clip(keep * tau, floor, ceiling) on every edge (lazily)."""
        self.now += 1
        self.settles[self.now] = (keep, floor, ceiling)

    def deposit(self, cells, moves, steps, ants, amounts) -> None:
        """Add ``amounts[m]`` on the edges of the walk of ant ``ants[m]``."""
        kernel.deposit(self.tau, self.epoch, self.settles, self.now, cells, moves, steps, ants, amounts)

    def update_walk(self, cells, moves, n, amount: float, keep: float = 1.0) -> None:
        """tau <- keep * tau + amount on the edges of one walk."""
        kernel.update_walk(self.tau, self.epoch, self.settles, self.now, cells, moves, n, keep, amount)

    def current(self) -> np.ndarray:
        """The pheromone of every edge after the settles so far."""
        kernel.catch_up_all(self.tau, self.epoch, self.settles, self.now, self.initial)
        return self.tau
