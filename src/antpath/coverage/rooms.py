"""Rooms: the reachable set split into regions cleaned one at a time.

``rooms="auto"`` is the morphological segmentation (distance transform + watershed): the
clearance of the free space is thresholded at half a door width (default door 1.0 m, so
openings up to 1 m wide separate rooms); each connected core above it is a marker, and a
watershed of the negated clearance from these markers, masked to the reachable set, grows
them until they meet in the door openings. Rooms smaller than ``min_room_m2`` (default
1 m^2) are merged into the neighbour they share the longest border with. ``"none"`` is one
room (the reachable set is one component). Labels (an image path or an int array of the
map's shape) give rooms by colour / label; reachable cells with label 0 take the nearest
label. Every room is made 4-connected (a label's separate pieces become separate rooms
before the merge), so a room can be swept without leaving it.

Examples
--------
>>> import numpy as np
>>> from antpath.grid import GridMap
>>> from antpath.coverage.space import configuration_space
>>> from antpath.coverage.rooms import segment_rooms
>>> blocked = np.zeros((20, 41), bool); blocked[:, 20] = True; blocked[9:11, 20] = False
>>> space = configuration_space(GridMap(blocked, resolution=0.1), (10, 5), robot_radius=0.9)
>>> labels = segment_rooms(space, "auto", door_width_m=0.6, min_room_m2=0.5)
>>> int(labels.max()), int(labels[10, 5]), int(labels[10, 35])
(2, 1, 2)
"""

from __future__ import annotations

from contextvars import ContextVar
from pathlib import Path

import numpy as np
from scipy import ndimage

from ..errors import InvalidMap, InvalidParameter, RoomLabelsMismatch
from .space import FOUR, Space

#: rooms above this area are cleaned zone by zone (see :func:`segment_rooms`)
MAX_ROOM_M2 = 150.0
#: ... but zones hold at least this many cells
MIN_ZONE_CELLS = 20_000
#: where :func:`segment_rooms` records its space and its rooms before they are cut into zones,
#: for the report at the public edge of ``cover`` (:mod:`antpath.coverage.public`); None: nowhere
RECORD: ContextVar[dict | None] = ContextVar("antpath_rooms_record", default=None)


def segment_rooms(space: Space, rooms="auto", *, door_width_m: float = 1.0, min_room_m2: float = 1.0,
                  max_room_m2: float | None = MAX_ROOM_M2) -> np.ndarray:
    """Room labels 1..k on the reachable cells (0 elsewhere).

    Parameters
    ----------
    space : Space
    rooms : "auto", "none", path or int array
        See the module docstring.
    door_width_m : float
        Widest opening that still separates two rooms (``auto``); in cells on a map of
        resolution 1.
    min_room_m2 : float
        Smaller rooms are merged into a neighbour.
    max_room_m2 : float or None
        Larger rooms are cut into square zones of about this area, and at least
        ``MIN_ZONE_CELLS`` cells (a warehouse hall is cleaned zone by zone; it also bounds
        the ordering problem and its cost matrix). None keeps them whole.

    Raises
    ------
    RoomLabelsMismatch
        When a labels image or array does not have the map's shape.
    InvalidParameter
        When ``rooms`` is none of the above.

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.grid import GridMap
    >>> from antpath.coverage.space import configuration_space
    >>> space = configuration_space(GridMap(np.zeros((6, 6), bool)), robot_radius=1)
    >>> segment_rooms(space, "none").max()
    np.int64(1)
    """
    reachable = space.reachable
    res = space.grid.resolution
    given = None
    if isinstance(rooms, str) and rooms == "auto":
        labels = _watershed(space, door_width_m / 2 / res)
    elif isinstance(rooms, str) and rooms == "none":
        labels = reachable.astype(np.int64)
    elif isinstance(rooms, (str, Path, np.ndarray, list)):
        labels = given = _given(rooms, space)
    else:
        raise InvalidParameter(f"rooms must be 'auto', 'none', a labels image path or an int array, got {rooms!r}")
    min_cells = max(1, int(round(min_room_m2 / res**2)))
    labels = _merge_small(_split_pieces(np.where(reachable, labels, 0)), min_cells)
    record = RECORD.get()
    if record is not None:  # the rooms as found, before any zones: "1 room in 8 zones"
        record.update(space=space, rooms=labels, given=given)
    if max_room_m2 is not None:
        # never below MIN_ZONE_CELLS: the zones bound the work, maps without a metric scale too
        labels = _zones(labels, max(MIN_ZONE_CELLS, 4 * min_cells, int(round(max_room_m2 / res**2))), min_cells)
    if record is not None:
        record["zones"] = int(labels.max())
    return labels


def _zones(labels: np.ndarray, max_cells: int, min_cells: int) -> np.ndarray:
    """Cut rooms over ``max_cells`` into square zones (then pieces, small ones merged)."""
    sizes = np.bincount(labels.ravel())
    if len(sizes) < 2 or sizes[1:].max() <= max_cells:
        return labels
    side = int(np.ceil(np.sqrt(max_cells)))
    rows, cols = np.indices(labels.shape)
    tile = (rows // side) * (labels.shape[1] // side + 1) + cols // side + 1
    big = np.flatnonzero(sizes > max_cells)
    big = big[big > 0]
    # each big room's cells get a label per (room, tile); other rooms keep theirs
    key = np.where(np.isin(labels, big), labels * (tile.max() + 1) + tile, labels * (tile.max() + 1))
    return _merge_small(_split_pieces(_dense(np.where(labels > 0, key, 0))), min_cells)


def _watershed(space: Space, half_door: float) -> np.ndarray:
    from skimage.segmentation import watershed

    reachable = space.reachable
    markers, _ = ndimage.label((space.clearance > half_door) & reachable, structure=FOUR)
    labels = watershed(-space.clearance, markers, mask=reachable, connectivity=1)
    # reachable pockets that no marker floods (a component without a wide core)
    rest, n_rest = ndimage.label(reachable & (labels == 0), structure=FOUR)
    return np.where(rest > 0, rest + labels.max(), labels)


def _given(rooms, space: Space) -> np.ndarray:
    if isinstance(rooms, (str, Path)):
        arr = read_labels(Path(rooms))
        name = f"room labels {rooms}"
    else:
        arr = np.asarray(rooms)
        name = "room labels"
        if arr.ndim != 2 or arr.dtype.kind not in "biu":
            raise RoomLabelsMismatch("room labels must be a 2-D array of integer labels (0 = no room)")
    if arr.shape != space.shape:
        raise RoomLabelsMismatch(
            f"{name} are {arr.shape[0]}x{arr.shape[1]} but the map is {space.shape[0]}x{space.shape[1]}; "
            "a labels image must have the map's size"
        )
    labels = arr.astype(np.int64)
    unlabelled = space.reachable & (labels <= 0)
    if unlabelled.all() or not (space.reachable & (labels > 0)).any():
        return space.reachable.astype(np.int64)
    if unlabelled.any():
        # reachable cells without a label take the nearest labelled reachable cell's
        idx = ndimage.distance_transform_edt(~(space.reachable & (labels > 0)), return_distances=False,
                                             return_indices=True)
        labels = np.where(unlabelled, labels[idx[0], idx[1]], labels)
    return labels


def read_labels(path: Path, black_is_room: bool = True) -> np.ndarray:
    """Room labels from a ``.npy`` or an image (each distinct colour a room, 1..k; black 0 unless ``black_is_room``).

    Raises
    ------
    InvalidMap
        A file that cannot be read.

    Examples
    --------
    >>> import numpy as np, tempfile, pathlib
    >>> f = pathlib.Path(tempfile.mkdtemp()) / "l.npy"; np.save(f, np.array([[1, 2]]))
    >>> read_labels(f).tolist()
    [[1, 2]]
    """
    if path.suffix.lower() == ".npy":
        try:
            return np.load(path, allow_pickle=False)
        except (OSError, ValueError) as exc:
            raise InvalidMap(f"cannot read room labels {path}: {exc}") from None
    try:
        from PIL import Image

        with Image.open(path) as im:
            pixels = np.asarray(im.convert("RGB"))
    except (OSError, ValueError) as exc:
        raise InvalidMap(f"cannot read room labels image {path}: {exc}") from None
    # every distinct colour is a room
    flat = pixels.reshape(-1, 3).astype(np.int64)
    key = (flat[:, 0] << 16) | (flat[:, 1] << 8) | flat[:, 2]
    colours, inverse = np.unique(key, return_inverse=True)  # colours are sparse 24-bit keys: sort them
    # black (key 0) sorts first: with black_is_room False it is label 0, no room
    return inverse.reshape(pixels.shape[:2]) + (1 if black_is_room or colours[0] != 0 else 0)


def _split_pieces(labels: np.ndarray) -> np.ndarray:
    """Each 4-connected piece of each label becomes its own label 1..k."""
    out = np.zeros(labels.shape, np.int64)
    top = 0
    for k, box in enumerate(ndimage.find_objects(labels), start=1):
        if box is None:
            continue
        pieces, n = ndimage.label(labels[box] == k, structure=FOUR)
        out[box] = np.where(pieces > 0, pieces + top, out[box])
        top += n
    return out


def _merge_small(labels: np.ndarray, min_cells: int) -> np.ndarray:
    """Merge rooms under ``min_cells`` into the neighbour with the longest shared border."""
    labels = labels.copy()
    sizes = np.bincount(labels.ravel())
    sizes[0] = 0
    boxes = [None, *ndimage.find_objects(labels)]
    while True:
        live = np.flatnonzero(sizes)
        small = live[sizes[live] < min_cells]
        if len(live) <= 1 or len(small) == 0:
            break
        k = int(small[np.argmin(sizes[small])])
        box = _grow(boxes[k], labels.shape)
        part = labels[box]
        ring = ndimage.binary_dilation(part == k, FOUR) & (part != k) & (part > 0)
        if not ring.any():  # an island: nothing to merge into (cannot happen on one component)
            sizes[k] = min_cells  # leave it as it is
            continue
        target = int(np.bincount(part[ring]).argmax())
        part[part == k] = target
        sizes[target] += sizes[k]
        sizes[k] = 0
        boxes[target] = tuple(slice(min(a.start, b.start), max(a.stop, b.stop)) for a, b in zip(boxes[target], boxes[k]))
    return _dense(labels)


def _dense(labels: np.ndarray) -> np.ndarray:
    """Labels renumbered 1..k in order (0 stays 0); bincount, not a sort."""
    present = np.bincount(labels.ravel()) > 0
    present[0] = True
    return (np.cumsum(present) - 1)[labels]


def _grow(box: tuple[slice, slice], shape: tuple[int, int]) -> tuple[slice, slice]:
    return tuple(slice(max(0, s.start - 1), min(n, s.stop + 1)) for s, n in zip(box, shape))
