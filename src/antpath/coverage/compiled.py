"""Whether the coverage kernels are compiled yet: numba's cache, looked at before a run.

The first ``antpath cover`` after an install compiles every numba kernel of the coverage
pipeline (``cache=True`` keeps them for later runs); that takes about
:data:`COLD_COMPILE_S` seconds on the 2-core machine, and the command said nothing
meanwhile. :func:`cold_kernels` names the kernels whose cache entry is missing (or stale,
after an upgrade), so the command can say ``compiling kernels (first run only, ~N s)``
before it starts.

Examples
--------
>>> from antpath.coverage.compiled import cold_kernels, compile_notice
>>> isinstance(cold_kernels(), list)
True
>>> compile_notice(["a", "b"])
'compiling 2 kernels (first run only, ~30 s; later runs load them from the cache)'
"""

from __future__ import annotations

import importlib
import pkgutil
import sys

#: seconds a cold start compiles: the same ``antpath cover`` of aws_small_house with an empty
#: numba cache and then with the cache it left took 36.8 and 8.7 s on the shared 2-core
#: machine (load about 5; docs/coverage.md, "First run" has the command)
COLD_COMPILE_S = 30


def _dispatchers() -> list:
    """Every cached numba kernel of :mod:`antpath.coverage` (its modules imported)."""
    from numba.core.registry import CPUDispatcher

    import antpath.coverage as package

    for info in pkgutil.walk_packages(package.__path__, package.__name__ + "."):
        try:
            importlib.import_module(info.name)
        except ImportError:  # pragma: no cover - an optional dependency missing: its kernels do not run either
            continue
    found = []
    for name, module in list(sys.modules.items()):
        if not name.startswith(package.__name__ + ".") or module is None:
            continue
        for value in vars(module).values():
            if isinstance(value, CPUDispatcher) and getattr(value, "_cache", None) is not None \
                    and getattr(value, "__module__", "") == name:
                found.append(value)
    return found


def cold_kernels() -> list[str]:
    """Names of the coverage kernels numba would compile now (no usable cache entry).

    Empty when every kernel loads from the cache, or when this numba does not tell (its
    cache is looked at through numba's own index; a change there means no notice, never
    an error).

    Raises
    ------
    Nothing: a question this numba cannot answer reads as "not cold".
    """
    cold = []
    try:
        for kernel in _dispatchers():
            if kernel.signatures:  # compiled in this process already
                continue
            index = kernel._cache._cache_file._load_index()  # {} when missing or stale
            if not index:
                cold.append(f"{kernel.__module__}.{kernel.__name__}")
    except (AttributeError, OSError, TypeError, ValueError):  # pragma: no cover - another numba
        return []
    return sorted(set(cold))


def compile_notice(cold: list[str]) -> str | None:
    """The line the command prints before a cold start (None when nothing compiles).

    >>> compile_notice([]) is None
    True
    """
    if not cold:
        return None
    return (f"compiling {len(cold)} kernel{'s' if len(cold) > 1 else ''} (first run only, ~{COLD_COMPILE_S} s; "
            "later runs load them from the cache)")
