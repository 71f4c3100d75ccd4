"""The one entry point of the ordering solvers: ``solve_order`` and ``yardstick``.

Methods:

- ``"aco"``: the ant colony (:mod:`.colony`); ``params`` are its fields
  (:class:`.colony.ColonyParams`), ``seed`` fixes the run bit for bit.
- ``"nn2opt"``: nearest neighbour + 2-opt / or-opt / node re-selection (:mod:`.nn2opt`);
  deterministic, no parameters.
- ``"yardstick"``: exact Held-Karp when small, else OR-tools polished, never worse than
  nn2opt (:mod:`.yardstick`); parameters ``solution_limit``, ``time_limit_s``.
- ``"exact"``: Held-Karp (:mod:`.exact`), refused above ``max_clusters`` (default 20)
  or beyond its table and step bounds (:func:`.exact.check_size`).

Examples
--------
>>> from antpath.coverage.order.generate import coverage_instance
>>> from antpath.coverage.order.solve import solve_order, yardstick
>>> inst = coverage_instance(seed=4, n_clusters=8, variants=4)
>>> best = yardstick(inst)
>>> aco = solve_order(inst, "aco", seed=1)
>>> best.optimal, aco.cost >= best.cost - 1e-9, aco.seed
(True, True, 1)
"""

from __future__ import annotations

from ...errors import InvalidParameter
from .checks import check_range, check_seed
from .instance import GTSPInstance, OrderResult

METHODS = ("aco", "nn2opt", "yardstick", "exact")

#: per method: parameter -> (kind, lowest, highest) accepted (the colony checks its own)
_RANGES = {
    "nn2opt": {},
    "yardstick": {"solution_limit": ("int", 1, 10**9), "time_limit_s": ("float", 0.01, 86400.0)},
    "exact": {"max_clusters": ("int", 1, 20)},
}


def _checked(method: str, params: dict) -> dict:
    allowed = _RANGES[method]
    out = {}
    for name, value in params.items():
        if name not in allowed:
            names = ", ".join(sorted(allowed)) or "none"
            raise InvalidParameter(f"{method} takes no parameter {name!r} (its parameters: {names})")
        out[name] = check_range(name, value, *allowed[name])
    return out


def solve_order(instance: GTSPInstance, method: str, seed: int | None = None, **params) -> OrderResult:
    """Order the clusters of ``instance`` with ``method`` (one of :data:`METHODS`).

    Raises
    ------
    InvalidParameter
        For an unknown method, an unknown parameter or one out of its range, or a bad seed.
    InstanceTooLarge
        For ``"exact"`` on an instance beyond its limits.

    Examples
    --------
    >>> from antpath.coverage.order.generate import random_instance
    >>> solve_order(random_instance(seed=0, n_clusters=5), "nn2opt").method
    'nn2opt'
    >>> solve_order(random_instance(seed=0, n_clusters=5), "aco", ants=0)
    Traceback (most recent call last):
    ...
    antpath.errors.InvalidParameter: ants must be a whole number in [1, 10000], got 0
    """
    if not isinstance(instance, GTSPInstance):
        raise InvalidParameter(f"instance must be a GTSPInstance, got {type(instance).__name__}")
    if method not in METHODS:
        raise InvalidParameter(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    seed = check_seed(seed)
    if method == "aco":
        from .colony import solve_aco

        return solve_aco(instance, seed=seed, **params)
    checked = _checked(method, params)
    if method == "nn2opt":
        from .nn2opt import solve_nn2opt

        result = solve_nn2opt(instance)
    elif method == "exact":
        from .exact import solve_exact

        result = solve_exact(instance, **checked)
    else:
        from .yardstick import solve_yardstick

        result = solve_yardstick(instance, **checked)
    result.seed = seed
    return result


def yardstick(instance: GTSPInstance) -> OrderResult:
    """The yardstick with its defaults: ``solve_order(instance, "yardstick")``.

    Raises
    ------
    InvalidParameter
        When ``instance`` is not a :class:`GTSPInstance`.

    Examples
    --------
    >>> from antpath.coverage.order.generate import random_instance
    >>> yardstick(random_instance(seed=0, n_clusters=4)).optimal
    True
    """
    return solve_order(instance, "yardstick")
