"""What a coverage plan returns: the path, how much it cleans, what it costs, how it was found.

Every figure follows the contract of docs/coverage.md (admissible, reachable, sweepable,
covered, passes); the ordering's own cost stands beside the yardstick's, as every
``PlanResult`` stands beside the exact optimum.

Examples
--------
>>> import numpy as np
>>> from antpath.coverage.result import CoverResult, Segment
>>> r = CoverResult(path=np.array([[1, 1], [1, 2]]), segments=[Segment("lane", 0, 1)],
...                 coverage=1.0, coverage_free=0.5, overlap=1.0, length_m=0.05)
>>> r.to_dict()["segments"]
[{'kind': 'lane', 'start': 0, 'end': 1}]
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..result import json_ready


@dataclass(frozen=True)
class Segment:
    """Path points ``start..end`` (inclusive indices into ``path``) of one kind.

    ``kind`` is ``"lane"`` (a straight cleaning pass), ``"transit"`` (an exact shortest path
    between two sweeps, or to and from the dock, and inside a cell the joins between lanes
    and the connectors between lanes, the mop-up spots) or ``"edge"`` (a wall pass).
    """

    kind: str
    start: int
    end: int


@dataclass
class CoverResult:
    """A coverage plan. Lengths in metres, angles in radians, times in seconds."""

    path: np.ndarray  # (m, 2) int: the robot centre's cells, in order
    segments: list[Segment]
    coverage: float  # covered sweepable / sweepable
    coverage_free: float  # covered free / all free cells
    overlap: float  # mean passes over covered cells
    length_m: float
    rotations_30: int = 0  # vertex turns over 30 degrees
    total_rotation_rad: float = 0.0
    execution_s: float = 0.0  # length / speed + rotation / turn speed
    transit_m: float = 0.0  # length of the "transit" segments (connectors between lanes included)
    order: str = ""  # ordering method that produced this plan
    order_cost: float | None = None  # transit metres of the chosen order (the GTSP objective)
    yardstick_cost: float | None = None  # the strong solver's cost on the same matrix
    yardstick_method: str = ""  # "exact" (Held-Karp, proven optimal) or the solver's name
    seconds: float = 0.0  # end to end, compile time apart
    compile_seconds: float = 0.0
    stage_seconds: dict[str, float] = field(default_factory=dict)  # rooms, decomposition, ...
    seed: int | None = None
    start: tuple[int, int] | None = None
    resolution: float = 1.0
    origin: tuple[float, float] = (0.0, 0.0)
    map_name: str = ""
    parameters: dict[str, Any] = field(default_factory=dict)
    counts: dict[str, int] = field(default_factory=dict)  # free, reachable, sweepable, covered, rooms, cells, nodes
    history: list[dict] | None = None  # the colony's per-iteration record, when it ordered
    # masks for figures and checks (not serialised): bool / int arrays of the map's shape
    free: Any = field(default=None, repr=False)
    reachable: Any = field(default=None, repr=False)
    sweepable: Any = field(default=None, repr=False)
    covered: Any = field(default=None, repr=False)
    passes: Any = field(default=None, repr=False)  # int: footprint entries per cell
    rooms: Any = field(default=None, repr=False)  # int labels, 0 = no room
    cells: Any = field(default=None, repr=False)  # int decomposition labels, 0 = none
    forbidden: Any = field(default=None, repr=False)  # keepout cells
    # the rooms' ordering problems (GTSPInstance), in visiting order: re-solve them to compare
    # orderings on the very same instances (benchmarks/coverage.py --ablation)
    instances: Any = field(default=None, repr=False)
    # free floor no plan can clean, largest first (antpath.coverage.reach.Unreachable.to_dict():
    # area_m2, cell, xy, reason, fits_robot, rooms, opening_m)
    unreachable: list[dict] = field(default_factory=list)
    # what the user should know (the robot reaches little, a tool wider than the robot), one line each
    warnings: list[str] = field(default_factory=list)

    @property
    def order_gap(self) -> float | None:
        """Relative excess of the order cost over the yardstick's (0 = as good)."""
        if self.order_cost is None or not self.yardstick_cost:
            return None
        return self.order_cost / self.yardstick_cost - 1.0

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict (inf and nan become None; masks left out)."""

        out = {
            "path": np.asarray(self.path, dtype=np.int64).reshape(-1, 2).tolist(),
            "segments": [{"kind": s.kind, "start": s.start, "end": s.end} for s in self.segments],
            "coverage": self.coverage,
            "coverage_free": self.coverage_free,
            "overlap": self.overlap,
            "length_m": self.length_m,
            "rotations_30": self.rotations_30,
            "total_rotation_rad": self.total_rotation_rad,
            "execution_s": self.execution_s,
            "transit_m": self.transit_m,
            "order": self.order,
            "order_cost": self.order_cost,
            "yardstick_cost": self.yardstick_cost,
            "yardstick_method": self.yardstick_method,
            "order_gap": self.order_gap,
            "seconds": self.seconds,
            "compile_seconds": self.compile_seconds,
            "stage_seconds": self.stage_seconds,
            "seed": self.seed,
            "start": list(self.start) if self.start is not None else None,
            "resolution": self.resolution,
            "origin": list(self.origin),
            "map": self.map_name,
            "counts": self.counts,
            "parameters": self.parameters,
            "unreachable": self.unreachable,
            "warnings": self.warnings,
        }
        if self.history is not None:
            out["history"] = self.history
        return json_ready(out)
