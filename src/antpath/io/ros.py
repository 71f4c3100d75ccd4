"""ROS map_server maps: a YAML file naming an image, its resolution and origin.

Keys (as ROS ``map_server`` / Nav2 read them):

``image``
    the image, relative to the YAML file's folder (or absolute). Required.
``resolution``
    metres per cell. Required.
``origin``
    ``[x, y, yaw]`` of the lower-left pixel in metres; yaw is ignored (default ``[0, 0, 0]``).
``negate``
    0 or 1: when 1, white means occupied (default 0).
``occupied_thresh``, ``free_thresh``
    occupancy probabilities, ``0 <= free_thresh < occupied_thresh <= 1``
    (defaults 0.65 and 0.196, those of ``map_saver``).
``mode``
    ``trinary`` (default), ``scale`` or ``raw``.

Each pixel value ``v`` (0-255, grayscale) gives an occupancy ``p = (255 - v) / 255``, or
``v / 255`` when negated. ``p > occupied_thresh`` is occupied, ``p < free_thresh`` free,
anything between is unknown. In ``scale`` mode ROS keeps the middle band as a graded
cost; antpath's grid is binary, so that band follows the unknown rule too. In ``raw``
mode the value *is* the occupancy in percent: ``p = v / 100`` for ``v <= 100`` with the
same thresholds, and values above 100 (255 is ROS's -1) are unknown; ``negate`` does
not apply. Unknown cells are blocked unless ``unknown_as_free=True``.

Examples
--------
>>> import tempfile, pathlib, numpy as np
>>> from antpath.grid import GridMap
>>> from antpath.io.ros import load_ros, save_ros
>>> path = pathlib.Path(tempfile.mkdtemp()) / "office.yaml"
>>> save_ros(GridMap(np.eye(2, dtype=bool), resolution=0.05, origin=(1.0, 2.0)), path)
>>> grid = load_ros(path)
>>> grid.blocked.tolist(), grid.resolution, grid.origin
([[True, False], [False, True]], 0.05, (1.0, 2.0))
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import yaml

from ..errors import InvalidMap
from ..grid import GridMap
from ._files import file_status, read_text, write_bytes, write_text
from .image import MAP_MARK, encode_image, read_gray

MODES = ("trinary", "scale", "raw")
DEFAULT_OCCUPIED_THRESH = 0.65
DEFAULT_FREE_THRESH = 0.196
#: pixel values ``map_saver`` writes for free and occupied cells
FREE_PIXEL, OCCUPIED_PIXEL = 254, 0
#: peak bytes per pixel while a ROS map is read: the image, and float64 occupancies and
#: masks in :func:`classify` (measured: 21)
LOAD_BYTES_PER_CELL = 32


#: a number as YAML users write it, which PyYAML (YAML 1.1) may read as a string: 5e-2, 1E3,
#: +.5, 0x1A, 0o17 (ASCII digits only)
_NUMBER = re.compile(r"[-+]?(?:(?:[0-9][0-9_]*)?\.?[0-9_]*(?:[eE][-+]?[0-9]+)?|0x[0-9a-fA-F]+|0o[0-7]+)")


def _yaml_number(text: str) -> float | None:
    """A string PyYAML left unparsed that YAML 1.2 (and map_server's yaml-cpp) reads as a number."""
    text = text.strip()
    if not _NUMBER.fullmatch(text) or not any(ch.isdigit() for ch in text):
        return None
    body = text.lstrip("+-")
    sign = -1.0 if text.startswith("-") else 1.0
    try:
        if body[:2] in ("0x", "0o"):
            return sign * int(body[2:], 16 if body[1] == "x" else 8)
        return float(text.replace("_", ""))
    except (ValueError, OverflowError):
        return None


def _finite(value: object) -> float | None:
    """``value`` as a finite float, or None (bools, other strings, NaN, inf and ints beyond float).

    >>> _finite("5e-2"), _finite(".5"), _finite("+1"), _finite("0x10"), _finite("fast")
    (0.05, 0.5, 1.0, 16.0, None)
    """
    if isinstance(value, str):
        value = _yaml_number(value)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    try:
        number = float(value)  # an int of 400 digits overflows here, not in math.isfinite
    except OverflowError:
        return None
    return number if math.isfinite(number) else None


def _shown(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:60] + "..."


def _number(info: dict, key: str, path: Path, default: float | None = None) -> float:
    if key not in info:
        if default is None:
            raise InvalidMap(f"{path} has no '{key}' key; a ROS map YAML needs 'image' and 'resolution'")
        return default
    number = _finite(info[key])
    if number is None:
        raise InvalidMap(f"{path}: '{key}' must be a number (finite, as a float), got {_shown(info[key])}")
    return number


def read_ros_yaml(path: Path) -> dict:
    """The YAML's settings, checked and with defaults filled in (image as an absolute Path)."""
    text = read_text(path, "a ROS map YAML file")
    try:
        info = yaml.safe_load(text)
    except RecursionError:  # PyYAML composes nested collections recursively
        raise InvalidMap(f"{path}: the YAML nests too deeply; a ROS map YAML is a flat list of keys") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" line {mark.line + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or "malformed YAML"
        raise InvalidMap(f"{path}{where}: {problem}; fix the YAML (keys image, resolution, origin, ...)") from None
    except (ValueError, TypeError, OverflowError) as exc:
        # PyYAML builds scalars with int(), float() and datetime(): a 5000-digit number or
        # the date 2001-13-45 raises ValueError from the constructor, not a YAMLError
        reason = " ".join(str(exc).split())[:120]
        raise InvalidMap(f"{path}: a value cannot be read ({reason}); fix the YAML (keys image, resolution, ...)") from None
    if info is None:
        raise InvalidMap(f"{path} is empty; a ROS map YAML needs at least 'image' and 'resolution'")
    if not isinstance(info, dict):
        raise InvalidMap(f"{path} is not a mapping of keys; a ROS map YAML needs 'image: ...' and 'resolution: ...'")
    if "image" not in info:
        raise InvalidMap(f"{path} has no 'image' key; add 'image: <file>' naming the map image")
    image = info["image"]
    if not isinstance(image, str) or not image.strip():
        raise InvalidMap(f"{path}: 'image' must be a file name, got {_shown(image)}")
    resolution = _number(info, "resolution", path)
    if resolution <= 0:
        raise InvalidMap(f"{path}: 'resolution' must be positive metres per cell, got {resolution}")
    origin = info.get("origin", [0.0, 0.0, 0.0])
    if (
        not isinstance(origin, (list, tuple))
        or len(origin) not in (2, 3)
        or not all(_finite(v) is not None for v in origin)
    ):
        raise InvalidMap(f"{path}: 'origin' must be [x, y, yaw] in metres, got {_shown(origin)}")
    negate = info.get("negate", 0)
    if negate not in (0, 1):  # True/False compare equal to 1/0
        raise InvalidMap(f"{path}: 'negate' must be 0 or 1, got {_shown(negate)}")
    occupied = _number(info, "occupied_thresh", path, DEFAULT_OCCUPIED_THRESH)
    free = _number(info, "free_thresh", path, DEFAULT_FREE_THRESH)
    if not 0.0 <= free < occupied <= 1.0:
        raise InvalidMap(
            f"{path}: thresholds out of range (free_thresh {free}, occupied_thresh {occupied}); "
            "they must satisfy 0 <= free_thresh < occupied_thresh <= 1"
        )
    mode = info.get("mode", "trinary")
    if mode not in MODES:
        raise InvalidMap(f"{path}: unknown mode {_shown(mode)}; use one of {', '.join(MODES)}")
    image_path = Path(image)
    if not image_path.is_absolute():
        # relative to the YAML, never to the current directory
        image_path = path.resolve().parent / image_path
    status = file_status(image_path)  # a name too long is an InvalidMap, not an OSError
    if status is None or not image_path.is_file():
        raise InvalidMap(
            f"{path}: image {_shown(image)} not found (looked for {str(image_path)[:200]}); "
            "'image' is relative to the YAML file's folder"
        )
    return dict(
        image=image_path, resolution=resolution, origin=(float(origin[0]), float(origin[1])),
        negate=bool(negate), occupied_thresh=occupied, free_thresh=free, mode=mode,
    )


def classify(pixels: np.ndarray, *, negate: bool, occupied_thresh: float, free_thresh: float,
             mode: str) -> tuple[np.ndarray, np.ndarray]:
    """(occupied, unknown) masks of a grayscale image under ROS semantics."""
    values = pixels.astype(np.float64)
    if mode == "raw":
        known = values <= 100
        p = np.where(known, values / 100.0, 0.0)
        occupied = known & (p > occupied_thresh)
        unknown = ~known | (known & (p >= free_thresh) & (p <= occupied_thresh))
        return occupied, unknown
    p = values / 255.0 if negate else (255.0 - values) / 255.0
    occupied = p > occupied_thresh
    free = p < free_thresh
    return occupied, ~occupied & ~free


def load_ros(path: Path, unknown_as_free: bool = False) -> GridMap:
    """The map a ROS map_server YAML describes (unknown cells blocked unless ``unknown_as_free``)."""
    return load_ros_counting(path, unknown_as_free)[0]


def load_ros_counting(path: Path, unknown_as_free: bool = False) -> tuple[GridMap, int]:
    """:func:`load_ros`, and the number of unknown cells in the image."""
    info = read_ros_yaml(path)
    pixels = read_gray(info["image"], LOAD_BYTES_PER_CELL)
    occupied, unknown = classify(
        pixels, negate=info["negate"], occupied_thresh=info["occupied_thresh"],
        free_thresh=info["free_thresh"], mode=info["mode"],
    )
    blocked = occupied if unknown_as_free else occupied | unknown
    grid = GridMap(blocked, resolution=info["resolution"], origin=info["origin"], name=path.name,
                   unknown=unknown if unknown.any() else None)
    return grid, int(unknown.sum())


def save_ros(grid: GridMap, path: Path) -> None:
    """Write ``<stem>.yaml`` and the ``<stem>.pgm`` it names, beside each other."""
    image_path = path.with_suffix(".pgm")
    pixels = np.where(grid.blocked, OCCUPIED_PIXEL, FREE_PIXEL).astype(np.uint8)
    write_bytes(image_path, encode_image(pixels, ".pgm"))
    info = {
        "image": image_path.name,
        "mode": "trinary",
        "resolution": float(grid.resolution),
        "origin": [float(grid.origin[0]), float(grid.origin[1]), 0.0],
        "negate": 0,
        "occupied_thresh": DEFAULT_OCCUPIED_THRESH,
        "free_thresh": DEFAULT_FREE_THRESH,
    }
    write_text(path, f"# {MAP_MARK}\n" + yaml.safe_dump(info, sort_keys=False))
