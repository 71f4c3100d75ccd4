"""Battery sorties: a coverage plan cut into trips dock -> work -> dock, each within the battery.

A robot runs its plan until the battery, less a reserve, would not bring it home; then it
drives back to the dock, charges, returns to where it stopped and goes on. A *sortie* is
the exact transit from the dock to a vertex ``i`` of the plan's path, the path from ``i`` to
a later vertex ``j``, and the exact transit from ``j`` back to the dock; the sorties cut the
path into consecutive pieces (the first starts and the last ends at the dock itself).

The budget is in metres (``budget_m``, of the driven length) or seconds (``budget_s``, of
the driven time under the speeds of ``execution_s``), less ``reserve`` (default 0.2: robot
vacuums head home at 20-30 % charge, and a plan on a map is not the floor). The cut points
are chosen to minimise the total time, charging included (``charge_s`` per dock stop), by
dynamic programming over the path's vertices; the *naive* cut, beside it, goes on until the
next step would break the budget. Transits to and from the dock are exact shortest paths
on the reachable cells; their time counts a half turn at each end (leaving the plan and
rejoining it), and every sortie's cost is re-measured on the path it drives.

Examples
--------
>>> import numpy as np
>>> from antpath.grid import GridMap
>>> from antpath.coverage.planner import cover
>>> from antpath.coverage.sorties import plan_sorties
>>> r = cover(GridMap(np.zeros((12, 30), bool), resolution=0.1), (6, 2), robot_radius=1, order="nn2opt",
...           yardstick=False)
>>> plan = plan_sorties(r, budget_m=12.0)
>>> len(plan.sorties) > 1, all(s.length_m <= 12.0 * 0.8 + 1e-9 for s in plan.sorties)
(True, True)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from ..errors import InvalidParameter
from .evaluate import path_length_cells, rotations
from .transit import MaskGraph

#: the default share of the battery kept back
RESERVE = 0.2


@dataclass(frozen=True)
class Sortie:
    """One trip: plan vertices ``start..end`` driven between the dock legs; metres, seconds, coverage gained."""

    start: int
    end: int
    length_m: float
    seconds: float
    coverage_gained: float
    path: np.ndarray = field(repr=False, compare=False)
    segments: list = field(default_factory=list, repr=False, compare=False)  # kinds along ``path``

    def as_result(self, result):
        """``result`` with this sortie's path and segments (for the poses writer and figures)."""
        return replace(result, path=self.path, segments=self.segments)

    def to_dict(self) -> dict:
        return {"start": self.start, "end": self.end, "length_m": self.length_m, "seconds": self.seconds,
                "coverage_gained": self.coverage_gained}


@dataclass(frozen=True)
class SortiePlan:
    """The sorties of the optimised cut, the naive cut's, and their totals (charging included)."""

    sorties: list[Sortie]
    naive: list[Sortie]
    budget: float
    unit: str  # "m" or "s"
    reserve: float
    charge_s: float

    @property
    def total_s(self) -> float:
        return sum(s.seconds for s in self.sorties) + self.charge_s * (len(self.sorties) - 1)

    @property
    def naive_total_s(self) -> float:
        return sum(s.seconds for s in self.naive) + self.charge_s * (len(self.naive) - 1)

    def to_dict(self) -> dict:
        return {"budget": self.budget, "unit": self.unit, "reserve": self.reserve, "charge_s": self.charge_s,
                "total_s": self.total_s, "naive_total_s": self.naive_total_s,
                "sorties": [s.to_dict() for s in self.sorties], "naive": [s.to_dict() for s in self.naive]}


def check_battery(budget_m, budget_s, reserve, charge_s, flags: bool = False) -> tuple[float, str]:
    """The budget and its unit ("m" or "s"), every number checked.

    Raises
    ------
    InvalidParameter
        One line naming the option (as a flag with ``flags``) and what it takes.

    Examples
    --------
    >>> check_battery(100.0, None, 0.2, 0.0)
    (100.0, 'm')
    """
    m, s, r, c = ("--battery-m", "--battery-s", "--reserve", "--charge-s") if flags else \
        ("budget_m", "budget_s", "reserve", "charge_s")
    if (budget_m is None) == (budget_s is None):
        raise InvalidParameter(f"give the battery as {m} (metres) or {s} (seconds), one of them")
    budget = budget_m if budget_s is None else budget_s
    for name, value, low_open in ((m if budget_s is None else s, budget, True), (c, charge_s, False)):
        ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
        if not ok or value < 0 or (low_open and value == 0):
            raise InvalidParameter(f"{name} must be a finite number {'> 0' if low_open else '>= 0'}, got {value!r}")
    ok = isinstance(reserve, (int, float)) and not isinstance(reserve, bool) and math.isfinite(reserve)
    if not ok or not 0 <= reserve < 1:
        raise InvalidParameter(f"{r} must be a fraction in [0, 1), got {reserve!r}")
    return float(budget), ("m" if budget_s is None else "s")


class _Costs:
    """Prefix costs along the path and the dock legs, in the budget's unit and in seconds."""

    def __init__(self, result, unit: str) -> None:
        p = result.parameters
        self.res = float(result.resolution)
        self.speed, self.turn = float(p.get("speed_mps", 0.3)), float(p.get("turn_speed_radps", 0.52))
        self.path = np.asarray(result.path, np.int64)
        self.graph = MaskGraph(result.reachable)
        self.dock = tuple(int(v) for v in result.start)
        step = np.hypot(*np.diff(self.path, axis=0).T) * self.res if len(self.path) > 1 else np.zeros(0)
        self.metres = np.concatenate([[0.0], np.cumsum(step)])
        turn = np.zeros(len(self.path))
        if len(self.path) > 2:
            d = np.diff(self.path, axis=0)
            h = np.arctan2(d[:, 0], d[:, 1])
            turn[1:-1] = np.abs((np.diff(h) + np.pi) % (2 * np.pi) - np.pi)
        self.turns = np.concatenate([[0.0], np.cumsum(turn)])  # rotation up to each vertex
        legs = self.graph.distances([self.dock], self.path)[0] * self.res
        self.leg_m = legs
        self.unit = unit

    def work(self, i, j, unit: str | None = None) -> np.ndarray:
        metres = self.metres[j] - self.metres[i]
        if (unit or self.unit) == "m":
            return metres
        return metres / self.speed + (self.turns[np.maximum(np.asarray(j) - 1, 0)] - self.turns[i]) / self.turn

    def leg(self, i, unit: str | None = None) -> np.ndarray:
        # a half turn where the robot leaves the plan or rejoins it (the legs' own turns are measured after)
        leg = self.leg_m[i]
        return leg if (unit or self.unit) == "m" else np.where(leg == 0, 0.0, leg / self.speed + math.pi / self.turn)

    def sortie(self, i, j, unit: str | None = None) -> np.ndarray:
        """Cost of the sortie i..j in the budget's unit (or in ``unit``)."""
        return self.leg(i, unit) + self.work(i, j, unit) + self.leg(j, unit)

    def reach_m(self, cap: float) -> float:
        """The most path metres one sortie can hold (its work alone within ``cap``)."""
        return cap if self.unit == "m" else cap * self.speed


def _naive(costs: _Costs, n: int, cap: float) -> list[tuple[int, int]]:
    cuts, i = [], 0
    while i < n - 1:
        j = i + 1
        while j + 1 < n and costs.sortie(i, j + 1) <= cap:
            j += 1
        cuts.append((i, j))
        i = j
    return cuts or [(0, n - 1)]


def _optimal(costs: _Costs, n: int, cap: float, charge_s: float) -> list[tuple[int, int]]:
    """Cuts minimising the total seconds (charging included) with every sortie within ``cap``."""
    best = np.full(n, np.inf)
    back = np.zeros(n, np.int64)
    best[0] = 0.0
    reach = costs.reach_m(cap)
    for j in range(1, n):
        # only vertices within one sortie's worth of path before j can start its sortie
        i = np.arange(int(np.searchsorted(costs.metres, costs.metres[j] - reach - 1e-9)), j)
        if not len(i):
            continue
        ok = costs.sortie(i, j) <= cap
        if not ok.any():
            continue
        total = best[i] + costs.sortie(i, j, "s") + np.where(i > 0, charge_s, 0.0)
        total[~ok] = np.inf
        k = int(np.argmin(total))
        best[j], back[j] = total[k], int(i[k])
    cuts, j = [], n - 1
    while j > 0:
        cuts.append((int(back[j]), j))
        j = int(back[j])
    return cuts[::-1]


def _measured(result, costs: _Costs, cuts: list[tuple[int, int]]) -> list[Sortie]:
    """Each sortie's driven path, length, seconds and new coverage, measured on what it drives."""
    from .evaluate import swept

    out, done = [], np.zeros(result.reachable.shape, bool)
    sweepable = np.asarray(result.sweepable, bool)
    total = max(1, int(sweepable.sum()))
    for i, j in cuts:
        parts = [costs.graph.path(costs.dock, tuple(costs.path[i].tolist())), costs.path[i:j + 1],
                 costs.graph.path(tuple(costs.path[j].tolist()), costs.dock)]
        pts = np.concatenate([parts[0][:-1], parts[1], parts[2][1:]])
        segments = _segments(result.segments, i, j, len(parts[0]) - 1, len(pts) - 1)
        length = path_length_cells(pts) * costs.res
        seconds = length / costs.speed + rotations(pts)[1] / costs.turn
        before = int((done & sweepable).sum())
        swept(costs.path[i:j + 1], done.shape, float(result.parameters.get("robot_radius_cells", 1.0)), done)
        gained = (int((done & sweepable).sum()) - before) / total
        out.append(Sortie(i, j, length, seconds, gained, pts, segments))
    return out


def _segments(segments, i: int, j: int, start: int, last: int) -> list:
    """The plan's segments within vertices i..j, shifted to begin at ``start``, between two transit legs."""
    from .result import Segment

    out = [Segment("transit", 0, start)] if start > 0 else []
    for seg in segments:
        a, b = max(seg.start, i), min(seg.end, j)
        if a < b:
            out.append(Segment(seg.kind, a - i + start, b - i + start))
    end = j - i + start
    if last > end:
        out.append(Segment("transit", end, last))
    return out


def plan_sorties(result, *, budget_m: float | None = None, budget_s: float | None = None,
                 reserve: float = RESERVE, charge_s: float = 0.0, flags: bool = False) -> SortiePlan:
    """Cut ``result`` (a :class:`~antpath.coverage.result.CoverResult`) into battery sorties.

    ``flags`` names the options as the command's flags in messages.

    Raises
    ------
    InvalidParameter
        For a missing or bad budget, reserve or charging time, or a battery too small for the
        smallest round trip that reaches some part of the plan (the message names that minimum).
    """
    budget, unit = check_battery(budget_m, budget_s, reserve, charge_s, flags)
    cap = budget * (1.0 - reserve)
    costs = _Costs(result, unit)
    n = len(costs.path)
    if n < 2:
        return SortiePlan([], [], budget, unit, reserve, charge_s)
    steps = np.arange(n - 1)
    need = float(np.max(costs.sortie(steps, steps + 1)))  # each step must fit in some sortie
    for _ in range(8):
        if need > cap:
            name = ("--battery-m" if unit == "m" else "--battery-s") if flags else \
                ("budget_m" if unit == "m" else "budget_s")
            raise InvalidParameter(
                f"the battery is too small: the smallest round trip that reaches every part of the plan "
                f"takes {need:.1f} {unit}, so {name} must be at least {need / (1.0 - reserve):.1f} {unit} "
                f"with a reserve of {reserve:g}")
        cuts = _optimal(costs, n, cap, charge_s)
        sorties = _measured(result, costs, cuts)
        over = max((s.length_m if unit == "m" else s.seconds) - cap for s in sorties)
        if over <= 1e-9:
            break
        cap -= over  # the legs' own turns were more than the half turns allowed for: plan tighter
    naive = _measured(result, costs, _naive(costs, n, cap))
    return SortiePlan(sorties, naive, budget, unit, reserve, charge_s)
