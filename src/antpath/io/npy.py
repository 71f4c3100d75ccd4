"""NumPy ``.npy`` maps: a 2-D array of 0/1 numbers or booleans, True / 1 blocked."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from ..errors import InvalidMap
from ..grid import GridMap
from ._files import read_bytes, write_bytes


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


def load_npy(path: Path) -> GridMap:
    data = read_bytes(path)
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
