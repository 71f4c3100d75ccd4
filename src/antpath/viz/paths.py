"""Figures of planned paths: the map, start, goal and each planner's path.

Plots only read results; planners never import this module. Figures are drawn on
matplotlib's Agg canvas directly (no pyplot, no display), so this works on a headless
machine and leaves no global figure state behind.

Examples
--------
>>> import numpy as np, antpath
>>> from antpath.viz.paths import plot_path
>>> grid = antpath.GridMap(np.zeros((5, 5), dtype=bool))
>>> ax = plot_path(grid, antpath.plan(grid, algorithm="astar"))
>>> ax.get_title()
'astar: length 5.6569, 0 turns'
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure

from ..errors import InvalidParameter
from ..grid import GridMap
from ..outputs import figure_metadata
from ..result import PlanResult

# free, grown by the robot radius, blocked
_MAP_COLOURS = ListedColormap(["white", "#b0b0b0", "black"])
#: panel size in inches; a map is drawn square-celled inside it
_PANEL_INCHES = 4.0


def _title(result: PlanResult) -> str:
    if not result.found:
        return f"{result.algorithm}: no path"
    return f"{result.algorithm}: length {result.length:.4f}, {result.turns} turns"


def plot_path(
    grid: GridMap,
    result: PlanResult,
    ax: Axes | None = None,
    title: str | None = None,
    *,
    original: GridMap | None = None,
) -> Axes:
    """Draw the map with start, goal and ``result``'s path on ``ax`` (a new figure if None).

    Parameters
    ----------
    grid : GridMap
        The map the path was planned on (after obstacle inflation, if any).
    result : PlanResult
        A planner's result; its path is drawn through the cell centres.
    ax : matplotlib Axes, optional
        Where to draw; by default a new Agg figure with one axes.
    title : str, optional
        Panel title; by default the algorithm, the length in cells and the number of turns.
    original : GridMap, optional
        The map before inflation: cells blocked only by the robot radius are drawn grey.

    Returns
    -------
    The axes drawn on.
    """
    if ax is None:
        fig = Figure(figsize=(_PANEL_INCHES, _PANEL_INCHES))
        FigureCanvasAgg(fig)
        ax = fig.add_subplot()
    layers = grid.blocked.astype(np.int8) * 2
    if original is not None and original.shape == grid.shape:
        layers[grid.blocked & ~original.blocked] = 1
    ax.imshow(layers, cmap=_MAP_COLOURS, vmin=0, vmax=2, interpolation="nearest", origin="upper")
    if result.path:
        rows = [r for r, _ in result.path]
        cols = [c for _, c in result.path]
        # x is the column and y the row, so the picture matches the text file
        ax.plot(cols, rows, color="tab:blue", linewidth=1.8, label="path")
        start, goal = result.path[0], result.path[-1]
        ax.plot(start[1], start[0], "o", color="tab:green", markersize=7, label="start")
        ax.plot(goal[1], goal[0], "*", color="tab:red", markersize=11, label="goal")
    ax.set_title(_title(result) if title is None else title, fontsize=9)
    ax.set_xticks([])
    ax.set_yticks([])
    return ax


def _mark_endpoints(ax: Axes, start: Sequence[int], goal: Sequence[int]) -> None:
    ax.plot(start[1], start[0], "o", color="tab:green", markersize=7)
    ax.plot(goal[1], goal[0], "*", color="tab:red", markersize=11)


def save_path_figure(
    grid: GridMap,
    results: Sequence[PlanResult],
    path: str | os.PathLike,
    *,
    start: Sequence[int] | None = None,
    goal: Sequence[int] | None = None,
    original: GridMap | None = None,
    suptitle: str | None = None,
) -> None:
    """Write one figure with a panel per result (one per algorithm) to ``path``.

    The file format follows the extension (``.png``, ``.pdf``, ``.svg``, ...). ``start``
    and ``goal`` are marked on panels whose planner found no path. Raises ``OSError``
    when the file cannot be written.
    """
    if not results:
        raise InvalidParameter("save_path_figure needs at least one result")
    n = len(results)
    ncols = min(n, 4)
    nrows = math.ceil(n / ncols)
    fig = Figure(figsize=(_PANEL_INCHES * ncols, _PANEL_INCHES * nrows + 0.4), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(nrows, ncols, squeeze=False).ravel()
    for ax, result in zip(axes, results):
        plot_path(grid, result, ax, original=original)
        if not result.path and start is not None and goal is not None:
            _mark_endpoints(ax, start, goal)
    for ax in axes[n:]:
        ax.set_axis_off()
    if suptitle:
        fig.suptitle(suptitle, fontsize=10)
    fig.savefig(path, dpi=100, metadata=figure_metadata(path))  # the mark antpath.outputs looks for


def supported_formats() -> list[str]:
    """File extensions (without dot) :func:`save_path_figure` can write."""
    return sorted(FigureCanvasAgg(Figure()).get_supported_filetypes())
