"""Shared fixtures: the third-party benchmark maps beside the checkout.

The benchmarks live in ``../shared/benchmarks`` (next to the repository, never copied
into it); tests that need them skip with a clear reason when they are absent.
"""

from __future__ import annotations

import os
import signal
import subprocess
from pathlib import Path

import numpy as np
import pytest

from antpath.cli import main
from antpath.grid import GridMap

BENCHMARKS = Path(__file__).resolve().parents[1].parent / "shared" / "benchmarks"


# -- the command line ------------------------------------------------------------------
def run(capsys, *argv) -> tuple[int, str, str]:
    """``antpath ARGV`` in this process: (exit code, stdout, stderr)."""
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def assert_one_line_error(code: int, out: str, err: str, words: list[str], exit_code: int = 2) -> str:
    """The bad-input contract: the exit code, nothing on stdout, one ``antpath: error:`` line naming ``words``."""
    assert code == exit_code, err
    assert out == ""
    assert "Traceback" not in err
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("antpath: error: ")
    for word in words:
        assert word.lower() in lines[0].lower(), lines[0]
    return lines[0]


def kill_group(proc: subprocess.Popen) -> None:
    """SIGKILL a process started with ``start_new_session=True`` and its workers, and reap it."""
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()


# -- maps ------------------------------------------------------------------------------
def pocket_map() -> tuple[GridMap, tuple[int, int], tuple[int, int]]:
    """A 7x7 map with a dead-end pocket beside the start (3, 2); goal (3, 6). Ants wander in and stick."""
    blocked = np.zeros((7, 7), dtype=bool)
    blocked[1:6, 1] = blocked[1, 1:4] = blocked[5, 1:4] = True
    blocked[2:5, 3] = False
    return GridMap(blocked), (3, 2), (3, 6)


@pytest.fixture(scope="module")
def dask_client():
    """A two-worker dask LocalCluster (skip when dask[distributed] is not installed)."""
    distributed = pytest.importorskip("dask.distributed", reason="dask[distributed] is not installed")
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    client = distributed.Client(cluster)
    yield client
    client.close()
    cluster.close()


@pytest.fixture(scope="session")
def benchmarks_dir() -> Path:
    """``../shared/benchmarks`` beside the checkout (skip when it is not there)."""
    if not BENCHMARKS.is_dir():
        pytest.skip("../shared/benchmarks not found beside the checkout")
    return BENCHMARKS


@pytest.fixture(scope="session")
def check_cover():
    """A function asserting a CoverResult's path is valid (moves, corners, reachable, dock to dock)."""
    from antpath.coverage.validate import validate_cover_path

    def check(result):
        blocked = None if result.free is None else ~result.free
        problems = validate_cover_path(result.path, result.reachable, result.start, forbidden=result.forbidden,
                                       blocked=blocked, radius=result.parameters.get("robot_radius_cells"))
        assert problems == [], problems[:5]
        return result

    return check
