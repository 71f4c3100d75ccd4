"""Image maps (.png, .pgm, .ppm, .bmp, .jpg) read with pillow: dark cells are obstacles.

The image is converted to 8-bit grayscale (pillow's ``convert("L")``; colour becomes
luminance, alpha is dropped). A pixel is blocked when its value is below
``threshold * 255``; the default 0.5 blocks values 0-127. Row 0 is the top of the image.
Maps are written as black (0) obstacles on white (255).

Only PNG, PGM/PPM/PBM, BMP and JPEG content is decoded, whatever the extension says:
pillow would otherwise try every format it knows (EPS even runs Ghostscript). The
image's declared size is checked against memory before its pixels are decoded.

Examples
--------
>>> import tempfile, pathlib, numpy as np
>>> from antpath.grid import GridMap
>>> from antpath.io.image import load_image, save_image
>>> path = pathlib.Path(tempfile.mkdtemp()) / "room.png"
>>> save_image(GridMap(np.eye(3, dtype=bool)), path)      # black obstacles on white
>>> load_image(path).blocked.astype(int).tolist()
[[1, 0, 0], [0, 1, 0], [0, 0, 1]]
"""

from __future__ import annotations

import io
import math
import warnings
from pathlib import Path

import numpy as np
from PIL import Image, PngImagePlugin, UnidentifiedImageError

from ..errors import AntpathError, InvalidMap, InvalidParameter, MapTooLarge, UnknownFormat
from ..grid import GridMap
from ._files import check_cells, read_bytes, write_bytes

#: extensions read as images
IMAGE_READ = (".png", ".pgm", ".ppm", ".pbm", ".bmp", ".jpg", ".jpeg")
#: extensions written as images (JPEG is lossy, so maps are not saved as JPEG)
IMAGE_WRITE = {".png": "PNG", ".pgm": "PPM", ".bmp": "BMP"}
DEFAULT_THRESHOLD = 0.5
#: pillow formats decoded (content is sniffed, so these cover every IMAGE_READ extension)
DECODED_FORMATS = ("PNG", "PPM", "BMP", "JPEG")
#: peak bytes per pixel while an image is decoded and thresholded: up to 4 for the decoded
#: mode (RGBA, I, F), 1 for the gray copy, 1 for the array, 1 for the mask (measured: 3)
LOAD_BYTES_PER_CELL = 8


def read_gray(path: Path, bytes_per_cell: float = LOAD_BYTES_PER_CELL) -> np.ndarray:
    """The image's pixels as a (rows, cols) uint8 array, or an :class:`InvalidMap`.

    ``bytes_per_cell`` is the caller's peak memory per pixel, checked against the
    image's declared size before its pixels are decoded (:class:`MapTooLarge`).
    """
    data = read_bytes(path)
    try:
        # pillow's own warnings (decompression bomb, malformed chunks) would break the
        # CLI's one-line stderr; the size is checked here instead
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            with Image.open(io.BytesIO(data), formats=DECODED_FORMATS) as image:
                width, height = image.size
                check_cells(height, width, f"image {path}", bytes_per_cell)
                gray = image.convert("L")
                pixels = np.asarray(gray, dtype=np.uint8)
    except AntpathError:
        raise
    except Image.DecompressionBombError as exc:
        raise MapTooLarge(f"image {path} is too large to decode: {exc} Use a smaller map") from None
    except UnidentifiedImageError:
        raise InvalidMap(
            f"cannot read image {path}: pillow does not recognise its content as an image; "
            "give a PNG, PGM or BMP file (or the extension of its real format)"
        ) from None
    except Exception as exc:  # pillow raises UnidentifiedImageError, OSError, SyntaxError, ...
        reason = str(exc).replace("\n", " ") or type(exc).__name__
        raise InvalidMap(f"cannot read image {path}: {reason}; give a PNG, PGM or BMP file") from None
    if pixels.ndim != 2 or pixels.size == 0:
        raise InvalidMap(f"image {path} has no pixels; give a non-empty image")
    return pixels


def check_threshold(threshold: float) -> float:
    try:
        value = float(threshold)
    except (TypeError, ValueError):
        raise InvalidParameter(f"threshold must be a number between 0 and 1, got {threshold!r}") from None
    if not math.isfinite(value) or not 0.0 <= value <= 1.0:
        raise InvalidParameter(
            f"threshold must be a fraction of white between 0 and 1 (0.5 blocks pixels darker than 128), got {threshold!r}"
        )
    return value


def load_image(path: Path, threshold: float | None = None) -> GridMap:
    level = DEFAULT_THRESHOLD if threshold is None else check_threshold(threshold)
    pixels = read_gray(path)
    return GridMap(pixels < level * 255.0, name=path.name)


#: the mark in the maps antpath writes where the format has room (PNG text, PGM and YAML comments)
MAP_MARK = "antpath map"


def encode_image(pixels: np.ndarray, suffix: str) -> bytes:
    """PNG / PGM / BMP bytes of a uint8 grayscale array."""
    fmt = IMAGE_WRITE.get(suffix.lower())
    if fmt is None:
        raise UnknownFormat(
            f"cannot write {suffix} images; save maps as {', '.join(IMAGE_WRITE)} (JPEG would blur the cells)"
        )
    buffer = io.BytesIO()
    image = Image.fromarray(np.ascontiguousarray(pixels, dtype=np.uint8))
    if fmt == "PNG":
        info = PngImagePlugin.PngInfo()
        info.add_text("Software", MAP_MARK)  # antpath.outputs recognises its own maps by it
        image.save(buffer, format=fmt, pnginfo=info)
    else:
        image.save(buffer, format=fmt)
    data = buffer.getvalue()
    if fmt == "PPM" and data[:3] == b"P5\n":  # a PGM header comment, which every reader skips
        data = b"P5\n# " + MAP_MARK.encode() + b"\n" + data[3:]
    return data


def save_image(grid: GridMap, path: Path) -> None:
    pixels = np.where(grid.blocked, 0, 255).astype(np.uint8)
    write_bytes(path, encode_image(pixels, path.suffix))
