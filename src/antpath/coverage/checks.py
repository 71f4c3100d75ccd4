"""Checks of ``cover``'s options before any work: every number finite and in its range, every
switch a bool, and the memory a plan of this map needs, each refused in one line naming the
option (``max_room_m2 ...`` from Python, ``--max-room-m2 ...`` from the command).

:func:`check_cover_options` is what :func:`antpath.cover` and ``antpath cover`` both call;
:func:`check_cover_memory` is the memory guard sized for cover's stages (measured, see
:data:`BYTES_PER_CELL`).

Examples
--------
>>> from antpath.coverage.checks import check_cover_options
>>> check_cover_options({"max_room_m2": 40, "seed": 3})
{'max_room_m2': 40.0, 'seed': 3}
>>> check_cover_options({"max_room_m2": float("nan")}, flags=True)
Traceback (most recent call last):
...
antpath.errors.InvalidParameter: --max-room-m2 must be a number of m^2 from 1 to 1e+06 (or none: ...), got nan
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import InvalidParameter
from ..memory import budget_share, gib, require


@dataclass(frozen=True)
class Rule:
    """What one option accepts: a number in [low, high] (open ends where said), or a bool."""

    kind: str  # "float", "int" or "bool"
    low: float = -math.inf
    high: float = math.inf
    low_open: bool = False
    none: str = ""  # what None means, when None is allowed ("" : not allowed)
    unit: str = ""

    def words(self) -> str:
        """The accepted values in words: ``a number of metres > 0``."""
        if self.kind == "bool":
            return "True or False"
        noun = "a whole number" if self.kind == "int" else "a number"
        unit = f" of {self.unit}" if self.unit else ""
        if math.isinf(self.high):
            bound = f" > {self.low:g}" if self.low_open else f" >= {self.low:g}"
        elif self.low_open:
            bound = f" > {self.low:g} and <= {self.high:g}"
        else:
            bound = f" from {self.low:g} to {self.high:g}"
        return f"{noun}{unit}{bound}"


#: every option of cover() that takes a number or a switch (the others: space.py, rooms.py, the planner)
RULES: dict[str, Rule] = {
    "robot_radius": Rule("float", 0, low_open=True, none="the default radius", unit="cells"),
    "robot_radius_m": Rule("float", 0, low_open=True, none="the default radius", unit="metres"),
    "tool_width": Rule("float", 0, low_open=True, none="2 x radius", unit="cells"),
    "tool_width_m": Rule("float", 0, low_open=True, none="2 x radius", unit="metres"),
    "lane_overlap": Rule("float", 0, 0.99),
    "lane_overlap_m": Rule("float", 0, 10.0, unit="metres"),
    # a cleaning robot drives well under 20 m/s and turns under 50 rad/s: a larger number is
    # another unit (mm/s, deg/s) typed by mistake
    "speed_mps": Rule("float", 0, 20.0, low_open=True, unit="m/s"),
    "turn_speed_radps": Rule("float", 0, 50.0, low_open=True, unit="rad/s"),
    "max_room_m2": Rule("float", 1, 1e6, none="rooms are never cut into zones", unit="m^2"),
    "seed": Rule("int", 0, none="a fresh seed"),
    "yardstick_budget_s": Rule("float", 0, 86400.0, low_open=True, none="no limit", unit="seconds"),
    "thin_tolerance_m": Rule("float", 0, 10.0, none="half a cell", unit="metres"),
    "yardstick": Rule("bool"),
    "edges": Rule("bool"),
    "mopup": Rule("bool"),
    "smooth": Rule("bool"),
}


def flag(name: str) -> str:
    """The command-line spelling of an option: ``max_room_m2`` -> ``--max-room-m2``.

    >>> flag("speed_mps")
    '--speed-mps'
    """
    return "--" + name.replace("_", "-")


def check_option(name: str, value: Any, *, flags: bool = False) -> Any:
    """``value`` checked against ``RULES[name]``: returned as int, float, bool or None.

    Raises
    ------
    InvalidParameter
        One line naming the option (as a flag with ``flags``), what it takes, and the value.

    Examples
    --------
    >>> check_option("speed_mps", 0.5), check_option("seed", None)
    (0.5, None)
    >>> check_option("speed_mps", 300, flags=True)
    Traceback (most recent call last):
    ...
    antpath.errors.InvalidParameter: --speed-mps must be a number of m/s > 0 and <= 20, got 300
    """
    rule = RULES[name]
    if value is None and rule.none:
        return None
    if rule.kind == "bool":
        if isinstance(value, (bool, np.bool_)):
            return bool(value)
        raise _refused(name, value, rule, flags)
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise _refused(name, value, rule, flags)
    if rule.kind == "int" and not isinstance(value, (int, np.integer)):
        raise _refused(name, value, rule, flags)
    number = float(value) if rule.kind == "float" else int(value)
    if not math.isfinite(number) or number < rule.low or number > rule.high or (rule.low_open and number == rule.low):
        raise _refused(name, value, rule, flags)
    return number


def _refused(name: str, value: Any, rule: Rule, flags: bool) -> InvalidParameter:
    spelled = flag(name) if flags else name
    none = f" (or {'none' if flags else 'None'}: {rule.none})" if rule.none and name == "max_room_m2" else ""
    shown = f"{value:g}" if isinstance(value, (float, np.floating)) else repr(value)
    return InvalidParameter(f"{spelled} must be {rule.words()}{none}, got {shown}")


def check_cover_options(options: dict[str, Any], *, flags: bool = False) -> dict[str, Any]:
    """Every option of ``options`` that :data:`RULES` knows, checked (see :func:`check_option`).

    Options it does not know are left to the stage that reads them.

    Raises
    ------
    InvalidParameter
        For the first option out of its range.

    Examples
    --------
    >>> check_cover_options({"lane_overlap": 0.1, "rooms": "auto", "edges": 1})
    Traceback (most recent call last):
    ...
    antpath.errors.InvalidParameter: edges must be True or False, got 1
    """
    return {name: check_option(name, value, flags=flags) for name, value in options.items() if name in RULES}


#: peak bytes per map cell of one cover() (every stage, the yardstick included): 377 on a
#: generated plan of 1000 x 1000 cells, 314 on 2000 x 2000 (``python benchmarks/cover_memory.py``,
#: docs/coverage.md "Memory"), and a margin of about 25 % over the larger
BYTES_PER_CELL = 480


def cover_memory(n_cells: int) -> float:
    """Bytes a plan of a map of ``n_cells`` cells may need (:data:`BYTES_PER_CELL` each).

    >>> cover_memory(1000)
    480000
    """
    return n_cells * BYTES_PER_CELL


def check_cover_memory(n_cells: int, name: str = "") -> None:
    """Refuse, before any work, a map whose plan would not fit in memory.

    Raises
    ------
    MapTooLarge
        Naming the cells, the bytes per cell and the limit (80 % of physical memory).

    Examples
    --------
    >>> check_cover_memory(250_000)   # a 500 x 500 map: nothing happens
    """
    what = f"{name} " if name else ""

    def message(need: float, budget: float) -> str:
        return (f"a coverage plan of map {what}({n_cells:,} cells) needs about {gib(need)} ({BYTES_PER_CELL} bytes "
                f"per cell) but may use at most {gib(budget)} ({budget_share()}); crop the map to the floor, "
                "or use a coarser resolution")

    require(cover_memory(n_cells), message)
