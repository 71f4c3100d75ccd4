"""What the map figures, the GIF and the plan table show: legend, unknown cells, metres, thin maps."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from PIL import Image

import antpath
from antpath.cli import format_table
from antpath.grid import GridMap
from antpath.viz.animation import FrameRecorder, animation_figure, curve_range, save_animation
from antpath.viz.paths import _MAP_COLOURS, map_layers, plot_path, save_path_figure
from conftest import run


def ros_map(folder: Path) -> Path:
    """A 20x30 ROS map, 0.1 m per cell, origin (-1, -2): a free room, a wall, a grey unknown band on the right."""
    pixels = np.full((20, 30), 254, np.uint8)  # free
    pixels[:, 24:] = 205  # unknown (map_saver's grey)
    pixels[10, 2:20] = 0  # a wall
    Image.fromarray(pixels).save(folder / "room.pgm")
    info = {"image": "room.pgm", "resolution": 0.1, "origin": [-1.0, -2.0, 0.0], "negate": 0,
            "occupied_thresh": 0.65, "free_thresh": 0.196}
    (folder / "room.yaml").write_text(yaml.safe_dump(info))
    return folder / "room.yaml"


def test_ros_loader_keeps_a_read_only_unknown_mask(tmp_path):
    grid = antpath.load_map(ros_map(tmp_path))
    assert grid.unknown is not None and grid.unknown[:, 24:].all() and not grid.unknown[:, :24].any()
    assert grid.blocked[:, 24:].all()  # still blocked for planning
    with pytest.raises(ValueError):
        grid.unknown[0, 0] = False
    assert np.array_equal(grid.inflate(1).unknown, grid.unknown)  # copies carry it
    free = antpath.load_map(ros_map(tmp_path), unknown_as_free=True)
    assert free.unknown[:, 24:].all() and not free.blocked[:, 24:].any()
    assert antpath.load_map("demo20").unknown is None


def test_unknown_mask_must_match_the_map():
    with pytest.raises(antpath.InvalidMap, match="unknown mask"):
        GridMap(np.zeros((2, 3), bool), unknown=np.zeros((3, 2), bool))


def test_unknown_cells_are_drawn_apart_from_walls(tmp_path):
    grid = antpath.load_map(ros_map(tmp_path))
    ax = plot_path(grid, antpath.plan(grid, (0, 0), (19, 20), algorithm="astar"))
    drawn = ax.images[0].get_array()
    assert (drawn[:, 24:] == 3).all() and (drawn[10, 2:20] == 2).all()
    colours = {_MAP_COLOURS(ax.images[0].norm(v)) for v in (0, 1, 2, 3)}
    assert len(colours) == 4  # free, radius band, wall and unknown: four colours


def test_figure_legend_names_start_goal_path_band_and_unknown(tmp_path):
    original = antpath.load_map(ros_map(tmp_path))
    grown = original.inflate(1)
    result = antpath.plan(grown, (0, 0), (19, 20), algorithm="astar")
    out = tmp_path / "plot.png"
    save_path_figure(grown, [result, result], out, original=original)
    assert out.read_bytes()[:4] == b"\x89PNG"
    assert (map_layers(grown, original) == 1).any()  # the wall's inflated band
    fig = Figure()
    FigureCanvasAgg(fig)
    ax = plot_path(grown, result, fig.add_subplot(), original=original, legend=True)
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == ["start", "goal", "path", "inflated by the robot radius", "wall / obstacle", "unknown"]


def test_axes_are_in_metres_on_a_map_with_a_resolution(tmp_path):
    grid = antpath.load_map(ros_map(tmp_path))
    ax = plot_path(grid, antpath.plan(grid, (0, 0), (19, 20), algorithm="astar"))
    assert ax.get_xlabel() == "x (m)" and ax.get_ylabel() == "y (m)"
    for position, label in zip(ax.get_xticks(), ax.get_xticklabels()):
        # column c's centre is at x = origin_x + (c + 0.5) * resolution
        assert float(label.get_text()) == pytest.approx(-1.0 + (position + 0.5) * 0.1)
    for position, label in zip(ax.get_yticks(), ax.get_yticklabels()):
        # row 0 is the top: y = origin_y + (height - row - 0.5) * resolution
        assert float(label.get_text()) == pytest.approx(-2.0 + (20 - position - 0.5) * 0.1)
    assert len(ax.get_xticks()) >= 2
    cells_only = plot_path(antpath.load_map("demo20"), antpath.plan(antpath.load_map("demo20")))
    assert list(cells_only.get_xticks()) == [] and cells_only.get_xlabel() == ""


def test_a_one_row_map_is_drawn_tall_enough_to_read(tmp_path):
    grid = GridMap(np.zeros((1, 300), bool))
    out = tmp_path / "thin.png"
    save_path_figure(grid, [antpath.plan(grid, algorithm="astar")] * 2, out)
    fig = Figure()
    FigureCanvasAgg(fig)
    ax = plot_path(grid, antpath.plan(grid, algorithm="astar"))
    fig = ax.figure
    fig.canvas.draw()
    box = ax.images[0].get_window_extent()
    assert box.height >= 30, "a 1x300 map drawn at least 30 pixels tall"
    assert box.width / box.height <= 8.5  # stretched to at most 1:8
    with Image.open(out) as image:
        assert image.height >= 200  # two panels, one per row, each readable


def test_plan_table_shows_metres_on_a_map_with_a_resolution(tmp_path, capsys):
    path = ros_map(tmp_path)
    code, out, _ = run(capsys, "plan", path, "--algorithm", "astar", "--start", "0,0", "--goal", "19,20")
    assert code == 0
    header, row = out.splitlines()[:2]
    columns = dict(zip(header.split("  ") and header.split(), row.split()))
    assert "length m" in header and "optimal m" in header
    grid = antpath.load_map(path)
    result = antpath.plan(grid, (0, 0), (19, 20), algorithm="astar")
    table = format_table("room", grid, [result])
    cells = table.splitlines()[1].split()
    assert f"{result.length * 0.1:.2f}" in cells and f"{result.length:.4f}" in cells
    assert "length m" not in format_table("demo20", antpath.load_map("demo20"), [antpath.plan(antpath.load_map("demo20"))])
    assert columns["map"] == str(path)


def test_gif_shows_the_optimum_and_keeps_the_legend_off_the_map(tmp_path):
    grid = antpath.load_map("demo30")
    recorder = FrameRecorder()
    result = antpath.plan(grid, algorithm="aco", seed=1, ants=10, iterations=6, on_iteration=recorder)
    frames = recorder.frames(result)
    out = tmp_path / "run.gif"
    assert save_animation(grid, frames, out, optimum=result.optimal_length) == 6
    with Image.open(out) as image:
        assert image.size == (1000, 500)
    low, high = curve_range(np.array(result.history["best"]), result.optimal_length)
    assert low < result.optimal_length <= min(result.history["best"]) < high
    drawn = animation_figure(grid, frames, result.optimal_length)
    drawn.canvas.draw()
    bottom, top = drawn.curve_ax.get_ylim()
    assert bottom < result.optimal_length < top  # the optimum line inside the curve's range
    legend = drawn.heat_ax.get_legend().get_window_extent()
    heat = drawn.image.get_window_extent()
    assert legend.y1 <= heat.y0 + 1, "the heat map's legend sits below the map, not over it"


@pytest.mark.parametrize("lengths, optimum", [([np.inf, np.inf], 40.0), ([50.0, 50.0], 50.0), ([np.inf], None)])
def test_curve_range_is_never_empty(lengths, optimum):
    low, high = curve_range(np.array(lengths), optimum)
    assert low < high
    if optimum is not None:
        assert low < optimum < high


def test_plan_animate_says_it_is_drawing(tmp_path, capsys):
    code, _, err = run(capsys, "plan", "demo20", "--algorithm", "tiaco", "--seed", "1", "--iterations", "3",
                       "--animate", tmp_path / "a.gif")
    assert code == 0 and f"drawing 3 frames into {tmp_path / 'a.gif'}" in err
