"""Assembly: the final path with its segments.

:class:`PathBuilder` strings wall passes, lanes and transits into one 8-connected path,
sharing the joint point of consecutive pieces and labelling index ranges.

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

import numpy as np

from .result import Segment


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

    @property
    def n_points(self) -> int:
        return self._n

    def tail(self, k: int) -> np.ndarray:
        """The last ``k`` points of the path so far."""
        out, need = [], k
        for part in reversed(self._parts):
            if need <= 0:
                break
            out.append(part[-need:])
            need -= len(out[-1])
        return np.concatenate(out[::-1]) if out else np.zeros((0, 2), np.int64)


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
