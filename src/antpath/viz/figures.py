"""Experiment figures: convergence curves, pheromone heat maps, best-path panels.

Like :mod:`antpath.viz.paths`, these only read results (histories, paths, final
pheromone) and draw on matplotlib's Agg canvas, so they work headless; planners never
import them.

- :func:`convergence_figure`: best-so-far length against iteration, one line per
  algorithm (median over seeds, interquartile band), the exact optimum dashed
  (the paper's Figs. 6 and 8).
- :func:`pheromone_figure`: final pheromone per cell (sum of its 8 outgoing edges), log
  colour scale, one panel per run.
- :func:`path_figure`: one map panel per run with its best path (the paper's Figs. 5, 7).

Examples
--------
>>> import numpy as np, tempfile, pathlib
>>> from antpath.viz.figures import convergence_figure
>>> curves = {"aco": np.array([[50, 47, 46], [49, 49, 46]]), "tiaco": np.array([[47, 46, 46]])}
>>> out = pathlib.Path(tempfile.mkdtemp()) / "conv.png"
>>> fig = convergence_figure(curves, optimum=45.7, path=out)
>>> out.exists(), [line.get_label() for line in fig.axes[0].lines][:2]
(True, ['aco', 'tiaco'])
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import LogNorm
from matplotlib.figure import Figure

from ..errors import InvalidParameter
from ..grid import GridMap
from ..outputs import figure_save_options
from ..result import PlanResult
from .paths import legend_handles, map_layers, plot_path

_PANEL_INCHES = 3.2
#: small PNGs: these figures are committed to the repository
_DPI = 80


def _grid_of_panels(n: int, extra_height: float = 0.5):
    ncols = min(n, 4)
    nrows = math.ceil(n / ncols)
    fig = Figure(figsize=(_PANEL_INCHES * ncols, _PANEL_INCHES * nrows + extra_height), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(nrows, ncols, squeeze=False).ravel()
    for ax in axes[n:]:
        ax.set_axis_off()
    return fig, axes[:n]


def convergence_figure(
    curves: Mapping[str, np.ndarray],
    optimum: float | None,
    path: str | os.PathLike | None = None,
    *,
    title: str | None = None,
) -> Figure:
    """Best-so-far length per iteration: median over seeds and its interquartile band.

    Parameters
    ----------
    curves : mapping label -> array (seeds x iterations)
        Each row one seed's best-so-far history; NaN where no ant had arrived yet.
    optimum : float, optional
        The exact optimum, drawn as a dashed line.
    path : path, optional
        Where to write the figure (format from the extension).
    """
    fig = Figure(figsize=(6.4, 4.0), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    for label, values in curves.items():
        values = np.asarray(values, dtype=float)
        iterations = np.arange(1, values.shape[1] + 1)
        with np.errstate(all="ignore"):
            # NaN before a seed's first arrival: the statistics are over seeds that arrived
            q1, median, q3 = np.nanpercentile(values, [25, 50, 75], axis=0) if np.isfinite(values).any() \
                else (np.full(values.shape[1], np.nan),) * 3
        line, = ax.plot(iterations, median, label=label, linewidth=1.6)
        ax.fill_between(iterations, q1, q3, color=line.get_color(), alpha=0.2, linewidth=0)
    if optimum is not None:
        ax.axhline(optimum, color="black", linestyle="--", linewidth=1, label=f"exact optimum {optimum:.4f}")
    ax.set_xlabel("iteration")
    ax.set_ylabel("best-so-far length (cells)")
    finite = [np.nanpercentile(np.asarray(v, float), 75, axis=0) for v in curves.values()
              if np.isfinite(np.asarray(v, float)).any()]
    if finite and optimum is not None:
        # the early iterations are far off; keep the interesting part readable
        top = max(float(np.nanmax(f[len(f) // 10:])) for f in finite)
        ax.set_ylim(optimum * 0.99, max(top * 1.01, optimum * 1.05))
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    ax.set_title(title or "median best-so-far length over seeds (band: interquartile range)", fontsize=9)
    if path is not None:
        fig.savefig(path, dpi=_DPI, **figure_save_options(path))
    return fig


def pheromone_per_cell(result: PlanResult, grid: GridMap) -> np.ndarray:
    """Final pheromone summed over each cell's 8 outgoing edges, as a (rows, cols) array."""
    if result.pheromone is None:
        raise InvalidParameter(f"{result.algorithm}: the result carries no pheromone (not a colony run?)")
    tau = np.asarray(result.pheromone, dtype=float)
    return tau.sum(axis=1).reshape(grid.height, grid.width)


def pheromone_figure(
    grid: GridMap,
    results: Sequence[PlanResult],
    path: str | os.PathLike | None = None,
    *,
    titles: Sequence[str] | None = None,
    suptitle: str | None = None,
) -> Figure:
    """One heat map per colony run: final pheromone per cell on a log colour scale."""
    fig, axes = _grid_of_panels(len(results))
    for i, (ax, result) in enumerate(zip(axes, results)):
        cells = np.ma.masked_array(pheromone_per_cell(result, grid), mask=grid.blocked)
        positive = cells.compressed()[cells.compressed() > 0]
        vmin = float(positive.min()) if positive.size else 1e-6
        vmax = max(float(positive.max()) if positive.size else 1.0, vmin * 10)
        cmap = heat_colours()
        image = ax.imshow(cells, cmap=cmap, norm=LogNorm(vmin=vmin, vmax=vmax), interpolation="nearest")
        if result.path:
            ax.plot([c for _, c in result.path], [r for r, _ in result.path], color="cyan", linewidth=0.6,
                    linestyle=":", label="best path")
        ax.set_title(titles[i] if titles else result.algorithm, fontsize=8)
        ax.set_xticks([])
        ax.set_yticks([])
        fig.colorbar(image, ax=ax, shrink=0.8, label="pheromone (sum of 8 edges)")
    if suptitle:
        fig.suptitle(suptitle, fontsize=9)
    if path is not None:
        fig.savefig(path, dpi=_DPI, **figure_save_options(path))
    return fig


def heat_colours():
    from matplotlib import colormaps

    return colormaps["magma"].with_extremes(bad="#4a4a4a")  # obstacles: masked, drawn grey


def path_figure(
    grid: GridMap,
    results: Sequence[PlanResult],
    path: str | os.PathLike | None = None,
    *,
    titles: Sequence[str] | None = None,
    suptitle: str | None = None,
) -> Figure:
    """One map panel per result with its best path; titles default to length and turns."""
    fig, axes = _grid_of_panels(len(results))
    for i, (ax, result) in enumerate(zip(axes, results)):
        plot_path(grid, result, ax, title=titles[i] if titles else None, legend=False)
    handles = legend_handles(map_layers(grid), with_path=any(r.path for r in results))
    fig.legend(handles=handles, loc="outside lower center", ncol=len(handles), fontsize=7, frameon=False)
    if suptitle:
        fig.suptitle(suptitle, fontsize=9)
    if path is not None:
        fig.savefig(path, dpi=_DPI, **figure_save_options(path))
    return fig
