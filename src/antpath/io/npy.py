"""NumPy ``.npy`` maps: a 2-D array of 0/1 numbers or booleans, True / 1 blocked.

Examples
--------
>>> import tempfile, pathlib, numpy as np
>>> from antpath.io.npy import load_npy
>>> path = pathlib.Path(tempfile.mkdtemp()) / "room.npy"
>>> np.save(path, np.array([[0, 1], [0, 0]]))
>>> load_npy(path).blocked.tolist()
[[False, True], [False, False]]
"""

from __future__ import annotations

import io
import math
from pathlib import Path

import numpy as np
from numpy.lib import format as npy_format

from ..errors import InvalidMap
from ..grid import GridMap
from ._files import check_cells, read_bytes, write_bytes

#: peak bytes per byte of file while an .npy map is read: the bytes, the array, the mask
LOAD_EXPANSION = 4


def blocked_from_array(array: np.ndarray, source: str) -> np.ndarray:
    """Check an array holds a 0/1 grid and return it as bool; ``source`` names it in errors."""
    if array.ndim != 2:
        raise InvalidMap(f"{source} holds a {array.ndim}-D array of shape {array.shape}; a map needs a 2-D array")
    if array.size == 0:
        raise InvalidMap(f"{source} is empty: its array has shape {array.shape}; a map needs at least one cell")
    if array.dtype == bool:
        return array.astype(bool)
    if not (np.issubdtype(array.dtype, np.integer) or np.issubdtype(array.dtype, np.floating)):
        raise InvalidMap(f"{source} holds values of type {array.dtype}; a map needs 0/1 numbers or booleans")
    if np.issubdtype(array.dtype, np.floating) and np.isnan(array).any():
        row, col = np.argwhere(np.isnan(array))[0]
        raise InvalidMap(f"{source}: cell ({row}, {col}) is NaN; mark each cell 0 (free) or 1 (blocked)")
    bad = ~np.isin(array, (0, 1))
    if bad.any():
        row, col = np.argwhere(bad)[0]
        raise InvalidMap(
            f"{source}: cell ({row}, {col}) holds {array[row, col]!r}, not 0 or 1; "
            "mark each cell 0 (free) or 1 (blocked)"
        )
    return array.astype(bool)


def _check_header(data: bytes, path: Path) -> None:
    """Read the .npy header alone and refuse a declared shape the data cannot back.

    ``np.load`` allocates the whole declared array before it reads the data, so a
    40-byte file declaring shape (100000, 100000) would ask for 80 GB; checking the
    header first turns that into a one-line error.
    """
    stream = io.BytesIO(data)
    try:
        version = npy_format.read_magic(stream)
        if version == (1, 0):
            shape, _, dtype = npy_format.read_array_header_1_0(stream)
        elif version == (2, 0):
            shape, _, dtype = npy_format.read_array_header_2_0(stream)
        else:  # 3.0: a UTF-8 header; numpy has no public reader for it
            shape, _, dtype = npy_format._read_array_header(stream, version)
    except Exception as exc:  # numpy raises ValueError, EOFError, SyntaxError... for bad headers
        reason = " ".join(str(exc).split())[:200] or type(exc).__name__
        raise InvalidMap(f"{path} is not a readable .npy array ({reason}); save it with numpy.save") from None
    if dtype.hasobject:
        raise InvalidMap(f"{path} holds Python objects (a pickle); loading a map never runs code, "
                         "save a 0/1 or bool array with numpy.save")
    if len(shape) == 2:
        check_cells(shape[0], shape[1], str(path), dtype.itemsize + 2)
    need = math.prod(shape) * dtype.itemsize
    have = len(data) - stream.tell()
    if have < need:
        raise InvalidMap(
            f"{path}: its header declares shape {tuple(shape)} of {dtype} ({need:,} bytes of data) "
            f"but the file holds {max(have, 0):,}; the file is truncated or its header is wrong"
        )


def load_npy(path: Path) -> GridMap:
    data = read_bytes(path, LOAD_EXPANSION)
    _check_header(data, path)
    try:
        # no pickles: a map file must never run code
        array = np.load(io.BytesIO(data), allow_pickle=False)
    except Exception as exc:  # numpy raises ValueError, OSError, EOFError... for bad files
        raise InvalidMap(f"{path} is not a readable .npy array ({exc}); save it with numpy.save") from None
    if not isinstance(array, np.ndarray):
        raise InvalidMap(f"{path} holds several arrays (an .npz archive?); save one 2-D array with numpy.save")
    return GridMap(blocked_from_array(array, str(path)), name=path.name)


def save_npy(grid: GridMap, path: Path) -> None:
    buffer = io.BytesIO()
    np.save(buffer, np.asarray(grid.blocked, dtype=bool), allow_pickle=False)
    write_bytes(path, buffer.getvalue())
