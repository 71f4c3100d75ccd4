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

import math
import os
import warnings
from collections.abc import Callable
from pathlib import Path

import numpy as np

from ..errors import AntpathWarning, InvalidParameter, MapNotFound, OutputExists, UnknownFormat
from ..grid import GridMap, as_grid
from ..outputs import check_output, written_by_antpath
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
    "map_inputs",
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

#: map formats whose files carry antpath's mark (so save_map may replace its own)
_MARKED = (".png", ".pgm", ".yaml", ".yml")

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
    path_or_name: str | os.PathLike | np.ndarray | list,
    *,
    threshold: float | None = None,
    unknown_as_free: bool = False,
    resolution: float | None = None,
) -> GridMap:
    """Read a map, choosing the format from the extension.

    Parameters
    ----------
    path_or_name : str, path or array-like
        A map file, the name of a bundled map (``demo20``, ``demo30``), or a 2-D array
        or list of lists (True / nonzero = obstacle, as 1 in the text format).
    threshold : float, optional
        Images only: a pixel is blocked when darker than ``threshold * 255``
        (default 0.5, i.e. values 0-127 are blocked). Refused for other formats.
    unknown_as_free : bool
        ROS maps only: treat unknown cells (between ``free_thresh`` and
        ``occupied_thresh``) as free instead of blocked. Refused for other formats; an
        :class:`~antpath.errors.AntpathWarning` when the map has no unknown cell.
    resolution : float, optional
        Metres per cell, for a format that declares none (text, .npy, images, .map,
        arrays), so that radii and lengths in metres mean something. A ROS map keeps its
        own; a different value is refused.

    Returns
    -------
    GridMap
        Named after the file (or the bundled map); ROS maps carry their resolution and origin.

    Examples
    --------
    >>> load_map([[0, 1], [0, 0]], resolution=0.05).resolution
    0.05

    Raises
    ------
    MapNotFound
        No such file and no bundled map of that name.
    UnknownFormat
        The extension names no format antpath reads.
    InvalidMap
        The file cannot be read as a map; the message names the file and, where it
        can, the line.
    InvalidParameter
        ``threshold`` for a format that is not an image, ``unknown_as_free`` for one that
        is not a ROS map, a bad ``resolution`` or one that contradicts the ROS YAML's.
    """
    if isinstance(path_or_name, (np.ndarray, list, tuple)):
        _check_format_options("an array", "", threshold, unknown_as_free)
        grid = as_grid(path_or_name)
        return _with_resolution(grid, resolution, "the array") if resolution is not None else grid
    path, name = _resolve(path_or_name)
    suffix = path.suffix.lower()
    _check_format_options(str(path), suffix, threshold, unknown_as_free)
    grid = _read(path, suffix, threshold, unknown_as_free)
    if resolution is not None:
        grid = _with_resolution(grid, resolution, str(path))
    if grid.name != name:
        grid = GridMap(grid.blocked, grid.resolution, grid.origin, name, resolution_declared=grid.resolution_declared,
                       unknown=grid.unknown)
    return grid


def map_inputs(path_or_name: str | os.PathLike) -> list[Path]:
    """The files a map is read from: the file, and for a ROS YAML the image it names.

    What an output must never overwrite (see :mod:`antpath.outputs`).

    Examples
    --------
    >>> [p.name for p in map_inputs("demo20")]
    ['demo20.txt']

    Raises
    ------
    MapNotFound, InvalidMap
        As :func:`load_map` does for the same argument.
    """
    if not isinstance(path_or_name, (str, os.PathLike)):
        return []
    path, _ = _resolve(path_or_name)
    if path.suffix.lower() in (".yaml", ".yml"):
        return [path, ros.read_ros_yaml(path)["image"]]
    return [path]


def _read(path: Path, suffix: str, threshold: float | None, unknown_as_free: bool) -> GridMap:
    if suffix in _TEXT or suffix == ".csv":
        return text.load_text(path)
    if suffix == ".npy":
        return npy.load_npy(path)
    if suffix in image.IMAGE_READ:
        return image.load_image(path, threshold)
    if suffix == ".map":
        return movingai.load_movingai_map(path)
    if suffix in (".yaml", ".yml"):
        grid, unknown = ros.load_ros_counting(path, unknown_as_free)
        if unknown_as_free and unknown == 0:
            warnings.warn(f"--unknown-as-free has no effect: {path} has no unknown cells", AntpathWarning, stacklevel=3)
        return grid
    raise UnknownFormat(
        f"cannot read {path}: unknown extension {path.suffix!r}; "
        f"known map formats: {', '.join(READ_EXTENSIONS)} (or no extension for 0/1 text)"
    )


def _check_format_options(source: str, suffix: str, threshold: float | None, unknown_as_free: bool) -> None:
    """Refuse the options that the map's format ignores (they would be silently dropped)."""
    is_ros = suffix in (".yaml", ".yml")
    if threshold is not None and suffix not in image.IMAGE_READ:
        where = "its YAML's occupied_thresh and free_thresh set the classes" if is_ros else "it has no grey levels"
        raise InvalidParameter(
            f"--threshold applies to image maps ({', '.join(image.IMAGE_READ)}), not to {source}: {where}; "
            "drop --threshold"
        )
    if unknown_as_free and not is_ros:
        raise InvalidParameter(
            f"--unknown-as-free applies to ROS maps (.yaml), whose images mark unknown cells; {source} has none; "
            "drop --unknown-as-free"
        )


def _with_resolution(grid: GridMap, resolution: float, source: str) -> GridMap:
    """``grid`` with a declared resolution (a ROS map's own may only be confirmed)."""
    value = _as_positive(resolution)
    if grid.resolution_declared and value != grid.resolution:
        raise InvalidParameter(
            f"{source} declares resolution {grid.resolution:g} m per cell; --resolution {resolution:g} contradicts it: "
            "drop --resolution"
        )
    return GridMap(grid.blocked, value, grid.origin, grid.name, unknown=grid.unknown)


def _as_positive(value: object) -> float:
    try:
        number = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError, OverflowError):
        number = math.nan
    if isinstance(value, bool) or not math.isfinite(number) or number <= 0:
        raise InvalidParameter(f"resolution must be a positive number of metres per cell, got {value!r}")
    return number


def save_map(grid: GridMap | np.ndarray, path: str | os.PathLike, *, force: bool = False) -> None:
    """Write a map in the format its extension names.

    ``.txt``/``.dat``/no extension: 0/1 rows separated by spaces; ``.csv``: by commas;
    ``.npy``: a bool array; ``.png``/``.pgm``/``.bmp``: black obstacles on white;
    ``.map``: MovingAI (``@`` blocked, ``.`` free); ``.yaml``/``.yml``: a ROS map
    YAML and a ``.pgm`` of the same stem beside it (resolution and origin kept).

    An existing file (perhaps the map this one was read from) is replaced only when
    antpath wrote it, or with ``force=True``. PNG, PGM and ROS YAML maps carry antpath's
    mark (a PNG text chunk, a comment); text, CSV, ``.npy``, BMP and ``.map`` files have no
    room for one, so an existing one is replaced only with ``force=True``.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "m.txt"
    >>> save_map([[0, 1]], path)
    >>> save_map([[1, 1]], path)
    Traceback (most recent call last):
    ...
    antpath.errors.OutputExists: save_map .../m.txt exists and antpath did not write it (or ...
    >>> save_map([[1, 1]], path, force=True)

    Raises
    ------
    UnknownFormat
        The extension names no format antpath writes.
    OutputExists
        A file to write exists and ``force`` is False.
    InvalidParameter
        The file cannot be written (no such folder, permissions).
    """
    grid = as_grid(grid)
    path = Path(path)
    writer = _WRITERS.get(path.suffix.lower())
    if writer is None:
        raise UnknownFormat(
            f"cannot write {path}: unknown extension {path.suffix!r}; "
            f"antpath writes {', '.join(WRITE_EXTENSIONS)} (or no extension for 0/1 text)"
        )
    targets = [path, path.with_suffix(".pgm")] if writer is ros.save_ros else [path]
    for target in targets:
        marked = target.suffix.lower() in _MARKED and written_by_antpath(target)
        if target.exists() and not force and not marked:
            raise OutputExists(
                f"save_map {target} exists and antpath did not write it (or the format carries no mark); "
                "choose another file name, or pass force=True to replace it"
            )
        check_output(target, "save_map", force=True)  # a directory is refused
    writer(grid, path)
