"""Shared file plumbing for the loaders: open a path once, turn OS errors into map errors.

Every loader reads through :func:`read_bytes` or :func:`read_text`, so a missing file,
a directory, a permission problem or binary garbage gives the same one-line
:class:`~antpath.errors.InvalidMap` whatever the format.
"""

from __future__ import annotations

from pathlib import Path

from ..errors import InvalidMap, InvalidParameter, MapNotFound


def read_bytes(path: Path) -> bytes:
    """The file's bytes, or an :class:`InvalidMap` saying why they cannot be read."""
    if path.is_dir():
        raise InvalidMap(f"{path} is a directory, not a map file; give the path of a file inside it")
    try:
        return path.read_bytes()
    except FileNotFoundError:
        raise MapNotFound(f"map file {path} not found; check the path") from None
    except PermissionError:
        raise InvalidMap(f"cannot read {path}: permission denied; check the file's permissions") from None
    except OSError as exc:
        raise InvalidMap(f"cannot read {path}: {exc.strerror or exc}; check the file") from None


def read_text(path: Path, what: str = "a text map") -> str:
    """The file decoded as UTF-8 (a BOM is dropped); binary content is an :class:`InvalidMap`."""
    data = read_bytes(path)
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
