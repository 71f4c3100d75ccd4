"""Transits are straightened: the same exact length, no invalid step, fewer turns."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.sparse.csgraph import dijkstra

from antpath.coverage.assemble import bad_steps
from antpath.coverage.evaluate import path_length_cells, rotations
from antpath.coverage.transit import MaskGraph, straighten


def test_a_zigzag_in_the_open_becomes_two_legs():
    zigzag = np.array([[0, 0], [1, 1], [1, 2], [2, 3], [2, 4], [3, 5], [3, 6]])
    out = straighten(zigzag, np.ones((4, 7), bool))
    assert out[0].tolist() == [0, 0] and out[-1].tolist() == [3, 6]
    assert path_length_cells(out) == pytest.approx(path_length_cells(zigzag), abs=1e-12)
    assert rotations(out)[0] == 1 < rotations(zigzag)[0]


def test_a_wall_keeps_the_path_off_the_straight_legs():
    mask = np.ones((5, 5), bool)
    mask[1:4, 2] = False  # a wall between the columns, open at the top and the bottom
    path = MaskGraph(mask).path((2, 0), (2, 4))
    assert bad_steps(path, mask).size == 0 and mask[path[:, 0], path[:, 1]].all()


def raw_shortest_path(graph: MaskGraph, a, b) -> np.ndarray:
    """A shortest path as scipy's Dijkstra returns it (before any straightening)."""
    na, nb = graph.node([a, b])
    _, pred = dijkstra(graph.graph, indices=int(na), return_predecessors=True)
    chain = [int(nb)]
    while chain[-1] != na:
        chain.append(int(pred[chain[-1]]))
    return graph.cells[chain[::-1]]


@pytest.mark.parametrize("seed", range(12))
def test_straightened_transits_are_shortest_valid_and_turn_less(seed):
    rng = np.random.default_rng(seed)
    mask = rng.random((24, 30)) > 0.25
    graph = MaskGraph(mask)
    cells = graph.cells
    fewer = 0
    for _ in range(10):
        a, b = cells[rng.integers(len(cells))], cells[rng.integers(len(cells))]
        exact = graph.distances([a], [b])[0, 0]
        if not np.isfinite(exact) or (a == b).all():
            continue
        raw = raw_shortest_path(graph, a, b)
        path = straighten(raw, mask)
        assert path[0].tolist() == a.tolist() and path[-1].tolist() == b.tolist()
        assert bad_steps(path, mask).size == 0 and mask[path[:, 0], path[:, 1]].all()
        assert path_length_cells(path) == pytest.approx(exact, abs=1e-9)
        assert rotations(path)[1] <= rotations(raw)[1] + 1e-9
        fewer += rotations(path)[1] < rotations(raw)[1] - 1e-9
        served = graph.path(tuple(a), tuple(b))  # what the planner assembles: straightened too
        assert path_length_cells(served) == pytest.approx(exact, abs=1e-9) and bad_steps(served, mask).size == 0
    assert fewer > 0  # on a cluttered map some raw shortest path always zig-zags more than needed
