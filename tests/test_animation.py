"""The colony animation: frames are checked re-runs, written as a GIF."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

import antpath
from antpath.animation import colony_frames, save_animation
from antpath.cli import main


@pytest.fixture(scope="module")
def grid():
    return antpath.load_map("demo20")


def test_fixed_rho_frames_are_exact_prefixes(grid):
    frames = colony_frames(grid, algorithm="aco", seed=4, ants=10, iterations=6)
    assert [f.iteration for f in frames] == list(range(1, 7)) and all(f.exact for f in frames)
    full = frames[-1].result.history
    for f in frames:
        assert f.result.history["best_so_far"] == full["best_so_far"][: f.iteration]


def test_adaptive_rho_frames_after_ntb_are_flagged(grid):
    # stage 3 of formula 6 uses the total iteration count: re-runs shorter than the
    # whole cannot follow it once n > nTb and stagnation triggers it
    frames = colony_frames(grid, algorithm="tiaco", seed=2, ants=10, iterations=12, n_ta=2, n_tb=4,
                           every=1)
    exact = {f.iteration: f.exact for f in frames}
    assert all(exact[k] for k in range(1, 5))  # up to nTb the schedule ignores the total
    assert exact[12]
    assert not all(exact[k] for k in range(5, 12))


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
