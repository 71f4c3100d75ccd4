"""Map files in and out (stub: the helper building issue 2's loaders replaces this)."""

from __future__ import annotations

from ..errors import UnknownFormat


def load_map(path_or_name, **options):  # pragma: no cover - replaced
    raise UnknownFormat(f"cannot read {path_or_name!r} yet")


def save_map(grid, path, **options):  # pragma: no cover - replaced
    raise UnknownFormat(f"cannot write {path!r} yet")
