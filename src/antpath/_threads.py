"""numba's threading layer: a fork-safe one, since antpath's campaigns fork worker processes.

The parallel kernels (transit searches, the colony's threaded ants) run on numba's threading
layer. The one numba picks by default here is GNU OpenMP, and a process that has used it
cannot fork: a campaign's pool worker started after a threaded kernel ran in its parent is
killed at its own first one ("fork() called from a process already using GNU OpenMP").
``forksafe`` makes numba choose a layer that survives fork (TBB where installed, else its
own work queue); antpath never launches parallel kernels from two threads at once, which is
what the work queue does not allow. A user's ``NUMBA_THREADING_LAYER`` is left as it is.

Examples
--------
>>> import numba, antpath
>>> numba.config.THREADING_LAYER in ("forksafe", "default", "safe", "threadsafe", "tbb", "omp", "workqueue")
True
"""

from __future__ import annotations

import os

import numba

if "NUMBA_THREADING_LAYER" not in os.environ:
    numba.config.THREADING_LAYER = "forksafe"
