"""Where antpath writes: never over an input, never over a file antpath did not write.

Every command that writes a file (``plan --plot/--animate``, :func:`antpath.save_map`,
the campaign folders of ``reproduce``, ``bench``, ``sweep`` and ``tune``) checks its
targets here before any work starts:

- a target that resolves to an input of the run (the map, the image a ROS YAML names,
  the ``--config`` file) is refused, even with ``force``;
- an existing target that antpath did not write is refused unless ``force`` (``--force``).

**How antpath output is recognised** (by content, not by name): a file is antpath's when
its first or last 64 KiB hold the mark ``antpath`` (:data:`MARK`) followed by what wrote
it (``antpath figure``, ``antpath map``, ``antpath bench``, ...; the word alone, as in
someone's notes, is no mark), or when it is a campaign CSV (its first line starts with
``key,``). Every figure antpath draws carries
the mark in its metadata (PNG text chunk ``Software``, PDF/SVG ``Creator``, a GIF
comment), every report names the ``antpath`` command that wrote it, and the campaign
lock file holds it. Map files carry no mark (the formats have no room for one in
general), so :func:`antpath.save_map` replaces an existing file only with ``force``.

Every file is written **atomically** (:func:`atomic_path`, :func:`write_text_atomic`): to a
temporary file beside the target, moved over it (``os.replace``) only once complete, so an
interrupted or failed run, a full disk or a closed pipe never leaves a half-written file
and never destroys the previous one. :func:`check_writable` checks a target file's folder
before any work (it exists, is a folder and can be written).

An output *folder* (``--out``) must be a folder, or creatable, and writable; a path
that is a file, lies under a file or cannot be written (``/proc/x``, ``/sys/kernel``) is
refused with one line before any run (:func:`check_output_folder`).

Examples
--------
>>> import tempfile, pathlib
>>> from antpath.outputs import check_output
>>> from antpath.errors import OutputExists
>>> folder = pathlib.Path(tempfile.mkdtemp())
>>> (folder / "map.png").write_bytes(b"\\x89PNG a photo") and None
>>> try:
...     check_output(folder / "map.png", "--plot")
... except OutputExists as exc:
...     print("--force" in str(exc))
True
>>> check_output(folder / "new.png", "--plot").name
'new.png'
"""

from __future__ import annotations

import os
import re
import tempfile
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path

from .errors import InvalidParameter, OutputExists, OutputWriteError

#: the bytes that mark a file as antpath's output (figures' metadata, reports, lock files)
MARK = "antpath"
#: bytes read from each end of a file when looking for the mark
_PEEK = 65536
#: how a campaign CSV begins (its first column is the run key)
CSV_PREFIX = b"key,"

PathLike = str | os.PathLike
#: the mark followed by what antpath wrote: "antpath figure", "antpath map", the reports'
#: "antpath reproduce ..." command lines; the word "antpath" alone (in someone's notes) is no mark
_MARKED = re.compile(rb"antpath (?:figure|animation|map|campaign lock|reproduce|bench|sweep|tune|floorplan|poses|cover)")


def mark(kind: str) -> str:
    """The text that marks a file of ``kind`` (``figure``, ``floorplan``, ``poses``, ...) as antpath's.

    >>> mark("poses")
    'antpath poses'
    """
    return f"{MARK} {kind}"


#: formats with no room for a mark, recognised by their shape: kind -> suffix -> how the file begins
_SHAPES = {"poses": {".csv": (b"x,y,yaw\n", b"x,y,yaw,kind\n"), ".json": (b'{"header": {"frame_id": ',)}}


#: how a message names a kind of output
_KIND_WORDS = {"cover": "the JSON of a cover plan"}


def written_by_antpath(path: PathLike, kind: str | None = None) -> bool:
    """True when ``path`` is a file antpath wrote (see the module docstring for the rule).

    With ``kind``, only a file antpath wrote as that kind counts (a pose export never
    replaces a floor plan antpath generated, nor a figure).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "runs.csv"
    >>> _ = p.write_text("key,map\\n")
    >>> written_by_antpath(p), written_by_antpath(p.with_name("absent.csv"))
    (True, False)
    """
    path = Path(path)
    try:
        with path.open("rb") as stream:
            head = stream.read(_PEEK)
            size = os.fstat(stream.fileno()).st_size
            tail = b""
            if size > 2 * _PEEK:
                stream.seek(size - _PEEK)
                tail = stream.read(_PEEK)
    except OSError:
        return False
    if kind is not None:
        shape = _SHAPES.get(kind, {}).get(path.suffix.lower())
        if shape is not None:
            return head.replace(b"\r\n", b"\n").startswith(shape)  # a tuple: any of them
        token = mark(kind).encode()
        return token in head or token in tail
    return head.startswith(CSV_PREFIX) or bool(_MARKED.search(head) or _MARKED.search(tail))


def same_file(a: PathLike, b: PathLike) -> bool:
    """True when ``a`` and ``b`` name the same file (hard links and symlinks included).

    Files that do not exist yet compare by their resolved paths.

    >>> same_file("out/../fig.png", "fig.png"), same_file("a.png", "b.png")
    (True, False)
    """
    try:
        return os.path.samefile(a, b)
    except (OSError, ValueError):
        try:
            return Path(a).resolve() == Path(b).resolve()
        except (OSError, RuntimeError, ValueError):
            return False


def check_output(
    path: PathLike, option: str, *, inputs: Iterable[PathLike] = (), force: bool = False, kind: str | None = None
) -> Path:
    """Check that ``path`` may be written; return it as a Path.

    Parameters
    ----------
    path : path
        The file about to be written.
    option : str
        How the user named it (``"--plot"``, ``"save_map"``), for the message.
    inputs : paths
        The run's input files; a target that is one of them is always refused.
    force : bool
        Replace an existing file antpath did not write.
    kind : str, optional
        Replace only a file antpath wrote as this kind (``"floorplan"``, ``"poses"``, ...).

    Returns
    -------
    Path

    Raises
    ------
    OutputExists
        ``path`` is an input, or exists and antpath did not write it (without ``force``).
    InvalidParameter
        ``path`` is a directory.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> m = pathlib.Path(tempfile.mkdtemp()) / "m.txt"
    >>> _ = m.write_text("0 0\\n")
    >>> check_output(m, "--plot", inputs=[m], force=True)
    Traceback (most recent call last):
    ...
    antpath.errors.OutputExists: --plot ... is an input of this run (...); antpath never overwrites its inputs, ...
    """
    target = Path(path)
    for source in inputs:
        if source is not None and same_file(target, source):
            raise OutputExists(
                f"{option} {target} is an input of this run ({source}); antpath never overwrites its inputs, "
                "choose another file name"
            )
    if target.is_dir():
        raise InvalidParameter(f"{option} {target} is a directory; give a file name to write")
    if target.exists() and not force and not written_by_antpath(target, kind):
        what = "antpath did not write it" if kind is None else f"antpath did not write it as {_KIND_WORDS.get(kind, kind)}"
        raise OutputExists(
            f"{option} {target} exists and {what}; choose another file name, "
            "or pass --force (force=True) to replace it"
        )
    return target


def check_output_folder(path: PathLike, option: str = "--out") -> Path:
    """Create the output folder if needed and check that files can be written in it.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> f = pathlib.Path(tempfile.mkdtemp()) / "notes.txt"
    >>> _ = f.write_text("mine")
    >>> check_output_folder(f / "sub")
    Traceback (most recent call last):
    ...
    antpath.errors.OutputWriteError: --out .../notes.txt/sub lies under .../notes.txt, which is a file; ...

    Raises
    ------
    OutputWriteError
        The path is a file, lies under a file, or the folder cannot be created or written.
    """
    folder = Path(path)
    for parent in [folder, *folder.parents]:
        if parent.exists() and not parent.is_dir():
            where = "is a file" if parent == folder else f"lies under {parent}, which is a file"
            raise OutputWriteError(f"{option} {folder} {where}; name a folder for the outputs")
    try:
        folder.mkdir(parents=True, exist_ok=True)
        # the one sure test of writability (root, read-only mounts, /proc and /sys)
        with tempfile.NamedTemporaryFile(dir=folder, prefix=".antpath-probe-"):
            pass
    except OSError as exc:
        raise OutputWriteError(
            f"{option} {folder} cannot be written ({exc.strerror or exc}); choose a folder you can write to"
        ) from None
    return folder


def check_writable(path: PathLike, option: str) -> Path:
    """Check, before any work, that a file can be written at ``path``: its folder exists,
    is a folder and is writable (a probe file is created and removed there).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> check_writable(folder / "plan.png", "--plot").name
    'plan.png'
    >>> check_writable(folder / "no" / "plan.png", "--plot")
    Traceback (most recent call last):
    ...
    antpath.errors.OutputWriteError: --plot .../no/plan.png: the folder .../no does not exist; create it or write elsewhere

    Raises
    ------
    OutputWriteError
        The folder is missing, is a file, or cannot be written.
    """
    target = Path(path)
    folder = target.parent if str(target.parent) else Path(".")
    if not folder.exists():
        raise OutputWriteError(f"{option} {target}: the folder {folder} does not exist; create it or write elsewhere")
    if not folder.is_dir():
        raise OutputWriteError(f"{option} {target}: {folder} is a file, not a folder; write elsewhere")
    try:
        with tempfile.NamedTemporaryFile(dir=folder, prefix=".antpath-probe-"):
            pass
    except OSError as exc:
        raise OutputWriteError(
            f"{option} {target}: the folder {folder} cannot be written ({exc.strerror or exc}); write elsewhere"
        ) from None
    return target


def _new_file_mode(target: Path) -> int:
    """The mode a plainly created file would get (or the replaced file's own)."""
    try:
        return target.stat().st_mode & 0o777
    except OSError:
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask


@contextmanager
def atomic_path(target: PathLike) -> Iterator[Path]:
    """A temporary path beside ``target`` to write to; moved over ``target`` when the block ends.

    The temporary file keeps the target's extension (writers that go by it still work) and
    gets the mode a new file would. On any exception (Ctrl-C, a full disk, a writer's
    error) it is removed and ``target`` is left as it was: never half written.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "a.txt"
    >>> with atomic_path(out) as tmp:
    ...     _ = tmp.write_text("done")
    ...     out.exists()
    False
    >>> out.read_text(), sorted(p.name for p in out.parent.iterdir())
    ('done', ['a.txt'])

    Raises
    ------
    OSError
        When the temporary file cannot be created or moved (the caller words it).
    """
    target = Path(target)
    fd, name = tempfile.mkstemp(dir=target.parent if str(target.parent) else ".",
                                prefix=f".{target.stem}.", suffix=f".antpath-tmp{target.suffix}")
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        os.chmod(tmp, _new_file_mode(target))
        os.replace(tmp, target)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_text_atomic(path: PathLike, text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` through :func:`atomic_path`.

    >>> import tempfile, pathlib
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "a.csv"
    >>> write_text_atomic(out, "x,y,yaw\\n"); out.read_text()
    'x,y,yaw\\n'

    Raises
    ------
    OSError
        When the file cannot be written (the target is then untouched).
    """
    with atomic_path(path) as tmp:
        with tmp.open("w", encoding="utf-8", newline="") as stream:
            stream.write(text)
            stream.flush()
            os.fsync(stream.fileno())


def figure_save_options(path: PathLike, kind: str = "figure") -> dict:
    """Keyword arguments for matplotlib's ``savefig`` that mark the file as antpath's.

    PNG takes the mark as a text chunk (``Software``), PDF, SVG and PostScript as
    ``Creator``, GIF and JPEG as a comment, TIFF as its description; other formats (WebP,
    raw, ...) have no room for it, so ``{}`` (a rerun over them needs ``--force``).

    >>> figure_save_options("a.png"), figure_save_options("a.webp")
    ({'metadata': {'Software': 'antpath figure'}}, {})
    """
    suffix = Path(path).suffix.lower()
    text = f"{MARK} {kind}"
    if suffix == ".png":
        return {"metadata": {"Software": text}}
    if suffix in (".pdf", ".svg", ".svgz", ".ps", ".eps"):
        return {"metadata": {"Creator": text}}
    if suffix in (".gif", ".jpg", ".jpeg"):
        return {"pil_kwargs": {"comment": text.encode()}}
    if suffix in (".tif", ".tiff"):
        return {"pil_kwargs": {"description": text}}
    return {}
