"""Shared file plumbing for the loaders: open a path once, turn OS errors into map errors.

Every loader reads through :func:`read_bytes` or :func:`read_text`, so a missing file,
a directory, a permission problem, binary garbage or a file too large for memory gives
the same one-line :class:`~antpath.errors.AntpathError` whatever the format.

Sizes are checked before anything is allocated: a file (or a header that declares
``height 99999999``) that would need more memory than the machine has is refused up
front with :class:`~antpath.errors.MapTooLarge`, never left to the OS to kill.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path

from ..errors import InvalidMap, InvalidParameter, MapNotFound, MapTooLarge
from ..memory import MEMORY_FRACTION, memory_budget
from ..memory import gib as _gib

#: the most cells a map may have: the neighbour table holds cell indices as int32
MAX_CELLS = 2**31 - 1
#: the most bytes read from a pipe or device (its size is not known beforehand)
MAX_STREAM_BYTES = 256 * 2**20


def check_cells(height: int, width: int, source: str, bytes_per_cell: float) -> None:
    """Refuse a declared map size that cannot be held, before anything is allocated.

    ``bytes_per_cell`` is the loader's own peak memory per cell (measured; see
    docs/errors.md). Raise :class:`MapTooLarge` naming the size.
    """
    cells = int(height) * int(width)
    if cells > MAX_CELLS:
        raise MapTooLarge(
            f"{source} declares a {height}x{width} map ({cells:,} cells); antpath handles at most "
            f"{MAX_CELLS:,} cells (cell indices are 32-bit); use a smaller map"
        )
    need = cells * bytes_per_cell
    budget = memory_budget()
    if need > budget:
        raise MapTooLarge(
            f"{source} declares a {height}x{width} map ({cells:,} cells), which needs about {_gib(need)} "
            f"to load ({bytes_per_cell:g} bytes per cell) but {_gib(budget)} is available "
            f"(80 % of {_gib(budget / MEMORY_FRACTION)}); use a smaller map"
        )


def _os_reason(exc: OSError) -> str:
    return exc.strerror or str(exc)


def file_status(path: Path) -> os.stat_result | None:
    """``os.stat`` of the path, None when it does not exist; other OS errors are :class:`InvalidMap`."""
    try:
        return path.stat()
    except (FileNotFoundError, NotADirectoryError):
        return None
    except ValueError:  # an embedded NUL byte: no such file can exist
        return None
    except PermissionError:
        raise InvalidMap(f"cannot read {path}: permission denied; check the folder's permissions") from None
    except OSError as exc:  # name too long, symlink loop, ...
        raise InvalidMap(f"cannot read {str(path)[:200]!r}: {_os_reason(exc)}; check the path") from None


def read_bytes(path: Path, expansion: float = 1.0) -> bytes:
    """The file's bytes, or an :class:`InvalidMap` saying why they cannot be read.

    ``expansion`` is the loader's peak memory per byte of file: a file whose size times
    it exceeds the memory budget is refused with :class:`MapTooLarge` before it is read.
    Pipes and devices (``/dev/zero``) are read up to :data:`MAX_STREAM_BYTES`.
    """
    status = file_status(path)
    if status is None:
        raise MapNotFound(f"map file {path} not found; check the path")
    if stat.S_ISDIR(status.st_mode):
        raise InvalidMap(f"{path} is a directory, not a map file; give the path of a file inside it")
    budget = memory_budget()
    regular = stat.S_ISREG(status.st_mode)
    if regular and status.st_size * expansion > budget:
        raise MapTooLarge(
            f"{path} is {status.st_size:,} bytes, which needs about {_gib(status.st_size * expansion)} to load "
            f"but {_gib(budget)} is available; use a smaller map"
        )
    limit = status.st_size if regular else min(MAX_STREAM_BYTES, int(min(budget, 2**62) / expansion))
    try:
        if regular:
            data = path.read_bytes()
        else:
            with path.open("rb") as stream:
                # one byte more than allowed tells a stream that goes on (/dev/zero) apart
                data = stream.read(limit + 1)
    except FileNotFoundError:
        raise MapNotFound(f"map file {path} not found; check the path") from None
    except PermissionError:
        raise InvalidMap(f"cannot read {path}: permission denied; check the file's permissions") from None
    except OSError as exc:
        raise InvalidMap(f"cannot read {path}: {_os_reason(exc)}; check the file") from None
    if not regular and len(data) > limit:
        raise MapTooLarge(
            f"{path} is not a regular file and holds more than {limit:,} bytes; "
            "antpath reads at most that much from a pipe or device; save the map to a file"
        )
    return data


def read_text(path: Path, what: str = "a text map", expansion: float = 1.0) -> str:
    """The file decoded as UTF-8 (a BOM is dropped); binary content is an :class:`InvalidMap`."""
    data = read_bytes(path, expansion)
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InvalidMap(
            f"{path} is not {what}: byte {exc.start} is not UTF-8 text (a binary file?); "
            "give a text file or use the extension of its real format"
        ) from None
    if "\x00" in text:
        raise InvalidMap(f"{path} is not {what}: it contains NUL bytes (a binary file?); "
                         "use the extension of its real format")
    return text


def write_bytes(path: Path, data: bytes) -> None:
    """Write a whole file; OS failures become one-line :class:`InvalidParameter` errors."""
    try:
        path.write_bytes(data)
    except OSError as exc:
        raise InvalidParameter(
            f"cannot write {path}: {exc.strerror or exc}; check that the folder exists and is writable"
        ) from None


def write_text(path: Path, text: str) -> None:
    write_bytes(path, text.encode("utf-8"))
