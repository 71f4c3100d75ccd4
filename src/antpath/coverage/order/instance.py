"""The ordering problem of a coverage plan: a generalized TSP on an asymmetric cost matrix.

Node 0 is the dock (the robot's start) and is alone in cluster 0. Every other node is one
way of sweeping one decomposition cell (entry corner x lane direction); the nodes of one
cell share a cluster id. A tour leaves the dock, visits exactly one node of every other
cluster, and returns to the dock. ``cost[i, j]`` is the exact transit length in metres from
the *exit* of node ``i`` to the *entry* of node ``j`` (``cost[i, 0]`` is the way home).
The sweep inside a node (its lanes) costs the same whatever the order, so it is kept apart
in ``sweep_cost`` and added to every tour alike.

Examples
--------
>>> import numpy as np
>>> from antpath.coverage.order.instance import GTSPInstance
>>> c = np.array([[0, 1, 2], [1, 0, 1], [2, 1, 0]], dtype=float)
>>> inst = GTSPInstance(cost=c, cluster=np.array([0, 1, 2]))
>>> inst.n_clusters, inst.tour_cost([0, 1, 2])
(3, 4.0)
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ...errors import InvalidParameter


@dataclass(frozen=True, eq=False)
class GTSPInstance:
    """Costs and clusters of one ordering problem (see the module docstring).

    Raises
    ------
    InvalidParameter
        When the matrix is not square, has NaN or negative entries, or the clusters do not
        put the dock alone in cluster 0 with clusters numbered 0..k-1.
    """

    cost: np.ndarray  # (n, n) float64, metres; inf where no transit exists
    cluster: np.ndarray  # (n,) int64, cluster id of each node; node 0 = dock = cluster 0
    sweep_cost: float = 0.0  # metres swept inside the nodes, the same for every tour
    members: list[np.ndarray] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        cost = np.ascontiguousarray(self.cost, dtype=np.float64)
        cluster = np.ascontiguousarray(self.cluster, dtype=np.int64)
        if cost.ndim != 2 or cost.shape[0] != cost.shape[1] or cost.shape[0] != cluster.shape[0]:
            raise InvalidParameter("the ordering cost matrix must be square with one cluster id per node")
        if np.isnan(cost).any() or (cost < 0).any():
            raise InvalidParameter("ordering costs must be non-negative numbers (inf where there is no transit)")
        if cluster.shape[0] == 0 or cluster[0] != 0 or (cluster[1:] == 0).any():
            raise InvalidParameter("node 0 must be the dock, alone in cluster 0")
        k = int(cluster.max()) + 1
        if set(np.unique(cluster).tolist()) != set(range(k)):
            raise InvalidParameter("cluster ids must be 0..k-1 with no gaps")
        cost.setflags(write=False)
        cluster.setflags(write=False)
        object.__setattr__(self, "cost", cost)
        object.__setattr__(self, "cluster", cluster)
        object.__setattr__(self, "members", [np.flatnonzero(cluster == c) for c in range(k)])

    @property
    def n_nodes(self) -> int:
        return int(self.cluster.shape[0])

    @property
    def n_clusters(self) -> int:
        """Clusters including the dock's."""
        return len(self.members)

    def tour_cost(self, tour) -> float:
        """Transit cost of a closed tour given as nodes starting at the dock (0).

        Raises
        ------
        InvalidParameter
            When the tour does not start at the dock or does not visit every cluster once.
        """
        tour = [int(t) for t in tour]
        if not tour or tour[0] != 0:
            raise InvalidParameter("a tour starts at the dock, node 0")
        seen = sorted(int(self.cluster[t]) for t in tour)
        if seen != list(range(self.n_clusters)):
            raise InvalidParameter("a tour visits exactly one node of every cluster")
        total = 0.0
        for a, b in zip(tour, tour[1:] + [0]):
            total += float(self.cost[a, b])
        return total


@dataclass
class OrderResult:
    """A solved ordering: the tour (nodes from the dock), its transit cost and how it was found."""

    method: str  # "aco", "nn2opt", "yardstick-exact", "yardstick-ortools", ...
    tour: list[int]  # nodes, starting with 0 (the dock); the return to 0 is implied
    cost: float  # transit metres of the closed tour (GTSPInstance.tour_cost)
    seconds: float  # wall time, compile time apart
    seed: int | None = None
    compile_seconds: float = 0.0
    optimal: bool = False  # True when the method proves optimality (exact DP)
    history: list[dict] = field(default_factory=list)  # per iteration, for colonies
    parameters: dict = field(default_factory=dict)
