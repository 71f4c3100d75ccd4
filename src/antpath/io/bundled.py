"""Maps shipped with antpath (``src/antpath/data/<name>.txt``), usable wherever a path is.

Examples
--------
>>> from antpath.io.bundled import bundled_names, bundled_path
>>> bundled_names()
['demo20', 'demo30']
>>> bundled_path("demo20").name
'demo20.txt'
"""

from __future__ import annotations

from pathlib import Path

from ..errors import MapNotFound

DATA_DIR = Path(__file__).resolve().parents[1] / "data"


def bundled_names() -> list[str]:
    """Names of the bundled maps, sorted (``demo20``, ``demo30``)."""
    return sorted(p.stem for p in DATA_DIR.glob("*.txt"))


def bundled_path(name: str) -> Path:
    """The file of a bundled map; ``demo20`` and ``demo20.txt`` both work."""
    stem = name[:-4] if name.endswith(".txt") else name
    path = DATA_DIR / f"{stem}.txt"
    if stem not in bundled_names():
        raise MapNotFound(f"no bundled map named {name!r}; bundled maps: {', '.join(bundled_names())}")
    return path
