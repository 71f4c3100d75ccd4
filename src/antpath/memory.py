"""How much memory a map may take: refuse up front what the machine cannot hold.

A map or a run that would need more than 80 % of physical memory is refused with
:class:`~antpath.errors.MapTooLarge`, naming the size, before anything is allocated,
rather than being killed by the OS halfway (docs/errors.md has the bytes per cell).

Examples
--------
>>> from antpath.memory import require
>>> require(1024, lambda need, budget: f"needs {need} bytes")  # fits: nothing happens
"""

from __future__ import annotations

import os
from collections.abc import Callable

from .errors import MapTooLarge

#: fraction of physical memory a map or a run may plan to use
MEMORY_FRACTION = 0.8


def physical_memory() -> int | None:
    """Bytes of physical memory, or None where the OS does not say."""
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):  # pragma: no cover - non-POSIX
        return None


def memory_budget() -> float:
    """Bytes one map or run may use: 80 % of physical memory (infinite where unknown)."""
    total = physical_memory()
    return float("inf") if total is None else MEMORY_FRACTION * total


def budget_share() -> str:
    """The limit the guards apply, in words: ``"80 % of the machine's 23.5 GiB"``.

    >>> "%" in budget_share()
    True
    """
    total = physical_memory()
    if total is None:  # pragma: no cover - non-POSIX
        return "the machine's memory is unknown"
    return f"{MEMORY_FRACTION:.0%} of the machine's {gib(total)}".replace("%", " %", 1)


def gib(n: float) -> str:
    return f"{n / 2**30:.1f} GiB"


def require(need: float, message: Callable[[float, float], str]) -> None:
    """Raise MapTooLarge with ``message(need, budget)`` when ``need`` bytes exceed the budget."""
    budget = memory_budget()
    if need > budget:
        raise MapTooLarge(message(need, budget))
