"""Boustrophedon decomposition: a partition into column-monotone cells, against a slow twin."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from antpath.coverage.decomposition import boustrophedon, column_intervals


def naive_intervals(frame):
    out = []
    for c in range(frame.shape[1]):
        runs, start = [], None
        for r in range(frame.shape[0] + 1):
            on = r < frame.shape[0] and frame[r, c]
            if on and start is None:
                start = r
            if not on and start is not None:
                runs.append((start, r - 1))
                start = None
        out.append(runs)
    return out


def check_partition(mask, d):
    labels = d.labels
    assert ((labels > 0) == mask).all()  # every room cell in exactly one cell
    frame = labels.T if d.transposed else labels
    for cell in d.cells:
        assert (cell.lo <= cell.hi).all()
        for k, col in enumerate(range(cell.c0, cell.c1 + 1)):
            rows = np.flatnonzero(frame[:, col] == cell.id)
            # one interval per column, exactly lo..hi
            assert rows.tolist() == list(range(cell.lo[k], cell.hi[k] + 1))
        # consecutive intervals overlap: lanes can be joined inside the cell
        assert (np.maximum(cell.lo[1:], cell.lo[:-1]) <= np.minimum(cell.hi[1:], cell.hi[:-1])).all()


def test_rectangle_is_one_cell():
    d = boustrophedon(np.ones((4, 9), bool))
    assert len(d.cells) == 1 and d.cells[0].area == 36


def test_pillar_opens_a_cell_for_the_other_side():
    room = np.ones((9, 12), bool)
    room[3:6, 4:7] = False
    d = boustrophedon(room)
    # the main cell goes on along the top side; the bottom side of the pillar is a new cell,
    # and after the merge the main cell goes on (mutual best overlap)
    assert len(d.cells) == 2
    check_partition(room, d)


def test_transposed_sweeps_rows():
    room = np.ones((9, 12), bool)
    room[3:6, 4:7] = False
    d = boustrophedon(room, transposed=True)
    assert d.transposed and len(d.cells) == 2
    check_partition(room, d)


@settings(max_examples=60, deadline=None)
@given(arrays(bool, st.tuples(st.integers(1, 12), st.integers(1, 12))), st.booleans())
def test_random_masks_partition(mask, transposed):
    assert column_intervals(mask) == naive_intervals(mask)
    check_partition(mask, boustrophedon(mask, transposed))
