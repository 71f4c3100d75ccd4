"""Progress of a long run stage by stage on stderr: a live line on a terminal, a line every
few seconds in a log.

``antpath cover`` passes a :class:`StageProgress` to :func:`antpath.cover` as its
``progress`` hook, which calls it with each stage's name as the stage starts. On a terminal
a tqdm bar shows the stage running (``cover: ordering``), how many of the stages have
begun (they recur room by room) and the time elapsed, refreshed twice a second; elsewhere
(a log file, a pipe, a batch job) a plain line ``antpath: cover: ordering (6 of 10 stages
begun), 0:15 elapsed`` is written every ``interval`` seconds while the run lasts, so a
short run stays quiet and a long one leaves a record.

Examples
--------
>>> import io
>>> log = io.StringIO()
>>> times = iter([0.0, 6.0, 6.0, 7.0])
>>> bar = StageProgress(["space", "rooms"], stream=log, label="cover", clock=lambda: next(times), thread=False)
>>> bar("space"); bar("rooms"); bar.tick(); bar.close()
>>> print(log.getvalue(), end="")
antpath: cover: rooms (2 of 2 stages begun), 0:06 elapsed
antpath: cover: done in 0:07
"""

from __future__ import annotations

import sys
import threading
import time
from collections.abc import Callable, Sequence
from typing import TextIO


def _clock_text(seconds: float) -> str:
    seconds = int(round(seconds))
    h, rest = divmod(seconds, 3600)
    m, s = divmod(rest, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


class StageProgress:
    """A ``progress(stage)`` hook that shows the stage running and how many have begun (module docstring).

    Parameters
    ----------
    stages : sequence of str
        The stages in their order (a stage not in it is shown by name, after the others).
    stream : text stream, optional
        Where to write (default ``sys.stderr``).
    enabled : bool, optional
        False: nothing is written; None or True: a bar on a terminal, lines elsewhere.
    label : str
        What runs (``"cover"``, ``"cover nn2opt"``).
    interval : float
        Seconds between two plain lines.
    clock : callable
        Monotonic seconds (tests pass their own).
    thread : bool
        Tick from a background thread (the command); False: only :meth:`tick` does.

    Raises
    ------
    ValueError
        A negative interval.
    """

    def __init__(self, stages: Sequence[str], stream: TextIO | None = None, enabled: bool | None = None, *,
                 label: str = "cover", interval: float = 5.0, clock: Callable[[], float] = time.monotonic,
                 thread: bool = True) -> None:
        if interval < 0:
            raise ValueError(f"interval must be >= 0, got {interval}")
        self.stages, self.label, self.interval, self.clock = list(stages), label, interval, clock
        self.stream = sys.stderr if stream is None else stream
        self.enabled = enabled is not False
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.stage, self.reached = "", 0
        self._seen: set[str] = set()
        self.t0 = self._last = clock()
        self._wrote = False
        self._bar = None
        self._stop = threading.Event()
        self._thread = None
        if self.enabled and self.tty:
            from tqdm import tqdm

            self._bar = tqdm(total=len(self.stages), desc=label, unit=" stages", file=self.stream, leave=False,
                             bar_format="{desc}: {n_fmt}/{total_fmt} stages [{elapsed}]", dynamic_ncols=True)
        if self.enabled and thread:
            self._thread = threading.Thread(target=self._run, name="antpath-progress", daemon=True)
            self._thread.start()

    def __call__(self, stage: str) -> None:
        """A stage starts: show it, and count the stages begun so far (stages recur, room by room)."""
        self._seen.add(stage)
        self.stage, self.reached = stage, min(len(self._seen), len(self.stages))
        if self._bar is not None:
            self._bar.set_description_str(f"{self.label}: {stage}", refresh=False)
            self._bar.n = self.reached
            self._bar.refresh()

    def line(self) -> str:
        """The plain line: label, the stage running, how many have begun, time elapsed."""
        where = f"{self.stage} ({self.reached} of {len(self.stages)} stages begun)" if self.stage else "starting"
        return f"antpath: {self.label}: {where}, {_clock_text(self.clock() - self.t0)} elapsed"

    def tick(self) -> None:
        """Refresh the bar, or write a line when ``interval`` has passed since the last one."""
        if not self.enabled:
            return
        if self._bar is not None:
            self._bar.refresh()
            return
        now = self.clock()
        if now - self._last >= self.interval:
            self._last = now
            self._write(self.line())

    def _run(self) -> None:
        period = 0.5 if self._bar is not None else min(self.interval, 1.0)
        while not self._stop.wait(period):
            self.tick()

    def _write(self, text: str) -> None:
        self.stream.write(text + "\n")
        self.stream.flush()
        self._wrote = True

    def close(self) -> None:
        """Stop ticking; end the bar, or close the record with the total time if any line was written."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join()
        if self._bar is not None:
            self._bar.close()
            self._bar = None
        elif self.enabled and self._wrote:
            self._write(f"antpath: {self.label}: done in {_clock_text(self.clock() - self.t0)}")

    def __enter__(self) -> StageProgress:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
