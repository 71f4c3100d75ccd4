"""Compiled kernels load (or compile) once per process, and the time it takes is kept apart.

Every module with numba kernels warms them up on a tiny problem through :func:`warm_once`;
results report those seconds as ``compile_seconds`` so that run times never include
compilation (the first call in a process pays it, later calls get 0).

Examples
--------
>>> from antpath.warmup import warm_once
>>> warm_once("doc example", lambda: None) >= 0.0, warm_once("doc example", lambda: None)
(True, 0.0)
"""

from __future__ import annotations

import time
from collections.abc import Callable

#: names of the warm-ups already run in this process
WARM: set[str] = set()


def warm_once(name: str, warm: Callable[[], None]) -> float:
    """Run ``warm()`` the first time ``name`` is asked for; return the seconds (0 afterwards).

    Raises
    ------
    Whatever ``warm`` raises (numba's errors when a kernel cannot compile); ``name`` then
    stays cold, so the next call tries again.
    """
    if name in WARM:
        return 0.0
    t0 = time.perf_counter()
    warm()
    WARM.add(name)
    return time.perf_counter() - t0
