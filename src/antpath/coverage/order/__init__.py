"""Ordering the cells of a coverage plan: the generalized TSP and its solvers.

``solve_order(instance, method, seed=None, **params)`` with method ``aco``, ``nn2opt``,
``yardstick`` or ``exact``, and ``yardstick(instance)``; see docs/ordering.md.
"""

from .instance import GTSPInstance, OrderResult
from .solve import METHODS, solve_order, yardstick

__all__ = ["GTSPInstance", "METHODS", "OrderResult", "solve_order", "yardstick"]
