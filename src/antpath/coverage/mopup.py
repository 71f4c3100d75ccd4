"""Mop-up: spots from which the robot's footprint reaches what the wall passes and lanes left.

Every still unswept cell has a nearest reachable cell, within r of it (that is what makes
it sweepable). Spots are chosen greedily: the first unswept cell not yet within r of a
chosen spot gives its nearest reachable cell as the next spot. A spot is kept only when it
sweeps at least ``min_cells`` cells: driving to a spot and back for one cell costs more
time than the cell is worth (the rule a robot vacuum's firmware applies too), and the cells
given up that way are what `coverage` below 100 % counts.

Examples
--------
>>> import numpy as np
>>> from antpath.coverage.mopup import spots
>>> left = np.zeros((5, 5), bool); left[0, 0] = left[0, 1] = True
>>> reach = np.zeros((5, 5), bool); reach[1:4, 1:4] = True
>>> spots(left, reach, 1.5, min_cells=1)
[((1, 1), 2)]
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

#: a spot must sweep this many unswept cells to be worth the detour
MIN_CELLS = 4


def spots(unswept: np.ndarray, reachable: np.ndarray, radius: float, min_cells: int | None = None) -> list:
    """``[(spot cell, cells it sweeps), ...]`` over the True cells of ``unswept`` (see the module docstring).

    Raises
    ------
    ValueError
        Never for masks of one shape with a reachable cell.
    """
    if not unswept.any() or not reachable.any():
        return []
    min_cells = MIN_CELLS if min_cells is None else min_cells
    _, (ir, ic) = ndimage.distance_transform_edt(~reachable, return_indices=True)
    rows, cols = np.nonzero(unswept)
    cells = np.column_stack([rows, cols])
    r2 = radius * radius + 1e-9
    todo = np.ones(len(cells), bool)
    out = []
    for i in range(len(cells)):
        if not todo[i]:
            continue
        spot = np.array([ir[rows[i], cols[i]], ic[rows[i], cols[i]]])
        near = todo & (((cells - spot) ** 2).sum(1) <= r2)
        todo &= ~near
        if int(near.sum()) >= min_cells:
            out.append(((int(spot[0]), int(spot[1])), int(near.sum())))
    return out
