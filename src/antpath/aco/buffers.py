"""Zeroed arrays whose memory the system maps page by page, only where a run writes.

A colony run on a big map writes a few rows of its (cells x 8) arrays and the first slots
of its walk buffers. numpy asks the system for huge pages (2 MiB) for arrays of 4 MiB and
more, so every first write there zeroes, and may first compact, 2 MiB; an anonymous
``mmap`` maps ordinary 4 KiB pages, zero-filled on the first write, and costs nothing
where nothing is written.

Examples
--------
>>> from antpath.aco.buffers import lazy_zeros
>>> a = lazy_zeros((1024, 1024, 8))        # 64 MiB of address space, none of it touched
>>> a[3, 4, 5] = 2.0
>>> float(a.sum()), a.dtype, a.flags.c_contiguous
(2.0, dtype('float64'), True)
"""

from __future__ import annotations

import math
import mmap

import numpy as np

#: below this many bytes a plain np.zeros (small arrays get no huge pages anyway)
MAPPED_FROM_BYTES = 1 << 22


def lazy_zeros(shape: int | tuple[int, ...], dtype=np.float64) -> np.ndarray:
    """A C-ordered zeroed array of ``shape``, its pages mapped when first written.

    Raises
    ------
    ValueError
        When ``shape`` has a negative dimension (as :func:`numpy.zeros`).
    """
    shape = (shape,) if isinstance(shape, (int, np.integer)) else tuple(shape)
    dtype = np.dtype(dtype)
    count = math.prod(shape)
    if count * dtype.itemsize < MAPPED_FROM_BYTES:
        return np.zeros(shape, dtype)
    # anonymous memory is zero-filled; the array keeps the map alive, and unmapping it frees it
    return np.frombuffer(mmap.mmap(-1, count * dtype.itemsize), dtype=dtype, count=count).reshape(shape)
