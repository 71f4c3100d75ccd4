"""The colony animation: frames recorded from the run itself, written as a GIF."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

import antpath
import antpath.metrics
from antpath.cli import main
from antpath.viz.animation import FrameRecorder, save_animation


@pytest.fixture(scope="module")
def grid():
    return antpath.load_map("demo20")


def colony_frames(grid, *, algorithm, seed, every=1, **parameters):
    """The frames of one plan() run, recorded through its on_iteration hook."""
    recorder = FrameRecorder(every)
    result = antpath.plan(grid, algorithm=algorithm, seed=seed, on_iteration=recorder, **parameters)
    return recorder.frames(result)


@pytest.mark.parametrize("algorithm", ["aco", "tiaco"])
def test_frames_are_the_run_iteration_by_iteration(grid, algorithm):
    # tiaco with a short schedule: stage 3 of formula 6 (which uses the total) is inside
    frames = colony_frames(grid, algorithm=algorithm, seed=2, ants=10, iterations=12, n_ta=2, n_tb=4)
    assert [f.iteration for f in frames] == list(range(1, 13))
    full = antpath.plan(grid, algorithm=algorithm, seed=2, ants=10, iterations=12, n_ta=2, n_tb=4)
    assert np.array_equal(frames[-1].result.pheromone, full.pheromone)
    assert frames[-1].result.path == full.path
    for f in frames:
        so_far = full.history["best_so_far"][f.iteration - 1]
        assert f.result.length == so_far  # inf while no ant has arrived
        if f.result.path:
            assert antpath.metrics.path_length(f.result.path) == so_far
        if f.walk:
            assert antpath.metrics.path_length(f.walk) == full.history["best"][f.iteration - 1]
    assert not np.array_equal(frames[0].result.pheromone, frames[-1].result.pheromone)


def test_every_keeps_first_and_last(grid):
    frames = colony_frames(grid, algorithm="acs", seed=1, ants=5, iterations=10, every=4)
    assert [f.iteration for f in frames] == [1, 4, 8, 10]


def test_gif_has_one_image_per_frame(grid, tmp_path):
    frames = colony_frames(grid, algorithm="aco", seed=1, ants=8, iterations=4)
    assert save_animation(grid, frames, tmp_path / "a.gif", optimum=31.5563) == 4
    with Image.open(tmp_path / "a.gif") as gif:
        assert gif.format == "GIF" and gif.n_frames == 4
        first = np.asarray(gif.convert("RGB"))
        gif.seek(3)
        assert not np.array_equal(first, np.asarray(gif.convert("RGB")))


def test_plan_animate_flag(tmp_path, capsys):
    out = tmp_path / "colony.gif"
    assert main(["plan", "demo20", "--algorithm", "tiaco", "--seed", "3", "--iterations", "3",
                 "--ants", "8", "--animate", str(out)]) == 0
    with Image.open(out) as gif:
        assert gif.n_frames == 3
    assert main(["plan", "demo20", "--algorithm", "dijkstra", "--animate", str(out)]) == 2
    assert "--animate needs one colony algorithm" in capsys.readouterr().err
    assert main(["plan", "demo20", "--algorithm", "aco", "--animate", str(tmp_path / "a.mp4")]) == 2
    assert main(["plan", "demo20", "--algorithm", "aco", "--iterations", "2",
                 "--animate", str(tmp_path / "missing" / "a.gif")]) == 2
    assert "cannot write animation" in capsys.readouterr().err


def test_animate_when_start_equals_goal_prints_the_table_and_says_why_no_gif(tmp_path, capsys):
    out = tmp_path / "colony.gif"
    code = main(["plan", "demo20", "--algorithm", "tiaco", "--start", "0,0", "--goal", "0,0", "--seed", "1",
                 "--animate", str(out)])
    captured = capsys.readouterr()
    assert code == 0 and "Traceback" not in captured.err
    assert "tiaco" in captured.out and "0.0000" in captured.out
    assert "start equals goal" in captured.err and "no GIF written" in captured.err
    assert not out.exists()
