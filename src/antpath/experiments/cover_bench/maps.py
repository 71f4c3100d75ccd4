"""Which floor plans a cover campaign runs on: map files, folders of them, or generated plans.

- A file is a map as :func:`antpath.load_map` reads it (ROS YAML, image, ``.npy``, text).
- A folder means every ROS map YAML under it (sorted, recursively), masks left out (names
  ending in ``_keepout``, ``_speed`` or ``_mask``: Nav2's keepout and speed filters); a
  folder without YAMLs means its images (``.png``, ``.pgm``, ``.bmp``), room labels
  (``*_rooms.*``) left out.
- ``--generate N --seed S`` writes plans ``S, S+1, ..., S+N-1`` of
  :func:`antpath.io.floorplan.generate_floorplan` into ``DIR/maps/plan_<seed>.yaml``
  (+ ``.pgm``), each with its designed rooms as ``plan_<seed>_rooms.png`` (one colour per
  room, black elsewhere): the same (N, S) gives the same bytes, and plan ``S + i`` of
  ``(N, S)`` is plan ``S + i`` of any other N.
- Room labels: the sibling file ``<stem>_rooms.png`` (``.pgm``, ``.bmp`` or ``.npy``)
  beside a map, or one path per map given in order.

Examples
--------
>>> import tempfile, pathlib
>>> from antpath.experiments.cover_bench.maps import generate_maps, collect_maps
>>> folder = pathlib.Path(tempfile.mkdtemp()) / "maps"
>>> paths = generate_maps(2, 5, folder, size_m=(6.0, 5.0), rooms=(1, 2))
>>> [p.name for p in paths]
['plan_5.yaml', 'plan_6.yaml']
>>> [(m.label, pathlib.Path(m.labels).name) for m in collect_maps([folder], room_labels=["auto"])]
[('maps/plan_5', 'plan_5_rooms.png'), ('maps/plan_6', 'plan_6_rooms.png')]
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ...errors import InvalidParameter, OutputWriteError
from ...outputs import check_output, mark
from ..rows import map_label

#: a map's room labels beside it: ``<stem>`` + this + one of LABEL_SUFFIXES
LABELS_SIBLING = "_rooms"
LABEL_SUFFIXES = (".png", ".pgm", ".bmp", ".npy")
#: ROS YAMLs in a folder that are filter masks, not maps
MASK_ENDINGS = ("_keepout", "_speed", "_mask")
FOLDER_IMAGES = (".png", ".pgm", ".bmp")
#: the generated plans' folder inside --out
MAPS_FOLDER = "maps"


@dataclass(frozen=True)
class CoverMap:
    """One floor plan of a campaign.

    ``path`` is absolute (dask workers read it there); ``resolution`` is the
    ``--resolution`` it is loaded with (None: the map declares its own); ``labels`` its
    room labels file, if any.
    """

    path: str
    label: str
    resolution: float | None = None
    labels: str | None = None


# -- files and folders -------------------------------------------------------------------
def _is_mask(path: Path) -> bool:
    return path.stem.lower().endswith(MASK_ENDINGS)


def _is_labels(path: Path) -> bool:
    return path.stem.lower().endswith(LABELS_SIBLING)


def folder_maps(folder: Path) -> list[Path]:
    """The maps a folder stands for (see the module docstring); [] when it holds none.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> folder_maps(pathlib.Path(tempfile.mkdtemp()))
    []

    Raises
    ------
    OSError
        When the folder cannot be listed.
    """
    yamls = sorted(p for p in folder.rglob("*") if p.suffix.lower() in (".yaml", ".yml") and not _is_mask(p))
    if yamls:
        return yamls
    return sorted(p for p in folder.rglob("*") if p.suffix.lower() in FOLDER_IMAGES and not _is_labels(p)
                  and not _is_mask(p))


def expand(paths: Sequence[str | os.PathLike]) -> list[Path]:
    """Map files for the command's MAP arguments, folders expanded, each file once.

    Examples
    --------
    >>> [p.name for p in expand(["a.yaml", "a.yaml"])]
    ['a.yaml']

    Raises
    ------
    InvalidParameter
        A folder that holds no map.
    """
    out: list[Path] = []
    for given in paths:
        path = Path(given)
        if path.is_dir():
            found = folder_maps(path)
            if not found:
                raise InvalidParameter(
                    f"{path} holds no map (no ROS map .yaml, nor a .png, .pgm or .bmp image); give map files "
                    "or a folder of them, or --generate N")
            out.extend(found)
        else:
            out.append(path)
    seen: set[Path] = set()
    return [p for p in out if not (p.resolve() in seen or seen.add(p.resolve()))]


def sibling_labels(map_path: Path) -> Path | None:
    """The room labels file beside a map (``house.yaml`` -> ``house_rooms.png``, ...), or None.

    >>> sibling_labels(Path("no/such/house.yaml")) is None
    True
    """
    for suffix in LABEL_SUFFIXES:
        candidate = map_path.with_name(map_path.stem + LABELS_SIBLING + suffix)
        if candidate.is_file():
            return candidate
    return None


def _labels_for(files: list[Path], room_labels: Sequence[str] | None) -> list[Path | None]:
    """Each file's labels: none asked, the siblings (``["auto"]``) or one path per map."""
    if not room_labels:
        return [None] * len(files)
    if list(room_labels) == ["auto"]:
        out = []
        for f in files:
            found = sibling_labels(f)
            if found is None:
                raise InvalidParameter(
                    f"--room-labels auto: {f} has no room labels beside it ({f.stem}{LABELS_SIBLING}.png, .pgm, "
                    ".bmp or .npy); add one, or give one --room-labels PATH per map")
            out.append(found)
        return out
    if len(room_labels) != len(files):
        raise InvalidParameter(f"--room-labels: {len(room_labels)} given for {len(files)} map"
                               f"{'s' if len(files) != 1 else ''}; give one per map, in order, or 'auto'")
    return [Path(p) for p in room_labels]


def collect_maps(paths: Sequence[str | os.PathLike], *, resolution: float | None = None,
                 room_labels: Sequence[str] | None = None, metric: bool = True) -> list[CoverMap]:
    """Read and check every map (and its room labels) before any run.

    Parameters
    ----------
    paths : MAP arguments (files or folders)
    resolution : float, optional
        Metres per cell for the maps that declare none (images, ``.npy``, text).
    room_labels : ``["auto"]`` or one path per map, optional
    metric : bool
        The radii are in metres: refuse a map without a resolution.

    Raises
    ------
    InvalidParameter
        An empty folder, a map without a resolution (when ``metric``), labels not one per map.
    MapNotFound, InvalidMap
        A map that cannot be read.
    RoomLabelsMismatch
        Labels of another shape than their map.

    Examples
    --------
    >>> collect_maps(["no/such/map.yaml"])
    Traceback (most recent call last):
    ...
    antpath.errors.MapNotFound: map 'no/such/map.yaml' not found: ...
    """
    from ...coverage.per_room import read_room_labels
    from ...io import load_map

    files = expand(paths)
    labels = _labels_for(files, room_labels)
    out = []
    for f, lab in zip(files, labels):
        grid = load_map(f)
        given = None
        if not grid.resolution_declared and resolution is not None:
            given = resolution
            grid = load_map(f, resolution=resolution)
        if metric and not grid.resolution_declared:
            raise InvalidParameter(
                f"--radius-m needs the map's resolution, and {f} declares none (only ROS map YAMLs do); "
                "pass --resolution M (metres per cell) for such maps")
        if lab is not None:
            read_room_labels(lab, grid)  # shape and format checked now, not in a worker
        out.append(CoverMap(str(f.resolve()), map_label(str(f)), given, None if lab is None else str(lab.resolve())))
    return out


# -- generated plans ---------------------------------------------------------------------
def _rooms_png(rooms: np.ndarray, path: Path) -> None:
    """One colour per room (a fixed, seed-free palette), black for walls, doors and outside."""
    from PIL import Image, PngImagePlugin

    n = int(rooms.max())
    palette = np.zeros((n + 1, 3), np.uint8)
    for k in range(1, n + 1):  # distinct, bright colours: golden-ratio steps round the hue circle
        palette[k] = _hue((k * 0.618033988749895) % 1.0)
    info = PngImagePlugin.PngInfo()
    info.add_text("Software", mark("floorplan") + " rooms")
    try:
        Image.fromarray(palette[rooms]).save(path, pnginfo=info)
    except OSError as exc:
        raise OutputWriteError(f"cannot write {path}: {exc.strerror or exc}; check the folder") from None


def _hue(hue: float) -> np.ndarray:
    """An RGB colour of full saturation for ``hue`` in [0, 1) (never black)."""
    x = hue * 6
    rgb = np.clip(np.abs((x + np.array([0.0, 4.0, 2.0])) % 6 - 3) - 1, 0, 1)
    return np.round(55 + 200 * rgb).astype(np.uint8)


def plan_path(folder: Path, seed: int) -> Path:
    """Where generated plan ``seed`` is written: ``folder/plan_<seed>.yaml``.

    >>> plan_path(Path("out/maps"), 7).as_posix()
    'out/maps/plan_7.yaml'
    """
    return folder / f"plan_{seed}.yaml"


def generate_maps(n: int, seed: int, folder: str | os.PathLike, *, size_m: tuple[float, float] = (14.0, 10.0),
                  rooms: tuple[int, int] = (3, 7), force: bool = False) -> list[Path]:
    """Generate plans ``seed .. seed + n - 1`` into ``folder`` (YAML + PGM + room labels PNG).

    Files antpath wrote there before are replaced (by the same bytes); anything else is
    refused (:func:`antpath.outputs.check_output`).

    Returns
    -------
    list of Path
        The maps' YAML files, in seed order.

    Raises
    ------
    InvalidParameter
        ``n`` below 1, a negative seed, or plan parameters out of range.
    OutputExists
        A file of those names that antpath did not write.

    Examples
    --------
    >>> import tempfile
    >>> [p.name for p in generate_maps(1, 0, tempfile.mkdtemp(), size_m=(6.0, 5.0), rooms=(1, 2))]
    ['plan_0.yaml']
    """
    from ...io.floorplan import generate_floorplan, save_floorplan

    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise InvalidParameter(f"--generate must be a whole number >= 1, got {n!r}")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InvalidParameter(f"--seed must be a whole number >= 0, got {seed!r}")
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    out = []
    for s in range(seed, seed + n):
        plan = generate_floorplan(s, width_m=size_m[0], height_m=size_m[1], rooms=rooms)
        path = plan_path(folder, s)
        labels = check_output(path.with_name(path.stem + LABELS_SIBLING + ".png"), "--out", kind="floorplan",
                              force=force)
        save_floorplan(plan, path, force=force)
        _rooms_png(plan.rooms, labels)
        out.append(path)
    return out
