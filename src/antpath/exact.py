"""Exact planners: Dijkstra (scipy.sparse.csgraph) and A* with the octile heuristic.

They are the yardstick for every colony number: same move rule, same result type.

Examples
--------
>>> import numpy as np
>>> from antpath.grid import GridMap
>>> from antpath.exact import dijkstra, astar
>>> g = GridMap(np.zeros((4, 4), dtype=bool))
>>> round(dijkstra(g, (0, 0), (3, 3)).length, 4), round(astar(g, (0, 0), (3, 3)).length, 4)
(4.2426, 4.2426)
"""

from __future__ import annotations

import heapq
import math
import time

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra as csgraph_dijkstra

from .grid import Cell, GridMap
from .memory import budget_share, gib, require
from .metrics import count_turns, octile, path_length
from .result import PlanResult

#: peak bytes per cell of an exact plan, by planner: the neighbour table, and for Dijkstra
#: the sparse graph scipy builds from it and its arrays, for A* its dicts and heap. Measured
#: by ``benchmarks/exact_memory.py`` (peak resident size on a 2000x2000 open map, in a fresh
#: process): Dijkstra 456, A* 310 when it explores every cell (132 corner to corner on the
#: open map); about 5 % added. docs/errors.md has the table.
BYTES_PER_CELL = {"dijkstra": 480, "astar": 330}


def check_memory(n_cells: int, planner: str = "dijkstra") -> None:
    """Refuse up front an exact plan the machine cannot hold (MapTooLarge, naming the size).

    >>> check_memory(100, "astar")  # fits: nothing happens

    Raises
    ------
    MapTooLarge
        When ``n_cells`` times the planner's bytes per cell exceed the memory budget.
    """
    per_cell = BYTES_PER_CELL[planner]
    require(n_cells * per_cell, lambda need, budget: (
        f"the exact planner ({planner}) needs about {gib(need)} for {n_cells} cells ({per_cell} bytes per cell) "
        f"but {gib(budget)} is available ({budget_share()}); use a smaller map"))


def _graph(grid: GridMap, connectivity: int, corner_cutting: bool) -> csr_matrix:
    key = ("csr", connectivity, corner_cutting)
    if key not in grid._cache:
        table = grid.neighbours(connectivity, corner_cutting)
        src, move = np.nonzero(table.cells >= 0)
        dst = table.cells[src, move]
        grid._cache[key] = csr_matrix(
            (table.step_cost[src, move], (src, dst)), shape=(grid.n_cells, grid.n_cells)
        )
    return grid._cache[key]


def _finish(grid: GridMap, name: str, path_idx: list[int], t0: float, expanded: int | None) -> PlanResult:
    seconds = time.perf_counter() - t0
    if not path_idx:
        return PlanResult(name, False, [], math.inf, 0, seconds, resolution=grid.resolution, expanded=expanded)
    path = [grid.cell(i) for i in path_idx]
    return PlanResult(
        name, True, path, path_length(path), count_turns(path), seconds,
        resolution=grid.resolution, expanded=expanded,
    )


def distances_to(grid: GridMap, goal: Cell, *, connectivity: int = 8, corner_cutting: bool = False) -> np.ndarray:
    """Exact path length from every cell to ``goal`` (inf where unreachable), shape (rows, cols)."""
    graph = _graph(grid, connectivity, corner_cutting)
    # moves are symmetric, so distances *to* the goal equal distances *from* it
    dist = csgraph_dijkstra(graph, directed=True, indices=grid.index(goal))
    return dist.reshape(grid.shape)


def dijkstra(
    grid: GridMap, start: Cell, goal: Cell, *, connectivity: int = 8, corner_cutting: bool = False
) -> PlanResult:
    """Shortest path by Dijkstra's algorithm on the neighbour table (scipy.sparse.csgraph)."""
    t0 = time.perf_counter()
    graph = _graph(grid, connectivity, corner_cutting)
    s, g = grid.index(start), grid.index(goal)
    dist, pred = csgraph_dijkstra(graph, directed=True, indices=s, return_predecessors=True)
    if not math.isfinite(dist[g]):
        return _finish(grid, "dijkstra", [], t0, None)
    path = [g]
    while path[-1] != s:
        path.append(int(pred[path[-1]]))
    path.reverse()
    return _finish(grid, "dijkstra", path, t0, int(np.isfinite(dist).sum()))


def astar(
    grid: GridMap, start: Cell, goal: Cell, *, connectivity: int = 8, corner_cutting: bool = False
) -> PlanResult:
    """Shortest path by A* with the octile heuristic (Manhattan under 4-connectivity).

    Both heuristics are consistent for their move rule, so the first time the goal is
    popped its distance is optimal.
    """
    t0 = time.perf_counter()
    table = grid.neighbours(connectivity, corner_cutting)
    cells, cost = table.cells, table.step_cost
    width = grid.width
    s, g = grid.index(start), grid.index(goal)
    gr, gc = divmod(g, width)

    def h(i: int) -> float:
        r, c = divmod(i, width)
        if connectivity == 4:
            return float(abs(r - gr) + abs(c - gc))
        return octile((r, c), (gr, gc))

    best = {s: 0.0}
    parent = {s: -1}
    closed: set[int] = set()
    # the counter breaks ties in insertion order, so the heap never compares cells
    counter = 0
    heap = [(h(s), counter, s)]
    while heap:
        _, _, i = heapq.heappop(heap)
        if i in closed:
            continue
        if i == g:
            path = [g]
            while parent[path[-1]] != -1:
                path.append(parent[path[-1]])
            path.reverse()
            return _finish(grid, "astar", path, t0, len(closed) + 1)
        closed.add(i)
        gi = best[i]
        for d in range(8):
            j = int(cells[i, d])
            if j < 0 or j in closed:
                continue
            nd = gi + cost[i, d]
            if nd < best.get(j, math.inf):
                best[j] = nd
                parent[j] = i
                counter += 1
                heapq.heappush(heap, (nd + h(j), counter, j))
    return _finish(grid, "astar", [], t0, len(closed))
