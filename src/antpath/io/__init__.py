"""Map files in and out: one small module per format, chosen by the file's extension.

=================  ==============================  =====================
extension          format                          module
=================  ==============================  =====================
.txt .dat (none)   0/1 text matrix (MATLAB paste)  :mod:`.text`
.csv               0/1 comma separated             :mod:`.text`
.npy               NumPy 2-D 0/1 or bool array     :mod:`.npy`
.png .pgm .bmp     image, dark = blocked           :mod:`.image`
.map               MovingAI benchmark grid         :mod:`.movingai`
.yaml .yml         ROS map_server YAML + image     :mod:`.ros`
=================  ==============================  =====================

Row 0 is the first line of a text file and the top row of an image. A bundled map
name (see :func:`bundled_names`) works wherever a path does.

Examples
--------
>>> from antpath.io import load_map, bundled_names
>>> bundled_names()
['demo20', 'demo30']
>>> g = load_map("demo20")
>>> g.shape, g.name
((20, 20), 'demo20')
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

import numpy as np

from ..errors import InvalidParameter, MapNotFound, UnknownFormat
from ..grid import GridMap
from . import image, movingai, npy, ros, text
from ._files import file_status
from .bundled import bundled_names, bundled_path
from .movingai import Scenario, load_movingai_map, read_scen, scen_map_path

__all__ = [
    "Scenario",
    "bundled_names",
    "bundled_path",
    "load_map",
    "load_movingai_map",
    "read_scen",
    "save_map",
    "scen_map_path",
]

_TEXT = ("", ".txt", ".dat")

#: extension -> writer
_WRITERS: dict[str, Callable[[GridMap, Path], None]] = {
    **{ext: text.save_text for ext in _TEXT},
    ".csv": text.save_text,
    ".npy": npy.save_npy,
    **{ext: image.save_image for ext in image.IMAGE_WRITE},
    ".map": movingai.save_movingai,
    ".yaml": ros.save_ros,
    ".yml": ros.save_ros,
}

READ_EXTENSIONS = (*_TEXT[1:], ".csv", ".npy", *image.IMAGE_READ, ".map", ".yaml", ".yml")
WRITE_EXTENSIONS = tuple(ext for ext in _WRITERS if ext)


def _resolve(path_or_name: str | os.PathLike) -> tuple[Path, str]:
    """The file to read and the name the map gets (file name, or the bundled name)."""
    if isinstance(path_or_name, bytes) or not isinstance(path_or_name, (str, os.PathLike)):
        raise InvalidParameter(
            f"a map is a file path or a bundled map name (a str or path), got {type(path_or_name).__name__}"
        )
    path = Path(path_or_name)
    # file_status: a name too long or a symlink loop is a one-line InvalidMap, not an OSError
    if file_status(path) is not None:
        return path, path.name
    # a bare name (no folder) that names a bundled map, given as str or Path
    name = os.fspath(path_or_name)
    if isinstance(name, str) and path.parent == Path(".") and name.removesuffix(".txt") in bundled_names():
        name = name.removesuffix(".txt")
        return bundled_path(name), name
    shown = str(path_or_name) if len(str(path_or_name)) <= 200 else str(path_or_name)[:200] + "..."
    raise MapNotFound(
        f"map {shown!r} not found: no such file, and not a bundled map "
        f"(bundled maps: {', '.join(bundled_names())}); check the path"
    )


def load_map(
    path_or_name: str | os.PathLike, *, threshold: float | None = None, unknown_as_free: bool = False
) -> GridMap:
    """Read a map, choosing the format from the extension.

    Parameters
    ----------
    path_or_name : str or path
        A map file, or the name of a bundled map (``demo20``, ``demo30``).
    threshold : float, optional
        Images only: a pixel is blocked when darker than ``threshold * 255``
        (default 0.5, i.e. values 0-127 are blocked).
    unknown_as_free : bool
        ROS maps only: treat unknown cells (between ``free_thresh`` and
        ``occupied_thresh``) as free instead of blocked.

    Returns
    -------
    GridMap
        Named after the file (or the bundled map); ROS maps carry their resolution and origin.

    Raises
    ------
    MapNotFound
        No such file and no bundled map of that name.
    UnknownFormat
        The extension names no format antpath reads.
    InvalidMap
        The file cannot be read as a map; the message names the file and, where it
        can, the line.
    """
    path, name = _resolve(path_or_name)
    suffix = path.suffix.lower()
    if suffix in _TEXT or suffix == ".csv":
        grid = text.load_text(path)
    elif suffix == ".npy":
        grid = npy.load_npy(path)
    elif suffix in image.IMAGE_READ:
        grid = image.load_image(path, threshold)
    elif suffix == ".map":
        grid = movingai.load_movingai_map(path)
    elif suffix in (".yaml", ".yml"):
        grid = ros.load_ros(path, unknown_as_free)
    else:
        raise UnknownFormat(
            f"cannot read {path}: unknown extension {path.suffix!r}; "
            f"known map formats: {', '.join(READ_EXTENSIONS)} (or no extension for 0/1 text)"
        )
    if grid.name != name:
        grid = GridMap(grid.blocked, grid.resolution, grid.origin, name)
    return grid


def save_map(grid: GridMap | np.ndarray, path: str | os.PathLike) -> None:
    """Write a map in the format its extension names.

    ``.txt``/``.dat``/no extension: 0/1 rows separated by spaces; ``.csv``: by commas;
    ``.npy``: a bool array; ``.png``/``.pgm``/``.bmp``: black obstacles on white;
    ``.map``: MovingAI (``@`` blocked, ``.`` free); ``.yaml``/``.yml``: a ROS map
    YAML and a ``.pgm`` of the same stem beside it (resolution and origin kept).
    """
    if not isinstance(grid, GridMap):
        grid = GridMap(np.asarray(grid))
    path = Path(path)
    writer = _WRITERS.get(path.suffix.lower())
    if writer is None:
        raise UnknownFormat(
            f"cannot write {path}: unknown extension {path.suffix!r}; "
            f"antpath writes {', '.join(WRITE_EXTENSIONS)} (or no extension for 0/1 text)"
        )
    writer(grid, path)
