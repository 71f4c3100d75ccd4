"""The cover campaign on the shared runner's parts: its CSV, lock, resume, progress, pool and dask client.

:func:`antpath.experiments.campaign.run_campaign` runs :func:`antpath.plan` for every spec;
a cover run calls :func:`antpath.cover` instead, so this module drives the same parts with
:func:`~antpath.experiments.cover_bench.runs.cover_row` as the work: the folder lock
(:func:`~antpath.experiments.campaign.hold_folder`), the CSV made ready for a resume (a
torn last line cut, duplicate keys dropped, done keys skipped), one fsynced line per row
(:class:`~antpath.experiments.campaign.RowWriter`), the progress bar or log lines, the
worker processes bounded by the cores, and dask. Only the loop that feeds them is its own.

Two things are particular to cover rows. The CSV's header is the first row's columns, and
a failed run (``status`` not ``ok``) has no stage columns: such rows wait until a planned
row has fixed the header. A stage the planner reports that the header lacks (a pipeline
changed between a kill and its ``--resume``) stays in the row's ``stage_seconds`` JSON.

A scheduler address is tried with a plain TCP connection first (:func:`check_scheduler`),
so an address where nothing listens is one line within :data:`CONNECT_SECONDS`, not a
wait for dask's own timeout.

Examples
--------
>>> import tempfile, pathlib
>>> from antpath.experiments.campaign import read_rows
>>> from antpath.experiments.cover_bench.maps import CoverMap
>>> from antpath.experiments.cover_bench.runs import cover_specs
>>> specs = cover_specs([CoverMap("demo20", "demo20", resolution=0.1)], radii_m=[0.1], orders=["nn2opt"], seeds=[0])
>>> out = pathlib.Path(tempfile.mkdtemp()) / "runs.csv"
>>> run_cover_campaign(specs, out, progress=False).ran
1
>>> [(r["method"], r["status"]) for r in read_rows(out)]
[('nn2opt', 'ok')]
"""

from __future__ import annotations

import contextlib
import multiprocessing
import time
import warnings
from collections.abc import Iterable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from pathlib import Path
from typing import Any

from ...errors import AntpathWarning
from .. import campaign as _campaign
from ..campaign import (  # noqa: F401  (re-exported)
    CONNECT_SECONDS,
    CampaignSummary,
    Progress,
    RowWriter,
    RunSpec,
    check_scheduler,
    clamp_jobs,
    close_inherited_locks,
    dask_client,
    hold_folder,
    unique,
)
from .runs import cover_row


# -- executors ---------------------------------------------------------------------------
def _serial(specs: Sequence[RunSpec]) -> Iterator[dict]:
    for spec in specs:
        yield cover_row(spec)


def openmp_in_use() -> bool:
    """True when GNU OpenMP is loaded in this process (a numba ``prange`` kernel ran here).

    A worker forked from such a process is terminated as soon as it runs a ``prange``
    kernel itself (numba: "fork() called from a process already using GNU OpenMP"), and
    every cover run does (the transit distances): a Python session that called
    :func:`antpath.cover` before the campaign would lose every worker.

    >>> isinstance(openmp_in_use(), bool)
    True

    Raises
    ------
    Nothing: where ``/proc`` is not there, False.
    """
    try:
        return "libgomp" in Path("/proc/self/maps").read_text()
    except OSError:
        return False


def _pool(jobs: int) -> ProcessPoolExecutor:
    if openmp_in_use():
        # workers forked from a fresh server process, not from this one
        context = multiprocessing.get_context("forkserver")
        return ProcessPoolExecutor(max_workers=jobs, mp_context=context, initializer=close_inherited_locks)
    # the shared runner's pool when it has one (its workers end with this process)
    make = getattr(_campaign, "worker_pool", None)
    return make(jobs) if make is not None else ProcessPoolExecutor(max_workers=jobs, initializer=close_inherited_locks)


def _processes(specs: Sequence[RunSpec], jobs: int) -> Iterator[dict]:
    pool = _pool(jobs)
    try:
        pending = {pool.submit(cover_row, spec) for spec in specs}
        while pending:
            done, pending = wait(pending, return_when=FIRST_COMPLETED)
            for future in done:
                yield future.result()
    except BaseException:  # Ctrl-C, a failed run, a full disk: stop the workers now
        stop = getattr(_campaign, "stop_pool", None)
        if stop is not None:
            stop(pool)
        else:
            pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown()


def _dask(specs: Sequence[RunSpec], scheduler: Any) -> Iterator[dict]:
    from dask.distributed import as_completed

    client, owned = dask_client(scheduler)
    try:
        # pure=False: every spec is its own run, never merged by dask
        futures = [client.submit(cover_row, spec, pure=False, key=f"antpath-cover-{i}-{spec.key}")
                   for i, spec in enumerate(specs)]
        try:
            for future in as_completed(futures):
                yield future.result()
        finally:
            client.cancel(futures)
    finally:
        if owned:
            cluster = client.cluster
            client.close()
            if cluster is not None:
                cluster.close()


# -- writing -----------------------------------------------------------------------------
class _CoverWriter:
    """The shared RowWriter, holding back failed rows until a planned row has fixed the header."""

    def __init__(self, path: Path, header: list[str] | None) -> None:
        self.writer = RowWriter(path, header)
        self.waiting: list[dict] = []

    def write(self, row: dict) -> None:
        if self.writer.header is None and row.get("status") != "ok":
            self.waiting.append(row)
            return
        self._put(row)
        while self.waiting:
            self._put(self.waiting.pop(0))

    def _put(self, row: dict) -> None:
        header = self.writer.header
        if header is not None:
            # a stage or count the header lacks: kept in the JSON columns, not a new column
            row = {k: v for k, v in row.items() if k in header or not k.startswith(("stage_", "count_"))}
        self.writer.write(row)

    def close(self) -> None:
        try:
            for row in self.waiting:
                self._put(row)
            self.waiting.clear()
        finally:
            self.writer.close()


def run_cover_campaign(specs: Iterable[RunSpec], csv_path, *, jobs: int = 1, scheduler: Any = None,
                       resume: bool = False, overwrite: bool = False, progress: bool | None = None,
                       label: str = "cover-bench") -> CampaignSummary:
    """Run every cover spec and append one row per run to ``csv_path`` (kill-safe, resumable).

    The arguments mean what they mean for :func:`antpath.experiments.campaign.run_campaign`.

    Returns
    -------
    CampaignSummary

    Raises
    ------
    CampaignLocked
        Another process runs a campaign in the same folder.
    CampaignError
        An existing CSV without ``resume``/``overwrite``, a scheduler that does not answer, bad ``jobs``.
    OutputWriteError
        The CSV's folder cannot be written.
    """
    path = Path(csv_path)
    specs = unique(specs)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AntpathWarning)  # said below, against the runs left to do
        clamp_jobs(jobs, len(specs))
    if scheduler is not None:
        check_scheduler(scheduler)
        if isinstance(scheduler, str):
            _campaign._require_dask()
        if jobs != 1:
            warnings.warn(f"--jobs {jobs} has no effect with --scheduler: the cluster's workers run the runs",
                          AntpathWarning, stacklevel=2)
    guard = getattr(_campaign, "sigterm_as_interrupt", contextlib.nullcontext)
    with guard(), hold_folder(path.parent):
        return _run_held(specs, path, jobs, scheduler, resume, overwrite, progress, label)


def _run_held(specs: list[RunSpec], path: Path, jobs: int, scheduler: Any, resume: bool, overwrite: bool,
              progress: bool | None, label: str) -> CampaignSummary:
    header, done_keys, trimmed = _campaign._prepare(path, resume, overwrite)
    todo = [s for s in specs if s.key not in done_keys]
    if scheduler is None and todo:
        jobs = clamp_jobs(jobs, len(todo))
    t0 = time.monotonic()
    bar = Progress(len(todo), enabled=progress, label=label)
    writer = _CoverWriter(path, header)
    ran = 0
    try:
        if scheduler is not None:
            rows = _dask(todo, scheduler)
        elif jobs == 1 or len(todo) <= 1:
            rows = _serial(todo)
        else:
            rows = _processes(todo, jobs)
        if todo:
            with contextlib.closing(rows):  # an exception here stops the workers now
                for row in rows:
                    writer.write(row)
                    ran += 1
                    bar.advance()
    finally:
        writer.close()
        bar.close()
    return CampaignSummary(path, len(specs), len(specs) - len(todo), ran, time.monotonic() - t0,
                           trimmed, [s.key for s in specs])
