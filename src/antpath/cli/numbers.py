"""Numbers typed on the command line: ASCII digits only.

Python's ``int()`` and ``float()`` also read other scripts' digits (``int("٣")`` is 3) and
underscores (``int("3_0")`` is 30), so a mistyped coordinate became another cell. Every
option that takes whole numbers or coordinates reads them through these.

Examples
--------
>>> ascii_int("-12"), ascii_float("5e-2")
(-12, 0.05)
>>> ascii_int("3_0")
Traceback (most recent call last):
...
ValueError: not a whole number in ASCII digits: '3_0'
"""

from __future__ import annotations

import re

_INTEGER = re.compile(r"[-+]?[0-9]+")
_FLOAT = re.compile(r"[-+]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][-+]?[0-9]+)?|[-+]?(?:inf|nan)", re.IGNORECASE)


def ascii_int(text: str) -> int:
    """``int(text)`` for ASCII digits with an optional sign; anything else is a ValueError.

    >>> ascii_int("+7")
    7

    Raises
    ------
    ValueError
        For other digits, underscores, spaces inside, or no digits.
    """
    if not _INTEGER.fullmatch(text):
        raise ValueError(f"not a whole number in ASCII digits: {text!r}")
    return int(text)


def ascii_float(text: str) -> float:
    """``float(text)`` for ASCII decimal notation (``inf``/``nan`` are left to the caller to refuse).

    >>> ascii_float(".5")
    0.5

    Raises
    ------
    ValueError
        For other digits, underscores or anything ``float()`` would read differently.
    """
    if not _FLOAT.fullmatch(text):
        raise ValueError(f"not a number in ASCII digits: {text!r}")
    return float(text)
