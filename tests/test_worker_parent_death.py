"""Campaign workers end with their parent, however it ends (issue 20).

A real campaign runs as a subprocess with ``--jobs 2``; once its two workers exist and
rows are being written, the parent alone gets the signal (not its process group, as a
terminal's Ctrl-C or ``kill PID`` gives). Its workers, found as its children in /proc,
must all be gone within 10 s (the issue's bound; they go at once in practice). SIGKILL
leaves the CSV resumable; SIGTERM and SIGINT also stop cleanly: exit code 143 / 130,
one line on stderr, every row written complete, and ``--resume`` finishes exactly the
runs left. The portable guard (a thread watching the parent's pid) is checked on its
own, without the Linux parent-death signal.
"""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
import textwrap
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import pytest

from antpath.cli import main
from antpath.errors import Terminated
from antpath.experiments.campaign import available_cores, hold_folder, read_rows, worker_pool
from antpath.experiments.orphans import (
    EXIT_ORPHANED,
    parent_death_signal,
    sigterm_as_interrupt,
    stop_pool,
)
from conftest import kill_group

pytestmark = pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs Linux /proc to find workers")

#: how long the dead parent's workers may take to end (the issue's bound)
GRACE = 10.0
#: with one core, --jobs 2 runs in the command's own process: there are no workers to see
two_workers = pytest.mark.skipif(available_cores() < 2, reason="--jobs 2 needs two CPU cores to start two workers")


# -- processes, through /proc ----------------------------------------------------------
def _stat(pid: int) -> list[str] | None:
    """/proc/PID/stat's fields after the command name: state, ppid, ..., start time at [19]."""
    try:
        data = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    return data[data.rindex(")") + 2:].split()


def children(pid: int) -> dict[int, str]:
    """The live children of ``pid``: pid -> start time (which tells a reused pid apart)."""
    found = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            fields = _stat(int(entry.name))
            if fields and int(fields[1]) == pid and fields[0] != "Z":
                found[int(entry.name)] = fields[19]
    return found


def descendants(pid: int) -> dict[int, str]:
    """Its children, their children, and so on (a forkserver's workers are its grandchildren)."""
    found = children(pid)
    for child in list(found):
        found.update(descendants(child))
    return found


def alive(workers: dict[int, str]) -> list[int]:
    """Those of ``workers`` still running (a zombie has ended; a new process on the pid is not one)."""
    out = []
    for pid, started in workers.items():
        fields = _stat(pid)
        if fields and fields[19] == started and fields[0] != "Z":
            out.append(pid)
    return out


def wait_until_gone(workers: dict[int, str]) -> list[int]:
    deadline = time.monotonic() + GRACE
    while alive(workers) and time.monotonic() < deadline:
        time.sleep(0.05)
    return alive(workers)


def kill_survivors(workers: dict[int, str]) -> None:
    """After a failed check: SIGKILL the workers still there, so no test leaves a process behind."""
    for pid in alive(workers):
        with contextlib.suppress(OSError):
            os.kill(pid, signal.SIGKILL)


def start_campaign(argv: list[str], csv: Path, rows: int = 2) -> tuple[subprocess.Popen, dict[int, str]]:
    """``python -m antpath ARGV`` in its own session, once two workers run and ``csv`` has ``rows`` rows."""
    proc = subprocess.Popen([sys.executable, "-m", "antpath", *argv], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, start_new_session=True)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        workers = children(proc.pid)
        if len(workers) == 2 and csv.exists() and csv.read_bytes().count(b"\n") > rows:
            return proc, workers
        time.sleep(0.005)
    kill_group(proc)
    pytest.fail("the campaign ended before its workers could be seen: " + proc.stderr.read().decode())


def assert_rows_intact(csv: Path) -> int:
    rows = read_rows(csv)
    keys = [r["key"] for r in rows]
    assert csv.read_bytes().endswith(b"\n"), "a half-written row"
    assert len(keys) == len(set(keys)), "a run written twice"
    header = csv.read_text().splitlines()[0].split(",")
    assert all(None not in r and len(r) == len(header) for r in rows), "a row with missing or extra values"
    return len(rows)


# -- the parent killed -----------------------------------------------------------------
@two_workers
def test_sigkill_of_the_parent_ends_its_workers(tmp_path):
    out = tmp_path / "repro"
    argv = ["reproduce", "--maps", "demo20", "--algorithms", "aco", "--seeds", "40", "--jobs", "2",
            "--out", str(out), "--no-progress"]
    proc, workers = start_campaign(argv, out / "runs.csv")
    try:
        os.kill(proc.pid, signal.SIGKILL)  # the parent only, as an out-of-memory killer does
        assert proc.wait() == -signal.SIGKILL
        assert wait_until_gone(workers) == [], "workers outlived their SIGKILLed parent"
    finally:
        kill_group(proc)
        kill_survivors(workers)
        proc.stderr.close()
    assert_rows_intact(out / "runs.csv")
    with hold_folder(out):  # nothing holds the folder any more: --resume may start at once
        pass


SWEEP = ["sweep", "--maps", "demo20", "--algorithms", "aco", "--param", "beta=1,3", "--seeds", "12",
         "--iterations", "200", "--no-figures", "--no-progress"]


@two_workers
@pytest.mark.parametrize(("signum", "code", "line"), [(signal.SIGTERM, 143, "antpath: terminated"),
                                                      (signal.SIGINT, 130, "antpath: interrupted")])
def test_sigterm_or_ctrl_c_stops_the_workers_and_keeps_the_rows(tmp_path, capsys, signum, code, line):
    out = tmp_path / "sweep"
    argv = [*SWEEP, "--out", str(out)]
    proc, workers = start_campaign([*argv, "--jobs", "2"], out / "sweep.csv")
    try:
        os.kill(proc.pid, signum)  # the parent only: its workers never see the signal
        assert proc.wait(timeout=60) == code
        assert proc.stderr.read().decode().splitlines() == [line]
        assert alive(workers) == [], "a worker outlived the campaign that stopped cleanly"
    finally:
        kill_group(proc)
        kill_survivors(workers)
        proc.stderr.close()
    kept = assert_rows_intact(out / "sweep.csv")
    assert 2 <= kept < 2 * 12
    assert main([*argv, "--resume"]) == 0
    capsys.readouterr()
    assert assert_rows_intact(out / "sweep.csv") == 2 * 12


PARENT = textwrap.dedent("""
    import multiprocessing, os, sys, time
    from antpath.experiments.campaign import worker_pool

    multiprocessing.set_start_method("{method}")
    pool = worker_pool(2, death_signal={death_signal})
    for future in [pool.submit(abs, -1) for _ in range(2)]:  # two workers started
        future.result()
    pool.submit(time.sleep, 600)  # one worker busy, the other idle
    print("ready", flush=True)
    time.sleep(600)
""")


@pytest.mark.parametrize("method", ["fork", "forkserver"])
def test_the_portable_guard_alone_ends_busy_and_idle_workers(method):
    # without the Linux parent-death signal only the watching thread is left; a forkserver's
    # workers are the server's children, and the server lives as long as they do
    proc = subprocess.Popen([sys.executable, "-c", PARENT.format(method=method, death_signal=False)],
                            stdout=subprocess.PIPE, start_new_session=True)
    workers: dict[int, str] = {}
    try:
        assert proc.stdout.readline() == b"ready\n"
        workers = descendants(proc.pid)  # the forkserver and its resource tracker too: they must end as well
        assert len(workers) >= 2
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        assert wait_until_gone(workers) == [], "the polling guard did not end the orphaned workers"
    finally:
        kill_group(proc)
        kill_survivors(workers)
        proc.stdout.close()


# -- the pieces --------------------------------------------------------------------------
def _worker_state() -> tuple:
    return parent_death_signal(), signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)


def test_pool_workers_get_the_death_signal_and_leave_signals_to_the_parent():
    with worker_pool(1) as pool:
        death, on_int, on_term = pool.submit(_worker_state).result()
    assert death == signal.SIGKILL
    assert on_int == signal.SIG_IGN  # Ctrl-C is the parent's: it stops the workers
    assert on_term == signal.SIG_DFL
    with worker_pool(1, death_signal=False) as pool:
        assert pool.submit(_worker_state).result()[0] == 0


def test_tune_runs_its_trials_on_such_a_pool():
    from antpath.experiments.tune import TrialRunner

    runner = TrialRunner(2)
    try:
        assert runner.pool.submit(_worker_state).result()[0] == signal.SIGKILL
    finally:
        runner.close()


def test_a_worker_whose_parent_died_before_the_guard_ends_at_once():
    code = ("import os\nfrom antpath.experiments.orphans import end_with_parent\n"
            "end_with_parent(os.getppid() + 1)\nprint('still here')")  # not its parent: as if it had died
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, timeout=120)
    assert (done.returncode, done.stdout) == (EXIT_ORPHANED, b"")


def _touch_then_sleep(path: str, seconds: float) -> None:
    Path(path).touch()
    time.sleep(seconds)


def test_stop_pool_kills_a_busy_worker_instead_of_waiting_for_its_run(tmp_path):
    pool = ProcessPoolExecutor(max_workers=1)
    pid = pool.submit(os.getpid).result()
    worker = {pid: _stat(pid)[19]}
    busy = pool.submit(_touch_then_sleep, str(tmp_path / "started"), 30)
    queued = pool.submit(abs, -2)
    while not (tmp_path / "started").exists():
        time.sleep(0.01)
    stop_pool(pool)
    assert alive(worker) == []
    assert queued.cancelled() or queued.exception(timeout=10) is not None
    assert busy.exception(timeout=10) is not None  # had stop_pool waited, the run would have ended well


def test_sigterm_raises_terminated_inside_the_block_only():
    if signal.getsignal(signal.SIGTERM) is not signal.SIG_DFL:
        pytest.skip("the test runner has its own SIGTERM handler")
    with pytest.raises(Terminated), sigterm_as_interrupt():
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(5)  # the handler raises before this ends
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL


def test_an_existing_sigterm_handler_is_left_alone():
    def own(signum, frame):
        pass

    previous = signal.signal(signal.SIGTERM, own)
    try:
        with sigterm_as_interrupt():
            assert signal.getsignal(signal.SIGTERM) is own
    finally:
        signal.signal(signal.SIGTERM, previous)


def test_a_sigterm_of_the_command_exits_143_with_one_line(capsys, monkeypatch):
    import antpath.cli as cli

    if signal.getsignal(signal.SIGTERM) is not signal.SIG_DFL:
        pytest.skip("the test runner has its own SIGTERM handler")

    def terminated(*args, **kwargs):
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(5)  # the command's handler raises before this ends

    monkeypatch.setattr(cli, "plan", terminated)
    code = main(["plan", "demo20", "--algorithm", "dijkstra"])
    out, err = capsys.readouterr()
    assert (code, out, err) == (143, "", "antpath: terminated\n")
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL
