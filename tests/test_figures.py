"""Experiment figures: what they draw is what the results hold."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.colors import LogNorm

import antpath
from antpath.viz.figures import convergence_figure, path_figure, pheromone_figure, pheromone_per_cell


@pytest.fixture(scope="module")
def runs():
    grid = antpath.load_map("demo20")
    return grid, [antpath.plan(grid, algorithm=a, seed=1, ants=10, iterations=8) for a in ("aco", "tiaco")]


def test_convergence_draws_the_median_band_and_the_optimum(tmp_path):
    curves = {"aco": np.array([[np.nan, 50, 47], [52, 49, 46], [51, 48, 45]]),
              "tiaco": np.array([[48, 46, 45], [47, 45, 45]])}
    fig = convergence_figure(curves, optimum=45.0, path=tmp_path / "c.png")
    ax = fig.axes[0]
    aco, tiaco, optimum = ax.lines[:3]
    assert np.allclose(aco.get_ydata(), [51.5, 49, 46])  # NaN ignored in iteration 1
    assert np.allclose(tiaco.get_ydata(), [47.5, 45.5, 45])
    assert optimum.get_linestyle() == "--" and np.allclose(optimum.get_ydata(), 45.0)
    assert len(ax.collections) == 2  # one interquartile band per algorithm
    assert (tmp_path / "c.png").read_bytes()[:4] == b"\x89PNG"


def test_heat_map_is_the_per_cell_sum_on_a_log_scale(tmp_path, runs):
    grid, results = runs
    cells = pheromone_per_cell(results[1], grid)
    assert cells.shape == grid.shape
    assert cells.sum() == pytest.approx(np.asarray(results[1].pheromone).sum())
    fig = pheromone_figure(grid, results, tmp_path / "h.png")
    image = fig.axes[0].images[0]
    assert isinstance(image.norm, LogNorm)
    assert image.get_array().mask[grid.blocked].all()  # obstacles masked
    with pytest.raises(ValueError, match="no pheromone"):
        pheromone_per_cell(antpath.plan(grid, algorithm="astar"), grid)


def test_path_panels_have_the_given_titles(runs):
    grid, results = runs
    fig = path_figure(grid, results, titles=["one", "two"])
    assert [ax.get_title() for ax in fig.axes] == ["one", "two"]
    line = fig.axes[0].lines[0]
    assert list(zip(line.get_ydata(), line.get_xdata())) == results[0].path
