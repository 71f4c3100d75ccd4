"""Worker processes that end with their parent, and a SIGTERM that stops a campaign as Ctrl-C does.

A pool worker waits on its task queue. When the parent dies by SIGKILL (an out-of-memory
killer, a CI timeout, a closed session) nothing ends that wait: the queue's write end is
held by the workers too, so no end of file ever comes, and the worker lingers, re-parented
and idle, holding its memory. Two guards end it, both set by :func:`end_with_parent`:

- on Linux, ``prctl(PR_SET_PDEATHSIG, SIGKILL)``: the kernel kills the worker the moment
  its parent ends, however the parent ended;
- everywhere, a daemon thread that compares ``os.getppid()`` with the parent it started
  with every :data:`POLL_SECONDS` and ends the process (``os._exit``) when they differ.
  A ``forkserver`` worker's parent is the server, which lives as long as any worker does,
  so there the thread waits instead on multiprocessing's pipe from the pool's owner,
  which reaches its end when the owner dies.

:func:`sigterm_as_interrupt` turns a SIGTERM of the parent into :class:`~antpath.errors.Terminated`
(a ``KeyboardInterrupt``), so it unwinds as a Ctrl-C does: the rows already written stay,
:func:`stop_pool` ends the workers, the command exits with code 143.

Examples
--------
>>> with sigterm_as_interrupt():
...     pass  # a SIGTERM here raises Terminated in the main thread
>>> import signal
>>> signal.getsignal(signal.SIGTERM) is signal.SIG_DFL  # restored on the way out
True
"""

from __future__ import annotations

import contextlib
import ctypes
import multiprocessing
import os
import signal
import sys
import threading
import time
from collections.abc import Iterator
from concurrent.futures import Executor
from multiprocessing.connection import wait

from ..errors import Terminated

#: seconds between two looks at the parent's pid (the portable guard)
POLL_SECONDS = 0.5
#: a worker's exit code when it ends because its parent is gone
EXIT_ORPHANED = 1
#: ``PR_SET_PDEATHSIG`` and ``PR_GET_PDEATHSIG`` from <linux/prctl.h>
PR_SET_PDEATHSIG, PR_GET_PDEATHSIG = 1, 2
#: seconds :func:`stop_pool` waits for a killed worker to be reaped
REAP_SECONDS = 5.0


def _libc() -> ctypes.CDLL | None:
    if not sys.platform.startswith("linux"):
        return None
    try:
        return ctypes.CDLL(None, use_errno=True)
    except OSError:  # pragma: no cover - a libc that cannot be opened
        return None


def set_parent_death_signal(sig: int = signal.SIGKILL) -> bool:
    """Ask the kernel to send ``sig`` to this process when its parent ends (Linux); True if set.

    Examples
    --------
    >>> import sys
    >>> set_parent_death_signal(0)  # 0 clears it
    True

    Raises
    ------
    Nothing: on another system, or when ``prctl`` fails, it returns False and the
    polling guard of :func:`end_with_parent` is the only one.
    """
    libc = _libc()
    if libc is None:
        return False
    return libc.prctl(PR_SET_PDEATHSIG, int(sig), 0, 0, 0) == 0


def parent_death_signal() -> int | None:
    """The signal this process gets when its parent ends (0: none), or None off Linux.

    Examples
    --------
    >>> set_parent_death_signal(0) and parent_death_signal()
    0

    Raises
    ------
    Nothing: None when it cannot be read.
    """
    libc = _libc()
    if libc is None:
        return None
    value = ctypes.c_int(0)
    if libc.prctl(PR_GET_PDEATHSIG, ctypes.byref(value), 0, 0, 0) != 0:
        return None
    return value.value


def _watch(parent: int, owner_sentinel: int | None, interval: float) -> None:
    while os.getppid() == parent:
        if owner_sentinel is None:
            time.sleep(interval)
        elif wait([owner_sentinel], interval):  # readable: the owner's end of the pipe is closed
            break
    os._exit(EXIT_ORPHANED)  # no cleanup to do: the parent wrote every row, and it is gone


def end_with_parent(parent_pid: int | None = None, *, death_signal: bool = True,
                    interval: float = POLL_SECONDS) -> threading.Thread:
    """Make this process (a worker) end within ``interval`` seconds of its parent's death.

    Call it first thing in a worker (a pool's ``initializer``). ``parent_pid`` is the pid
    of the process that started the pool (``os.getpid()`` there); when this process's
    parent is already another one, the parent died before the guard was set, and the
    process ends at once. Pass None when the worker's parent is a go-between (a
    ``forkserver``): the pool's owner is then watched through the sentinel pipe that
    :func:`multiprocessing.parent_process` holds.

    Parameters
    ----------
    parent_pid : int, optional
        The pool owner's pid.
    death_signal : bool
        Also set the Linux parent-death signal (SIGKILL); False leaves the polling guard
        alone (the tests check that guard by itself).
    interval : float
        Seconds between two looks at the parent's pid.

    Returns
    -------
    threading.Thread
        The daemon thread that watches the parent.

    Examples
    --------
    >>> from concurrent.futures import ProcessPoolExecutor
    >>> with ProcessPoolExecutor(1, initializer=end_with_parent, initargs=(os.getpid(),)) as pool:
    ...     pool.submit(os.getppid).result() == os.getpid()
    True

    Raises
    ------
    Nothing; it ends the process (exit code :data:`EXIT_ORPHANED`) when the parent is gone.
    """
    if death_signal:
        set_parent_death_signal(signal.SIGKILL)
    parent = os.getppid()  # read after the signal is set: a death from now on is caught
    if parent_pid is not None and parent != parent_pid:
        os._exit(EXIT_ORPHANED)
    owner = multiprocessing.parent_process() if parent_pid is None else None
    sentinel = None if owner is None else owner.sentinel
    watcher = threading.Thread(target=_watch, args=(parent, sentinel, interval), name="antpath-parent-watch",
                               daemon=True)
    watcher.start()
    return watcher


def _raise_terminated(signum: int, frame: object) -> None:
    raise Terminated("terminated (SIGTERM)")


@contextlib.contextmanager
def sigterm_as_interrupt() -> Iterator[None]:
    """Within the block, a SIGTERM raises :class:`~antpath.errors.Terminated` in the main thread.

    Without it a SIGTERM ends Python on the spot: no ``finally`` runs, so the workers are
    never stopped. Nothing changes when this is not the main thread, or when SIGTERM
    already has a handler (the caller's, or an outer block's). The previous handler is
    restored on the way out.

    Examples
    --------
    >>> with sigterm_as_interrupt():
    ...     signal.getsignal(signal.SIGTERM).__name__
    '_raise_terminated'

    Raises
    ------
    Terminated
        On a SIGTERM inside the block.
    """
    if threading.current_thread() is not threading.main_thread() or \
            signal.getsignal(signal.SIGTERM) is not signal.SIG_DFL:
        yield
        return
    previous = signal.signal(signal.SIGTERM, _raise_terminated)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def stop_pool(pool: Executor) -> None:
    """Stop a process pool now: drop its queued runs, kill its workers, reap them.

    What a campaign does on Ctrl-C, SIGTERM or a failed run: the runs in flight are lost
    (a ``--resume`` runs them again), every row already written stays. ``shutdown(wait=True)``
    would wait for those runs instead, minutes on a large map.

    Examples
    --------
    >>> from concurrent.futures import ProcessPoolExecutor
    >>> pool = ProcessPoolExecutor(max_workers=1)
    >>> pool.submit(abs, -1).result()
    1
    >>> stop_pool(pool)

    Raises
    ------
    Nothing it raises itself; a worker already gone is skipped.
    """
    # the worker list is private to ProcessPoolExecutor; without it, shutdown waits for the runs
    workers = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for worker in workers:
        with contextlib.suppress(OSError, ValueError, AttributeError):
            worker.kill()
    for worker in workers:
        with contextlib.suppress(OSError, ValueError, AttributeError):
            worker.join(REAP_SECONDS)
    pool.shutdown(wait=True)
