"""Parameter checks shared by the ordering solvers (seed, ranges), so no solver imports another's entry point.

Examples
--------
>>> from antpath.coverage.order.checks import check_seed
>>> check_seed(7)
7
"""

from __future__ import annotations

import math

import numpy as np

from ...errors import InvalidParameter


def check_seed(seed) -> int | None:
    """``seed`` as an int (None stays None).

    Raises
    ------
    InvalidParameter
        When it is not a whole number >= 0.

    Examples
    --------
    >>> check_seed(3), check_seed(None)
    (3, None)
    """
    if seed is None:
        return None
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InvalidParameter(f"seed must be a whole number >= 0, got {seed!r}")
    return int(seed)


def check_range(name: str, value, kind: str, low: float, high: float):
    """``value`` checked to be an ``kind`` ("int" or "float") in [low, high].

    Raises
    ------
    InvalidParameter
        One line naming the parameter and its range.

    Examples
    --------
    >>> check_range("ants", 0, "int", 1, 10)
    Traceback (most recent call last):
    ...
    antpath.errors.InvalidParameter: ants must be a whole number in [1, 10], got 0
    """
    if kind == "int":
        ok = isinstance(value, (int, np.integer)) and not isinstance(value, bool) and low <= value <= high
        if not ok:
            raise InvalidParameter(f"{name} must be a whole number in [{low}, {high}], got {value!r}")
        return int(value)
    ok = (isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool)
          and math.isfinite(value) and low <= value <= high)
    if not ok:
        raise InvalidParameter(f"{name} must be a number in [{low}, {high}], got {value!r}")
    return float(value)
