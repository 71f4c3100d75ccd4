"""Colony parameters: one flat, validated record; presets are instances of it.

Defaults are the paper's Table 1 (N=80 iterations, M=50 ants, alpha=1, beta=7, Q=10,
initial tau=8, rho0=0.6, lambda=0.7, nTa=20, nTb=60). Every field can be set from
Python (``dataclasses.replace`` or keyword arguments to :func:`antpath.plan`), from the
CLI (``--ants 30``) and from a TOML file (``--config colony.toml``).

Examples
--------
>>> from antpath.aco.config import ColonyConfig
>>> c = ColonyConfig().with_overrides(ants=10)
>>> c.ants, c.beta
(10, 7.0)
>>> ColonyConfig().with_overrides(ants=-1)
Traceback (most recent call last):
...
antpath.errors.InvalidParameter: ants must be a whole number >= 1, got -1
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from ..errors import InvalidParameter
from .heuristic import DIRECTION_READINGS, DISTANCES

EVAPORATIONS = ("fixed", "adaptive")
#: the most ant walks one run may ask for (at ~1-30 us a walk: minutes to hours)
MAX_WALKS = 100_000_000
STAGE2_READINGS = ("printed", "n_over_ntb", "ntb_over_n")
DEPOSITS = ("all", "ranked", "acs", "mmas")


@dataclass(frozen=True)
class ColonyConfig:
    """Every parameter of a colony run (see docs/paper.md for the formula behind each)."""

    label: str = "colony"
    # Table 1
    ants: int = 50
    iterations: int = 80
    alpha: float = 1.0
    beta: float = 7.0
    q: float = 10.0
    initial_pheromone: float = 8.0  # tau_0 of Table 1; 0 means "auto" (ACS and MMAS)
    rho: float = 0.6  # rho0 of formula 6, or the fixed rho
    lam: float = 0.7  # lambda of formulas 8-9
    n_ta: int = 20
    n_tb: int = 60
    # heuristic (formulas 4-5)
    distance: str = "goal"
    directional: bool = False
    direction_reading: str = "interior"
    # evaporation (formula 6)
    evaporation: str = "fixed"
    stage2: str = "printed"
    stagnation_a: int = 3  # Ta: iterations without a better best before stage 2 applies
    stagnation_b: int = 3  # Tb: the same for stage 3
    # deposit (formulas 2-3, 7-9; ACS; MMAS)
    deposit: str = "all"
    weakening: bool = True  # formula 9, for deposit="ranked"
    weaken_after: int = 0  # iteration after which formula 9 applies; 0 means n_tb
    # transition and ACS
    q0: float = 0.0  # pseudo-random-proportional rule: P(take the best move)
    local_xi: float = 0.0  # ACS local update strength
    # MMAS
    p_best: float = 0.05
    # remedies for hard maps (not in the paper)
    backtrack: bool = False  # a stuck ant steps back along its walk instead of dying
    # safety
    tau_floor: float = 1e-6
    max_steps: int = 0  # walk bound in moves; 0 means the number of free cells

    def with_overrides(self, **overrides: Any) -> ColonyConfig:
        """A copy with some fields changed, validated; unknown names are an error."""
        known = {f.name for f in fields(self)}
        unknown = sorted(set(overrides) - known)
        if unknown:
            raise InvalidParameter(
                f"unknown colony parameter {', '.join(unknown)}; known: {', '.join(sorted(known - {'label'}))}"
            )
        return dataclasses.replace(self, **overrides)

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if f.type == "int":
                object.__setattr__(self, f.name, _whole(f.name, value))
            elif f.type == "float":
                object.__setattr__(self, f.name, _finite(f.name, value))
            elif f.type == "bool" and not isinstance(value, bool):
                raise InvalidParameter(f"{f.name} must be true or false, got {value!r}")
            elif f.type == "str" and not isinstance(value, str):
                raise InvalidParameter(f"{f.name} must be text, got {value!r}")
        self._check_ranges()

    def _check_ranges(self) -> None:
        def need(ok: bool, message: str) -> None:
            if not ok:
                raise InvalidParameter(message)

        need(self.ants >= 1, f"ants must be a whole number >= 1, got {self.ants}")
        need(self.ants <= 1_000_000, f"ants must be at most 1,000,000, got {self.ants}")
        need(self.iterations >= 1, f"iterations must be a whole number >= 1, got {self.iterations}")
        need(self.iterations <= 10_000_000, f"iterations must be at most 10,000,000, got {self.iterations}")
        need(self.ants * self.iterations <= MAX_WALKS,
             f"ants x iterations must be at most {MAX_WALKS:,} ant walks (hours of work), got "
             f"{self.ants:,} x {self.iterations:,}; use fewer ants or iterations")
        need(self.alpha >= 0, f"alpha must be >= 0, got {self.alpha}")
        need(self.beta >= 0, f"beta must be >= 0, got {self.beta}")
        need(self.q > 0, f"q (pheromone intensity Q) must be > 0, got {self.q}")
        need(self.initial_pheromone >= 0, f"initial_pheromone must be >= 0 (0 = auto), got {self.initial_pheromone}")
        need(0 < self.rho < 1, f"rho must lie strictly between 0 and 1, got {self.rho}")
        need(0 < self.lam <= 1, f"lam (lambda) must lie in (0, 1], got {self.lam}")
        need(1 <= self.n_ta <= self.n_tb, f"need 1 <= n_ta <= n_tb, got n_ta={self.n_ta}, n_tb={self.n_tb}")
        need(self.stagnation_a >= 1 and self.stagnation_b >= 1, "stagnation_a and stagnation_b must be >= 1")
        need(self.weaken_after >= 0, f"weaken_after must be >= 0, got {self.weaken_after}")
        need(0 <= self.q0 <= 1, f"q0 must lie in [0, 1], got {self.q0}")
        need(0 <= self.local_xi < 1, f"local_xi must lie in [0, 1), got {self.local_xi}")
        need(0 < self.p_best < 1, f"p_best must lie strictly between 0 and 1, got {self.p_best}")
        need(self.tau_floor > 0, f"tau_floor must be > 0, got {self.tau_floor}")
        need(self.max_steps >= 0, f"max_steps must be >= 0 (0 = number of free cells), got {self.max_steps}")
        for name, value, choices in (
            ("distance", self.distance, DISTANCES),
            ("direction_reading", self.direction_reading, DIRECTION_READINGS),
            ("evaporation", self.evaporation, EVAPORATIONS),
            ("stage2", self.stage2, STAGE2_READINGS),
            ("deposit", self.deposit, DEPOSITS),
        ):
            need(value in choices, f"{name} must be one of {', '.join(choices)}, got {value!r}")

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


#: the most threads a run may ask for (more than the cores only splits the ants finer)
MAX_THREADS = 1024


def check_threads(threads: Any) -> int:
    """A run's thread count, checked: a whole number from 0 (every core) to :data:`MAX_THREADS`.

    Threads are not a colony parameter (the result does not depend on them), so they live
    beside the config, in ``antpath.plan(threads=)``, not in it.

    Examples
    --------
    >>> check_threads(2)
    2

    Raises
    ------
    InvalidParameter
        When ``threads`` is not a whole number in that range.
    """
    if isinstance(threads, bool) or not isinstance(threads, (int, np.integer)) or not 0 <= threads <= MAX_THREADS:
        raise InvalidParameter(f"threads must be a whole number from 0 (every core) to {MAX_THREADS}, got {threads!r}")
    return int(threads)


def _finite(name: str, value: Any) -> float:
    """A finite float, or InvalidParameter (never a raw ValueError or OverflowError)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InvalidParameter(f"{name} must be a finite number, got {value!r}")
    try:
        number = float(value)
    except OverflowError:
        number = math.inf
    if not math.isfinite(number):
        raise InvalidParameter(f"{name} must be a finite number, got {value!r:.40}")
    return number


def _whole(name: str, value: Any) -> int:
    """A whole number, or InvalidParameter (nan, inf and 2.5 included)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InvalidParameter(f"{name} must be a whole number, got {value!r}")
    if isinstance(value, float) and (not math.isfinite(value) or value != int(value)):
        raise InvalidParameter(f"{name} must be a whole number, got {value!r}")
    return int(value)
