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


def shared_benchmarks(*parts: str) -> Path | None:
    """The third-party benchmark folder ``../shared/benchmarks/<parts>``, or None when absent.

    Looked for beside the working folder first (the README's commands run from the
    repository root, whatever kind of install), then beside the source checkout (an
    editable install run from elsewhere). antpath never ships these maps; commands that
    use them by default leave them out when they are not there.

    >>> shared_benchmarks("no", "such", "folder") is None
    True
    """
    for root in (Path.cwd().parent, Path(__file__).resolve().parents[4]):
        folder = root.joinpath("shared", "benchmarks", *parts)
        if folder.is_dir():
            return folder
    return None
