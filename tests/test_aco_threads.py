"""Threads and lazy set-up: the same seed gives the same run, bit for bit, however it is computed."""

from __future__ import annotations

import pickle

import numba
import numpy as np
import pytest

import antpath
from antpath.aco import colony, kernel
from antpath.aco.presets import PRESETS
from antpath.grid import GridMap
from conftest import assert_one_line_error, pocket_map, run

SMALL = dict(ants=12, iterations=12)


def random_grid(size: int, density: float, seed: int = 0) -> GridMap:
    blocked = np.random.default_rng(seed).random((size, size)) < density
    blocked[0, 0] = blocked[-1, -1] = False
    return GridMap(blocked)


def assert_same_run(a, b) -> None:
    """Path, length, history (nan equal to nan), first best and final pheromone all equal."""
    assert a.path == b.path and a.length == b.length and a.first_best_iteration == b.first_best_iteration
    assert a.history.keys() == b.history.keys()
    for key in a.history:
        assert np.array_equal(np.asarray(a.history[key], float), np.asarray(b.history[key], float), equal_nan=True), key
    assert np.array_equal(np.asarray(a.pheromone), np.asarray(b.pheromone))


@pytest.fixture
def parallel_calls(monkeypatch):
    """Counts the calls of the threaded walk kernel (so a test knows the threads really ran).

    The threshold of walking per iteration below which threads are not worth starting is
    lifted: every iteration of these small runs walks on threads.
    """
    monkeypatch.setattr(colony, "PARALLEL_MIN_CELLS", 0)
    calls = []
    threaded = kernel.construct_walks_parallel

    def counted(*args):
        calls.append(args[-1].visited.shape[0])  # the walkers of that call
        return threaded(*args)

    monkeypatch.setattr(kernel, "construct_walks_parallel", counted)
    return calls


@pytest.mark.parametrize("preset", sorted(PRESETS))
def test_same_seed_same_run_for_any_thread_count(preset, parallel_calls):
    grid = antpath.load_map("demo30")
    one = antpath.plan(grid, algorithm=preset, seed=7, threads=1, **SMALL)
    assert one.found and not parallel_calls
    for threads in (2, 3, 0):
        assert_same_run(antpath.plan(grid, algorithm=preset, seed=7, threads=threads, **SMALL), one)
    if PRESETS[preset].local_xi > 0:  # ACS's local update: the next ant sees the last one's, so one at a time
        assert not parallel_calls
    else:
        assert sorted(set(parallel_calls)) == sorted({2, 3, numba.config.NUMBA_NUM_THREADS} - {1})
    other = antpath.plan(grid, algorithm=preset, seed=8, threads=2, **SMALL)
    assert other.history["mean"] != one.history["mean"], "another seed draws other walks"


@pytest.mark.parametrize("threads", [2, 5])
def test_threads_agree_where_ants_deadlock_backtrack_or_run_too_long(threads, parallel_calls):
    grid, start, goal = pocket_map()
    cases = [(random_grid(40, 0.3), None, None, {}),  # most walks end in a dead end
             (grid, start, goal, {"backtrack": True}),  # retreats out of the pocket
             (random_grid(30, 0.1), None, None, {"max_steps": 20})]  # walks cut short
    for grid, start, goal, extra in cases:
        one = antpath.plan(grid, start, goal, algorithm="tiaco", seed=3, threads=1, **SMALL, **extra)
        assert_same_run(antpath.plan(grid, start, goal, algorithm="tiaco", seed=3, threads=threads, **SMALL, **extra),
                        one)
    assert len(parallel_calls) == 3 * SMALL["iterations"]


def test_threads_start_only_once_an_iteration_walks_enough(monkeypatch):
    calls = []
    threaded = kernel.construct_walks_parallel
    monkeypatch.setattr(kernel, "construct_walks_parallel", lambda *args: calls.append(1) or threaded(*args))
    grid = antpath.load_map("demo30")
    one = antpath.plan(grid, algorithm="aco", seed=4, threads=1, **SMALL)
    assert_same_run(antpath.plan(grid, algorithm="aco", seed=4, threads=2, **SMALL), one)
    assert not calls, "12 ants x ~40 cells an iteration: not worth the threads"
    cells = [s + SMALL["ants"] for s in one.history["steps"]]  # each iteration's walks, in cells (no retreats)
    threshold = sorted(cells)[len(cells) // 2]
    monkeypatch.setattr(colony, "PARALLEL_MIN_CELLS", threshold)
    assert_same_run(antpath.plan(grid, algorithm="aco", seed=4, threads=2, **SMALL), one)
    # threads after each iteration that walked enough (never for the first: nothing walked before it)
    assert len(calls) == sum(1 for c in cells[:-1] if c >= threshold) > 0


def test_the_run_sets_numba_threads_and_restores_them():
    before = numba.get_num_threads()
    seen = []
    antpath.plan(antpath.load_map("demo20"), algorithm="aco", seed=1, threads=2, ants=4, iterations=3,
                 on_iteration=lambda view: seen.append(numba.get_num_threads()))
    assert seen == [min(2, numba.config.NUMBA_NUM_THREADS)] * 3
    assert numba.get_num_threads() == before
    assert colony.resolve_threads(0) == numba.config.NUMBA_NUM_THREADS and colony.resolve_threads(3) == 3
    assert colony.walkers(PRESETS["tiaco"].with_overrides(ants=2), 8) == 2, "at most one walker per ant"
    assert colony.walkers(PRESETS["acs"], 8) == 1


@pytest.mark.parametrize("preset", sorted(PRESETS))
@pytest.mark.parametrize("threads", [1, 2])
def test_lazy_setup_equals_eager_setup(preset, threads):
    """Heuristic and pheromone formed where ants walk give the run an eager fill of every cell gives."""
    config = PRESETS[preset].with_overrides(**SMALL)
    for grid in (antpath.load_map("demo30"), random_grid(40, 0.2, seed=4)):
        goal = (grid.height - 1, grid.width - 1)
        lazy = colony._run(grid, (0, 0), goal, config, 11, {}, threads=threads)
        eager = colony._run(grid, (0, 0), goal, config, 11, {}, threads=threads, eager=True)
        assert (eager.pheromone.epoch > 0).all() and not (lazy.pheromone.epoch > 0).all()
        assert_same_run(lazy, eager)


def test_a_run_on_a_big_map_touches_only_where_its_ants_walk():
    grid = GridMap(np.zeros((300, 300), dtype=bool))
    setup = colony._setup(grid, (0, 0), (299, 299), PRESETS["tiaco"].with_overrides(ants=5, iterations=3), 2, {})
    record, walked = colony._Record(), set()
    for n in range(1, 4):
        colony._iterate(setup, n, record, None)
        walked |= {int(c) for k in range(5) for c in setup.out.cells[k, : setup.out.length[k]]}
    filled = set(np.flatnonzero(setup.walk_map.ready).tolist())
    touched = set(np.flatnonzero(setup.tau.epoch).tolist())
    assert filled <= walked and touched <= walked and len(walked) < grid.n_cells // 20
    # an untouched edge still reads as tau_0 settled three times, as an eager sweep would leave it
    untouched = next(c for c in range(grid.n_cells) if c not in touched)
    rho = record.series["rho"]
    expected = 8.0
    for r in rho:
        expected = max((1.0 - r) * expected, 1e-6)
    assert setup.tau[untouched, 3] == pytest.approx(expected, rel=1e-12)


def test_the_result_pheromone_reads_as_an_array_and_pickles():
    r = antpath.plan(antpath.load_map("demo20"), algorithm="tiaco", seed=2, ants=6, iterations=4)
    dense = np.asarray(r.pheromone)
    assert dense.shape == r.pheromone.shape == (400, 8) and len(r.pheromone) == 400
    assert r.pheromone[37, 3] == dense[37, 3] and np.asarray(r.pheromone, dtype=np.float32).dtype == np.float32
    assert np.array_equal(np.asarray(pickle.loads(pickle.dumps(r.pheromone))), dense)
    assert np.array(r.pheromone, copy=True) is not dense


@pytest.mark.parametrize("threads", [-1, 1.5, True, 1025, "2"])
def test_bad_thread_counts_are_refused(threads):
    with pytest.raises(antpath.InvalidParameter, match="threads must be a whole number from 0"):
        antpath.plan(antpath.load_map("demo20"), algorithm="aco", seed=1, threads=threads)


def test_bad_thread_count_on_the_command_line_is_one_line(capsys):
    code, out, err = run(capsys, "plan", "demo20", "--algorithm", "tiaco", "--threads", "-1")
    assert_one_line_error(code, out, err, ["threads", "got -1"])


def test_big_buffers_are_mapped_pages_small_ones_plain_arrays():
    import mmap

    from antpath.aco.buffers import MAPPED_FROM_BYTES, lazy_zeros

    def mapped(a) -> bool:
        while a is not None and not isinstance(a, mmap.mmap):
            a = getattr(a, "base", None) if isinstance(a, np.ndarray) else getattr(a, "obj", None)
        return a is not None

    big = lazy_zeros((MAPPED_FROM_BYTES // 8, 2), np.int32)
    assert mapped(big) and big.shape == (MAPPED_FROM_BYTES // 8, 2) and big.dtype == np.int32
    assert big.flags.c_contiguous and big.flags.writeable and not big.any()
    big[-1, 1] = 7
    assert big.sum() == 7
    small = lazy_zeros(10, np.uint8)
    assert not mapped(small) and small.tolist() == [0] * 10
    # a run's tau and heuristic on a big map are such mapped buffers
    setup = colony._setup(GridMap(np.zeros((400, 400), dtype=bool)), (0, 0), (399, 399), PRESETS["aco"], 1, {})
    assert mapped(setup.tau.tau) and mapped(setup.walk_map.eta_beta) and mapped(setup.out.cells)
