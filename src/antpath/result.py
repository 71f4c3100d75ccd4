"""The result every planner returns, exact or colony.

Examples
--------
>>> from antpath.result import PlanResult
>>> r = PlanResult(algorithm="dijkstra", found=True, path=[(0, 0), (1, 1)], length=2 ** 0.5,
...                turns=0, seconds=0.001)
>>> r.to_dict()["path"]
[[0, 0], [1, 1]]
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from .grid import Cell


def json_ready(x: Any) -> Any:
    """``x`` with inf and nan as None and numpy scalars as Python numbers, through dicts and lists.

    >>> json_ready({"gap": float("inf"), "n": [1.5, float("nan")]})
    {'gap': None, 'n': [1.5, None]}
    """
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):
        return {k: json_ready(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [json_ready(v) for v in x]
    if hasattr(x, "item") and not isinstance(x, (str, bytes)):  # numpy scalar
        return json_ready(x.item())
    return x


@dataclass
class PlanResult:
    """A planned path and how it was found.

    ``length`` is in cells (1 straight, sqrt 2 diagonal); ``length_m`` multiplies by the
    map resolution. ``optimal_length`` is the exact optimum under the same move rule,
    filled in by :func:`antpath.plan` so every colony number stands beside the truth.
    Colony planners also fill ``seed``, ``parameters``, ``history``,
    ``first_best_iteration`` and ``compile_seconds``.
    """

    algorithm: str
    found: bool
    path: list[Cell]
    length: float
    turns: int
    seconds: float
    optimal_length: float | None = None
    seed: int | None = None
    resolution: float = 1.0
    parameters: dict[str, Any] = field(default_factory=dict)
    history: dict[str, list] | None = None
    first_best_iteration: int | None = None
    compile_seconds: float = 0.0
    expanded: int | None = None
    #: seconds of the exact yardstick run beside a colony (None: none ran, see ``plan(optimum=)``)
    optimum_seconds: float | None = None
    #: final pheromone (cells x 8) of a colony run, for heat maps; not serialised
    pheromone: Any = field(default=None, repr=False)
    #: with ``plan(smooth=True)``: the path shortened by line of sight (any-angle vertices,
    #: cell centres), its Euclidean length in cells and its turns; ``path`` stays the grid path
    smoothed_path: list | None = None
    smoothed_length: float | None = None
    smoothed_turns: int | None = None

    @property
    def length_m(self) -> float:
        return self.length * self.resolution

    @property
    def gap(self) -> float | None:
        """Relative excess over the exact optimum (0 = optimal)."""
        if not self.found or self.optimal_length is None:
            return None
        if self.optimal_length == 0:  # start == goal
            return 0.0
        return self.length / self.optimal_length - 1.0

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict (inf and nan become None)."""

        out: dict[str, Any] = {
            "algorithm": self.algorithm,
            "found": self.found,
            "path": [[int(r), int(c)] for r, c in self.path],
            "length": self.length if self.found else None,
            "length_m": self.length_m if self.found else None,
            "turns": self.turns,
            "optimal_length": self.optimal_length,
            "gap": self.gap,
            "seconds": self.seconds,
            "optimum_seconds": self.optimum_seconds,
            "compile_seconds": self.compile_seconds,
        }
        if self.seed is not None:
            out["seed"] = self.seed
        if self.expanded is not None:
            out["expanded"] = self.expanded
        if self.parameters:
            out["parameters"] = self.parameters
        if self.first_best_iteration is not None:
            out["first_best_iteration"] = self.first_best_iteration
        if self.history is not None:
            out["history"] = self.history
        if self.smoothed_path is not None:
            out["smoothed_path"] = [[int(r), int(c)] for r, c in self.smoothed_path]
            out["smoothed_length"] = self.smoothed_length
            out["smoothed_length_m"] = None if self.smoothed_length is None else self.smoothed_length * self.resolution
            out["smoothed_turns"] = self.smoothed_turns
        return json_ready(out)
