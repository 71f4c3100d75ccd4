"""Moore-neighbour tracing of the outer boundary of a mask's True cells (the wall passes' traces).

:mod:`.walls` traces every room's outer boundary and the boundary around each piece of
furniture with it (clockwise, 8-connected); a diagonal step that would cut a corner is
replaced there by an exact transit.

Examples
--------
>>> import numpy as np
>>> from antpath.coverage.edges import perimeter
>>> room = np.zeros((5, 6), bool); room[1:4, 1:5] = True
>>> loop = perimeter(room)
>>> loop[0].tolist(), loop[-1].tolist(), len(loop)
([1, 1], [1, 1], 11)
"""

from __future__ import annotations

import numpy as np

from ..grid import MOVES


def perimeter(mask: np.ndarray) -> np.ndarray:
    """The closed outer boundary of the True cells of ``mask`` (first point repeated at the end).

    Raises
    ------
    ValueError
        When the mask has no True cell.

    Examples
    --------
    >>> import numpy as np
    >>> perimeter(np.ones((1, 1), bool)).tolist()
    [[0, 0]]
    """
    rows, cols = np.nonzero(mask)
    if len(rows) == 0:
        raise ValueError("an empty room has no perimeter")
    h, w = mask.shape
    start = (int(rows[0]), int(cols[0]))  # topmost, then leftmost: its west neighbour is outside
    moves = MOVES.tolist()  # clockwise from north

    def inside(r: int, c: int) -> bool:
        return 0 <= r < h and 0 <= c < w and bool(mask[r, c])

    loop = [start]
    current, heading = start, 2  # as if arriving eastward along the top edge
    for _ in range(4 * mask.size + 8):
        # scan clockwise starting 90 degrees left of the heading: the outside stays on the left
        for k in range(8):
            d = (heading + 6 + k) % 8
            r, c = current[0] + moves[d][0], current[1] + moves[d][1]
            if inside(r, c):
                current, heading = (r, c), d
                break
        else:  # a single cell
            return np.array([start], np.int64)
        loop.append(current)
        if current == start:
            break
    return np.array(loop, np.int64)
