"""Seeded random ordering instances shaped like coverage plans (for tests and benchmarks).

Rooms are rectangles scattered on a floor, each with a door; a room is cut into strips
(the decomposition cells) and every cell is swept in lanes ``lane`` metres apart. A node is
one way of sweeping a cell: the entry corner (4) and, with ``variants=8``, the lane
direction (along x or along y; with 4, the room's direction). The exit corner follows from
the entry, the direction and the number of lanes (an odd count ends on the far side).
Transit = straight distance inside a room, else exit -> own door -> other door -> entry;
the dock stands in the corridor. Costs are asymmetric because a node's exit is not its
entry.

Examples
--------
>>> from antpath.coverage.order.generate import coverage_instance
>>> inst = coverage_instance(seed=3, n_clusters=12, variants=4)
>>> inst.n_clusters, inst.n_nodes, bool((inst.cost != inst.cost.T).any())
(13, 49, True)
"""

from __future__ import annotations

import numpy as np

from ...errors import InvalidParameter
from .instance import GTSPInstance


def _cells(rng: np.random.Generator, n_clusters: int, floor: float):
    """Rectangles (x0, y0, x1, y1), their room ids, room doors and room directions."""
    rects, room_of, doors, along_x = [], [], [], []
    room = 0
    while len(rects) < n_clusters:
        w, h = rng.uniform(2.5, 7.0, 2)
        x0, y0 = rng.uniform(0, floor - w), rng.uniform(0, floor - h)
        strips = int(min(rng.integers(1, 6), n_clusters - len(rects)))
        cuts = np.sort(np.concatenate([[x0, x0 + w], rng.uniform(x0 + 0.5, x0 + w - 0.5, strips - 1)]))
        for a, b in zip(cuts[:-1], cuts[1:]):
            rects.append((a, y0, b, y0 + h))
            room_of.append(room)
        doors.append((x0 + rng.uniform(0, w), y0 if rng.random() < 0.5 else y0 + h))
        along_x.append(bool(rng.random() < 0.5))
        room += 1
    return np.array(rects), np.array(room_of), np.array(doors), np.array(along_x)


def _variant(rect, corner: int, x_lanes: bool, lane: float):
    """Entry and exit points of sweeping ``rect`` from ``corner`` with lanes along x or y."""
    x0, y0, x1, y1 = rect
    ex, ey = (x0 if corner % 2 == 0 else x1), (y0 if corner < 2 else y1)
    fx, fy = x0 + x1 - ex, y0 + y1 - ey  # the opposite corner
    lanes = max(1, int(np.ceil(((y1 - y0) if x_lanes else (x1 - x0)) / lane)))
    odd = lanes % 2 == 1
    if x_lanes:  # lanes run along x, stacked in y: the exit is on the far y side
        return (ex, ey), ((fx if odd else ex), fy)
    return (ex, ey), (fx, (fy if odd else ey))


def coverage_instance(seed: int, n_clusters: int, variants: int = 8, lane: float = 0.5,
                      floor: float = 30.0) -> GTSPInstance:
    """A random coverage-shaped GTSP: ``n_clusters`` cells (plus the dock), ``variants`` nodes each.

    Raises
    ------
    InvalidParameter
        When ``variants`` is not 4 or 8, or ``n_clusters`` is below 1.

    Examples
    --------
    >>> coverage_instance(seed=0, n_clusters=3, variants=8).n_nodes
    25
    """
    if variants not in (4, 8):
        raise InvalidParameter(f"variants must be 4 or 8, got {variants!r}")
    if n_clusters < 1:
        raise InvalidParameter(f"n_clusters must be >= 1, got {n_clusters!r}")
    rng = np.random.default_rng(seed)
    rects, room_of, doors, along_x = _cells(rng, n_clusters, floor)
    entries, exits, rooms, cluster = [(floor / 2, -1.0)], [(floor / 2, -1.0)], [-1], [0]
    for c, rect in enumerate(rects):
        directions = (True, False) if variants == 8 else (bool(along_x[room_of[c]]),)
        for x_lanes in directions:
            for corner in range(4):
                entry, exit_ = _variant(rect, corner, x_lanes, lane)
                entries.append(entry)
                exits.append(exit_)
                rooms.append(room_of[c])
                cluster.append(c + 1)
    entries, exits, rooms = np.array(entries), np.array(exits), np.array(rooms)
    door = np.array([doors[r] if r >= 0 else entries[0] for r in rooms])
    direct = np.linalg.norm(exits[:, None, :] - entries[None, :, :], axis=2)
    via = (np.linalg.norm(exits - door, axis=1)[:, None] + np.linalg.norm(door[:, None] - door[None, :], axis=2)
           + np.linalg.norm(door - entries, axis=1)[None, :])
    cost = np.where(rooms[:, None] == rooms[None, :], direct, via)
    np.fill_diagonal(cost, 0.0)
    return GTSPInstance(cost=cost, cluster=np.array(cluster))


def random_instance(seed: int, n_clusters: int, max_nodes: int = 3, low: float = 1.0,
                    high: float = 10.0) -> GTSPInstance:
    """A small instance with uniform random asymmetric costs (1..``max_nodes`` nodes per cluster).

    ``n_clusters`` counts the clusters besides the dock.

    Raises
    ------
    InvalidParameter
        When ``n_clusters`` or ``max_nodes`` is below 1.

    Examples
    --------
    >>> random_instance(seed=1, n_clusters=4).n_clusters
    5
    """
    if n_clusters < 1 or max_nodes < 1:
        raise InvalidParameter(f"n_clusters and max_nodes must be >= 1, got {n_clusters!r}, {max_nodes!r}")
    rng = np.random.default_rng(seed)
    sizes = rng.integers(1, max_nodes + 1, n_clusters)
    cluster = np.concatenate([[0], np.repeat(np.arange(1, n_clusters + 1), sizes)])
    n = len(cluster)
    cost = rng.uniform(low, high, (n, n))
    np.fill_diagonal(cost, 0.0)
    return GTSPInstance(cost=cost, cluster=cluster)
