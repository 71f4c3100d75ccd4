"""Pheromone on directed edges, (cells x 8), with lazy evaporation and lazy initialisation.

:class:`Pheromone` owns the tau array and the record of settles (the per-iteration
tau <- clip(keep * tau, floor, ceiling)) that cells catch up on when they are next
touched (see :mod:`antpath.aco.kernel`). A cell nobody touched has no row yet: it holds
tau_0 settled as often as the run has settled, a value kept once per settle, so a run
costs what its ants walk, not the size of the map. Deposit rules call its methods; the
walk kernel reads its arrays; ``np.asarray(pheromone)`` is the whole (cells x 8) array,
every cell brought up to date (what :attr:`antpath.PlanResult.pheromone` gives figures).

Examples
--------
>>> import numpy as np
>>> from antpath.aco.pheromone import Pheromone
>>> tau = Pheromone(n_cells=2, iterations=3, initial=8.0)
>>> tau.settle(0.5, floor=1.0)            # iteration 1: evaporate half, floor 1
>>> tau.settle(0.5, floor=1.0)            # iteration 2
>>> float(tau.current()[0, 0])            # 8 * 0.5 * 0.5
2.0
>>> np.asarray(tau).shape, float(tau[1, 7])
((2, 8), 2.0)
"""

from __future__ import annotations

import math

import numpy as np

from . import kernel
from .buffers import lazy_zeros


class Pheromone:
    """tau on every directed edge, current once :meth:`current` is called."""

    def __init__(self, n_cells: int, iterations: int, initial: float):
        self.initial = float(initial)
        # zeros, not full: a big map's pages are mapped only where a row is written
        self.tau = lazy_zeros((n_cells, 8))
        # the epoch each cell's row is current at; 0 (kernel.UNTOUCHED): no row yet
        self.epoch = lazy_zeros(n_cells, np.int64)
        # row m (m >= 2): keep, floor, ceiling of the settle that ends epoch m - 1, and the
        # value of an untouched edge after it; rows 0 and 1 are the identity and tau_0
        self.settles = np.zeros((iterations + 2, 4))
        self.settles[: kernel.FIRST_EPOCH + 1] = (1.0, -math.inf, math.inf, self.initial)
        self.now = kernel.FIRST_EPOCH

    @classmethod
    def from_array(cls, tau: np.ndarray, iterations: int) -> Pheromone:
        """A pheromone holding a given (cells x 8) array, every cell current."""
        pheromone = cls(tau.shape[0], iterations, 0.0)
        pheromone.tau[:] = tau
        pheromone.epoch[:] = pheromone.now
        return pheromone

    def settle(self, keep: float, floor: float, ceiling: float = math.inf) -> None:
        """End of an iteration: tau <- clip(keep * tau, floor, ceiling) on every edge (lazily)."""
        untouched = keep * self.settles[self.now, kernel.PRISTINE]  # as kernel.settled clips an edge
        if untouched < floor:
            untouched = floor
        elif untouched > ceiling:
            untouched = ceiling
        self.now += 1
        self.settles[self.now] = (keep, floor, ceiling, untouched)

    def deposit(self, cells, moves, steps, ants, amounts) -> None:
        """Add ``amounts[m]`` on the edges of the walk of ant ``ants[m]``."""
        kernel.deposit(self.tau, self.epoch, self.settles, self.now, cells, moves, steps, ants, amounts)

    def update_walk(self, cells, moves, n, amount: float, keep: float = 1.0) -> None:
        """tau <- keep * tau + amount on the edges of one walk."""
        kernel.update_walk(self.tau, self.epoch, self.settles, self.now, cells, moves, n, keep, amount)

    def lazy(self) -> kernel.LazyTau:
        """The arrays as the walk kernel reads them."""
        return kernel.LazyTau(self.tau, self.epoch, self.settles, self.now)

    def touch_all(self) -> None:
        """Write every cell's row now (the eager set-up the lazy one must equal)."""
        kernel.catch_up_all(self.tau, self.epoch, self.settles, self.now)

    def current(self) -> np.ndarray:
        """The pheromone of every edge after the settles so far (the live array)."""
        kernel.catch_up_all(self.tau, self.epoch, self.settles, self.now)
        return self.tau

    # a read-only array for figures and reports: np.asarray(result.pheromone), result.pheromone[i, d]
    @property
    def shape(self) -> tuple[int, int]:
        return self.tau.shape

    def __array__(self, dtype=None, copy=None) -> np.ndarray:
        tau = self.current()
        if dtype is not None and dtype != tau.dtype:
            return tau.astype(dtype)
        return tau.copy() if copy else tau

    def __getitem__(self, key):
        return self.current()[key]

    def __len__(self) -> int:
        return self.tau.shape[0]
