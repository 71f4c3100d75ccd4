"""Where the coverage tools write: refuse to replace a file antpath did not write.

Every file the generator, the pose export and the coverage figures write carries a
mark naming its kind (``antpath floorplan``, ``antpath poses``, ``antpath figure``):
a YAML comment, a PGM comment, a PNG text chunk, a GIF comment, PDF/SVG metadata, or
the CSV header ``x,y,yaw``. An existing file is replaced only when it bears the mark of
the same kind (a rerun), or with ``force=True``. So a map given as input (a ROS YAML, a
PNG, even a floor plan antpath generated) is never overwritten by a pose file or a
figure by mistake.

Examples
--------
>>> import tempfile, pathlib
>>> from antpath.coverage.outputs import check_output
>>> from antpath.errors import OutputExists
>>> path = pathlib.Path(tempfile.mkdtemp()) / "map.yaml"
>>> _ = path.write_text("image: map.pgm\\nresolution: 0.05\\n")
>>> try:
...     check_output(path, "poses")
... except OutputExists as exc:
...     print(type(exc).__name__, "not written as poses" in str(exc))
OutputExists True
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

from ..errors import InvalidParameter, OutputExists

#: bytes read from each end of a file when looking for the mark
_PEEK = 65536
#: the first line of an antpath pose CSV (no comment line, so any CSV reader takes it)
CSV_HEADER = "x,y,yaw"
#: how an antpath pose JSON (a nav_msgs/Path, no room for a mark) begins
JSON_POSES_PREFIX = b'{"header": {"frame_id": '


def mark(kind: str) -> str:
    """The text that marks a file of ``kind`` as antpath's output."""
    return f"antpath {kind}"


def written_by_antpath(path: Path, kind: str) -> bool:
    """True when ``path`` bears the mark of ``kind`` near its start or its end."""
    try:
        with path.open("rb") as stream:
            head = stream.read(_PEEK)
            size = path.stat().st_size
            tail = b""
            if size > 2 * _PEEK:
                stream.seek(size - _PEEK)
                tail = stream.read(_PEEK)
    except OSError:
        return False
    if kind == "poses" and path.suffix.lower() == ".csv":
        return head.split(b"\n", 1)[0].strip() == CSV_HEADER.encode()
    if kind == "poses" and path.suffix.lower() == ".json":  # JSON has no comments: its shape is the mark
        return head.startswith(JSON_POSES_PREFIX)
    token = mark(kind).encode()
    return token in head or token in tail


def check_output(paths: Path | os.PathLike | Iterable, kind: str, *, force: bool = False) -> list[Path]:
    """Check that every path may be written; return them as Paths.

    Parameters
    ----------
    paths : path or iterable of paths
        The files about to be written.
    kind : str
        The mark an existing file must carry to be replaced (``"floorplan"``, ...).
    force : bool
        Replace existing files whatever wrote them.

    Returns
    -------
    list of Path

    Raises
    ------
    OutputExists
        A path exists and antpath did not write it as ``kind`` (and ``force`` is False).
    InvalidParameter
        A path is a directory.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from antpath.coverage.outputs import check_output, mark
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (folder / "plan.yaml").write_text(f"# {mark('poses')}\\nposes: []\\n")
    >>> [p.name for p in check_output([folder / "plan.yaml", folder / "new.csv"], "poses")]
    ['plan.yaml', 'new.csv']
    """
    if isinstance(paths, (str, os.PathLike)):
        paths = [paths]
    checked = [Path(p) for p in paths]
    for path in checked:
        if path.is_dir():
            raise InvalidParameter(f"{path} is a directory; give a file name to write")
        if path.exists() and not force and not written_by_antpath(path, kind):
            raise OutputExists(
                f"{path} exists and was not written as {kind} by antpath; "
                "choose another name or pass force=True (--force)"
            )
    return checked
