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
from ..outputs import figure_save_options
from ..result import PlanResult

# free, grown by the robot radius, blocked, unknown (blocked because the map does not know)
_MAP_COLOURS = ListedColormap(["white", "#b0b0b0", "black", "#9db4cf"])
_LAYER_NAMES = ("free", "inflated by the robot radius", "wall / obstacle", "unknown")
#: panel size in inches; a map is drawn square-celled inside it
_PANEL_INCHES = 4.0
#: the most a map is drawn wider than tall (or taller than wide); thinner maps are stretched
_MAX_DRAWN_RATIO = 8.0


def _title(result: PlanResult, grid: GridMap) -> str:
    if not result.found:
        return f"{result.algorithm}: no path"
    metres = f" ({result.length * grid.resolution:.2f} m)" if grid.resolution_declared else ""
    return f"{result.algorithm}: length {result.length:.4f}{metres}, {result.turns} turns"


def map_layers(grid: GridMap, original: GridMap | None = None) -> np.ndarray:
    """Per cell: 0 free, 1 blocked only by the robot radius, 2 wall, 3 unknown (see ``GridMap.unknown``).

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.grid import GridMap
    >>> g = GridMap(np.array([[0, 1, 1]], dtype=bool), unknown=np.array([[0, 0, 1]], dtype=bool))
    >>> map_layers(g).tolist()
    [[0, 2, 3]]

    Raises
    ------
    ValueError
        Never for a valid GridMap (``original`` of another shape is ignored).
    """
    layers = grid.blocked.astype(np.int8) * 2
    base = original if original is not None and original.shape == grid.shape else grid
    if base is not grid:
        layers[grid.blocked & ~base.blocked] = 1
    unknown = base.unknown if base.unknown is not None else grid.unknown
    if unknown is not None:
        layers[unknown & grid.blocked] = 3
    return layers


def drawn_aspect(grid: GridMap) -> float:
    """matplotlib's ``aspect`` for the map: 1 (square cells) unless it is thinner than 1:8, then stretched to 1:8.

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.grid import GridMap
    >>> drawn_aspect(GridMap(np.zeros((10, 20), dtype=bool))), drawn_aspect(GridMap(np.zeros((1, 300), dtype=bool)))
    (1.0, 37.5)

    Raises
    ------
    ValueError
        Never for a valid GridMap.
    """
    ratio = grid.width / grid.height
    drawn = min(max(ratio, 1.0 / _MAX_DRAWN_RATIO), _MAX_DRAWN_RATIO)
    return ratio / drawn


def _metre_axes(ax: Axes, grid: GridMap) -> None:
    """Ticks in metres (ROS world coordinates of the cell centres) on a map with a resolution; none otherwise."""
    from matplotlib.ticker import MaxNLocator

    if not grid.resolution_declared:
        ax.set_xticks([])
        ax.set_yticks([])
        return
    res, (x0, y0) = grid.resolution, grid.origin
    # column c spans x0 + c*res .. x0 + (c+1)*res; row r counts down from the top edge
    xs = MaxNLocator(5).tick_values(x0, x0 + grid.width * res)
    xs = xs[(xs >= x0) & (xs <= x0 + grid.width * res)]
    ax.set_xticks((xs - x0) / res - 0.5, [f"{x:g}" for x in xs], fontsize=7)
    top = y0 + grid.height * res
    ys = MaxNLocator(5).tick_values(y0, top)
    ys = ys[(ys >= y0) & (ys <= top)]
    ax.set_yticks((top - ys) / res - 0.5, [f"{y:g}" for y in ys], fontsize=7)
    ax.set_xlabel("x (m)", fontsize=7, labelpad=1)
    ax.set_ylabel("y (m)", fontsize=7, labelpad=1)


def legend_handles(layers: np.ndarray, with_path: bool = True) -> list:
    """Legend entries for what a map panel shows: start, goal, path, and the map layers present.

    Examples
    --------
    >>> import numpy as np
    >>> [h.get_label() for h in legend_handles(np.array([[0, 2]]))]
    ['start', 'goal', 'path', 'wall / obstacle']

    Raises
    ------
    ValueError
        Never.
    """
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles = [Line2D([], [], marker="o", color="tab:green", linestyle="", markersize=7, label="start"),
               Line2D([], [], marker="*", color="tab:red", linestyle="", markersize=11, label="goal")]
    if with_path:
        handles.append(Line2D([], [], color="tab:blue", linewidth=1.8, label="path"))
    present = set(np.unique(layers).tolist())
    for value in (1, 2, 3):
        if value in present:
            handles.append(Patch(facecolor=_MAP_COLOURS.colors[value], edgecolor="grey", label=_LAYER_NAMES[value]))
    return handles


def plot_path(
    grid: GridMap,
    result: PlanResult,
    ax: Axes | None = None,
    title: str | None = None,
    *,
    original: GridMap | None = None,
    legend: bool | None = None,
) -> Axes:
    """Draw the map with start, goal and ``result``'s path on ``ax`` (a new figure if None).

    Walls are black, cells the map marks unknown (``GridMap.unknown``) blue-grey, cells
    blocked only by the robot radius light grey. On a map with a resolution the axes are
    in metres (ROS world coordinates); maps thinner than 1:8 are stretched to 1:8.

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
    legend : bool, optional
        A legend below the panel (start, goal, path, the map's layers); by default only
        on a new figure (:func:`save_path_figure` draws one for all panels).

    Returns
    -------
    The axes drawn on.

    Raises
    ------
    ValueError
        When matplotlib cannot draw on ``ax``.
    """
    new = ax is None
    if ax is None:
        fig = Figure(figsize=_panel_inches(grid), layout="constrained")
        FigureCanvasAgg(fig)
        ax = fig.add_subplot()
    layers = map_layers(grid, original)
    ax.imshow(layers, cmap=_MAP_COLOURS, vmin=0, vmax=3, interpolation="nearest", origin="upper",
              aspect=drawn_aspect(grid))
    if result.path:
        rows = [r for r, _ in result.path]
        cols = [c for _, c in result.path]
        # x is the column and y the row, so the picture matches the text file
        ax.plot(cols, rows, color="tab:blue", linewidth=1.8, label="path")
        start, goal = result.path[0], result.path[-1]
        # markers may sit on the map's edge: drawn whole, not clipped by the axes
        ax.plot(start[1], start[0], "o", color="tab:green", markersize=7, label="start", clip_on=False, zorder=3)
        ax.plot(goal[1], goal[0], "*", color="tab:red", markersize=11, label="goal", clip_on=False, zorder=3)
    ax.set_title(_title(result, grid) if title is None else title, fontsize=9)
    _metre_axes(ax, grid)
    if new if legend is None else legend:
        handles = legend_handles(layers)
        ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.06 if grid.resolution_declared else 0.0),
                  ncol=min(len(handles), 3), fontsize=7, frameon=False)
    return ax


def _panel_inches(grid: GridMap) -> tuple[float, float]:
    """(width, height) in inches of one map panel, by the map's drawn shape."""
    ratio = grid.width / grid.height / drawn_aspect(grid)
    if ratio >= 1:
        width = min(_PANEL_INCHES * ratio, 2.5 * _PANEL_INCHES)
        return width, max(width / ratio + 0.6, 2.0)
    height = min(_PANEL_INCHES / ratio, 2.5 * _PANEL_INCHES)
    return max(height * ratio + 0.6, 2.0), height + 0.6


def _mark_endpoints(ax: Axes, start: Sequence[int], goal: Sequence[int]) -> None:
    ax.plot(start[1], start[0], "o", color="tab:green", markersize=7, clip_on=False, zorder=3)
    ax.plot(goal[1], goal[0], "*", color="tab:red", markersize=11, clip_on=False, zorder=3)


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
    and ``goal`` are marked on panels whose planner found no path. One legend below the
    panels names start, goal, path and the map's layers. Maps wider than 2:1 get one
    panel per row.

    Examples
    --------
    >>> import tempfile, pathlib, antpath
    >>> grid = antpath.load_map("demo20")
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "demo20.png"
    >>> save_path_figure(grid, [antpath.plan(grid)], out)
    >>> out.read_bytes()[:4]
    b'\x89PNG'

    Raises
    ------
    InvalidParameter
        No results.
    OSError
        The file cannot be written.
    """
    if not results:
        raise InvalidParameter("save_path_figure needs at least one result")
    n = len(results)
    panel_w, panel_h = _panel_inches(grid)
    ncols = 1 if panel_w > 2 * panel_h else min(n, 4)
    nrows = math.ceil(n / ncols)
    fig = Figure(figsize=(panel_w * ncols, panel_h * nrows + 0.8), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(nrows, ncols, squeeze=False).ravel()
    for ax, result in zip(axes, results):
        plot_path(grid, result, ax, original=original, legend=False)
        if not result.path and start is not None and goal is not None:
            _mark_endpoints(ax, start, goal)
    for ax in axes[n:]:
        ax.set_axis_off()
    handles = legend_handles(map_layers(grid, original), with_path=any(r.path for r in results))
    # as many legend entries per row as the figure is wide (about 1.7 inches each), so none is cut off
    per_row = max(1, min(len(handles), int(panel_w * ncols / 1.7)))
    fig.legend(handles=handles, loc="outside lower center", ncol=per_row, fontsize=8, frameon=False)
    if suptitle:
        fig.suptitle(suptitle, fontsize=10)
    fig.savefig(path, dpi=100, **figure_save_options(path))  # the mark antpath.outputs looks for


def supported_formats() -> list[str]:
    """File extensions (without dot) :func:`save_path_figure` can write."""
    return sorted(FigureCanvasAgg(Figure()).get_supported_filetypes())
