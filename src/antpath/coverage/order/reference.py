"""Brute force for tiny ordering instances: every cluster order x every node choice.

The tests hold every solver against it; it is plain Python and takes
(m! x prod(cluster sizes)) tours, so it refuses more than ``MAX_TOURS``.

Examples
--------
>>> import numpy as np
>>> from antpath.coverage.order.instance import GTSPInstance
>>> from antpath.coverage.order.reference import brute_force
>>> c = np.array([[0, 1, 5, 2], [5, 0, 1, 9], [1, 5, 0, 9], [9, 9, 1, 0.]])
>>> brute_force(GTSPInstance(cost=c, cluster=np.array([0, 1, 2, 2])))
(3.0, [0, 1, 2])
"""

from __future__ import annotations

import itertools
import math

from ...errors import InstanceTooLarge
from .instance import GTSPInstance

#: the most tours brute force enumerates
MAX_TOURS = 2_000_000


def brute_force(instance: GTSPInstance) -> tuple[float, list[int]]:
    """The optimal cost and the first optimal tour (in enumeration order).

    Raises
    ------
    InstanceTooLarge
        When the instance has more than ``MAX_TOURS`` tours.

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.coverage.order.instance import GTSPInstance
    >>> brute_force(GTSPInstance(cost=np.zeros((1, 1)), cluster=np.array([0])))
    (0.0, [0])
    """
    clusters = list(range(1, instance.n_clusters))
    count = math.factorial(len(clusters)) * math.prod(len(instance.members[c]) for c in clusters)
    if count > MAX_TOURS:
        raise InstanceTooLarge(f"brute force takes at most {MAX_TOURS} tours, this instance has {count}")
    best, best_tour = math.inf, [0]
    for order in itertools.permutations(clusters):
        for nodes in itertools.product(*(instance.members[c].tolist() for c in order)):
            tour = [0, *nodes]
            cost = instance.tour_cost(tour)
            if cost < best:
                best, best_tour = cost, tour
    return (0.0 if not clusters else best), best_tour
