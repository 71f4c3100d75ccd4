"""Assembly: rooms' sweeps in map coordinates, and the final path with its segments.

A :class:`RoomSweep` is one room's lanes in its lane frame plus where that frame sits on
the map; :class:`PathBuilder` strings sweeps, hooks and transits into one 8-connected
path, sharing the joint point of consecutive pieces and labelling index ranges.

Examples
--------
>>> import numpy as np
>>> from antpath.coverage.assemble import PathBuilder
>>> b = PathBuilder()
>>> b.add("transit", np.array([[0, 0], [0, 1]])); b.add("lane", np.array([[0, 1], [1, 1]]))
>>> b.path().tolist(), [(s.kind, s.start, s.end) for s in b.segments]
([[0, 0], [0, 1], [1, 1]], [('transit', 0, 1), ('lane', 1, 2)])
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .lanes import VARIANTS, CellLanes, entry_exit, sweep_path
from .result import Segment


@dataclass(frozen=True, eq=False)
class RoomSweep:
    """One room's cells and lanes; ``offset`` is the map cell of the crop's (0, 0)."""

    room: int
    offset: tuple[int, int]
    transposed: bool
    lanes: list[CellLanes]
    mask: np.ndarray  # the room's cells in the crop (map orientation)
    angle: int  # 0 (lanes along x, rows) or 90 (along y, columns)

    def to_map(self, points) -> np.ndarray:
        """Lane-frame cells to map cells."""
        pts = np.asarray(points, np.int64).reshape(-1, 2)
        if self.transposed:
            pts = pts[:, ::-1]
        return pts + np.array(self.offset)

    def ends(self) -> tuple[np.ndarray, np.ndarray]:
        """Entry and exit map cells of every variant, cell-major: row ``4 i + v``."""
        entries, exits = [], []
        for lanes in self.lanes:
            for v in VARIANTS:
                a, b = entry_exit(lanes, v)
                entries.append(a)
                exits.append(b)
        return self.to_map(entries), self.to_map(exits)

    def sweep(self, cell: int, variant: int) -> tuple[np.ndarray, list[tuple[str, int, int]]]:
        """Map-cell path and pieces of one cell swept one way."""
        pts, pieces = sweep_path(self.lanes[cell], VARIANTS[variant])
        return self.to_map(pts), pieces

    @property
    def n_lanes(self) -> int:
        return sum(cl.n_lanes for cl in self.lanes)


class PathBuilder:
    """Strings pieces into one path (consecutive pieces share their joint point)."""

    def __init__(self) -> None:
        self._parts: list[np.ndarray] = []
        self.segments: list[Segment] = []
        self._n = 0

    @property
    def last(self) -> tuple[int, int] | None:
        if not self._parts:
            return None
        p = self._parts[-1][-1]
        return int(p[0]), int(p[1])

    def add(self, kind: str, points: np.ndarray, pieces: list[tuple[str, int, int]] | None = None) -> None:
        """Append ``points`` (its first point may repeat the current last one) as ``kind``,
        or as the given ``pieces`` (kind, start, end) of it."""
        pts = np.asarray(points, np.int64).reshape(-1, 2)
        if not len(pts):
            return
        skip = 1 if self._n and tuple(pts[0].tolist()) == self.last else 0
        base = self._n - skip  # path index of pts[0]
        if skip and len(pts) == 1:
            return
        self._parts.append(pts[skip:])
        self._n += len(pts) - skip
        for k, a, b in pieces if pieces is not None else [(kind, 0, len(pts) - 1)]:
            start, end = max(base + a, 0), base + b
            if end <= start and self._n > 1:
                continue
            if self.segments and self.segments[-1].kind == k and self.segments[-1].end == start:
                self.segments[-1] = Segment(k, self.segments[-1].start, end)
            else:
                self.segments.append(Segment(k, start, end))

    def path(self) -> np.ndarray:
        return np.concatenate(self._parts) if self._parts else np.zeros((0, 2), np.int64)


def bad_steps(points: np.ndarray, reachable: np.ndarray) -> np.ndarray:
    """Indices ``i`` where step ``i -> i + 1`` is not a valid move (jump, repeat or corner cut).

    Examples
    --------
    >>> import numpy as np
    >>> reach = np.ones((2, 2), bool); reach[0, 1] = False
    >>> bad_steps(np.array([[0, 0], [1, 1], [1, 0]]), reach).tolist()
    [0]
    """
    pts = np.asarray(points, np.int64).reshape(-1, 2)
    if len(pts) < 2:
        return np.zeros(0, np.int64)
    step = np.diff(pts, axis=0)
    big = np.abs(step).max(1)
    bad = big != 1
    diag = (np.abs(step) == 1).all(1)
    a, b = pts[:-1], pts[1:]
    cut = diag & ~(reachable[a[:, 0], b[:, 1]] & reachable[b[:, 0], a[:, 1]])
    return np.flatnonzero(bad | cut)
