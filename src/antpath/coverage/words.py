"""How coverage figures are written for people: percentages that never round a miss away,
counts with the right plural.

A coverage of 99.97 % printed with one decimal reads "100.0 %", and a plan that misses
cells looks complete; :func:`percent` adds digits until a value below 100 % (or above 0 %)
reads so.

Examples
--------
>>> from antpath.coverage.words import percent, count
>>> percent(0.9997), percent(0.99997), percent(1.0), percent(0.5)
('99.97', '99.997', '100.00', '50.00')
>>> count(1, "room"), count(8, "zone")
('1 room', '8 zones')
"""

from __future__ import annotations

import math

#: most decimals :func:`percent` adds to show that a value is not 100 % (or 0 %)
MAX_DECIMALS = 6


def percent(fraction: float | None, decimals: int = 2) -> str:
    """``fraction`` as a percentage with ``decimals`` decimals, or more when fewer would
    round a value below 1 up to "100" (or a value above 0 down to "0"); "-" for None/NaN.

    Raises
    ------
    Nothing: any float is written.

    Examples
    --------
    >>> percent(0.99999999), percent(1e-9, 1), percent(None)
    ('99.999999', '0.000000', '-')
    """
    if fraction is None or (isinstance(fraction, float) and math.isnan(fraction)):
        return "-"
    value = 100.0 * float(fraction)
    for d in range(decimals, MAX_DECIMALS + 1):
        text = f"{value:.{d}f}"
        if not (0.0 < fraction < 1.0) or 0.0 < float(text) < 100.0:
            return text
    return text


def count(n: int, noun: str, plural: str | None = None) -> str:
    """``n`` and ``noun``, plural unless ``n`` is 1.

    >>> count(0, "cell"), count(2, "pass", "passes")
    ('0 cells', '2 passes')
    """
    return f"{n} {noun if n == 1 else (plural or noun + 's')}"
