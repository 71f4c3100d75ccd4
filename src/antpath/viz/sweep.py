"""Heat maps of a parameter sweep: one figure per metric, one panel per map and preset.

Each panel is a cells grid with the first swept parameter across and the second down
(one row when only one is swept), every cell annotated with its value; cells without a
value (no seed reached the optimum, so no first-optimum iteration) are grey and read
"-". The colour scale is shared by the panels of a figure so they compare at a glance.

Examples
--------
>>> import numpy as np, tempfile, pathlib
>>> from antpath.experiments.sweep import parse_axis
>>> from antpath.viz.sweep import heatmap_figure
>>> axes = [parse_axis("beta=1,7"), parse_axis("rho0=0.1,0.6")]
>>> out = pathlib.Path(tempfile.mkdtemp()) / "share.png"
>>> fig = heatmap_figure([np.array([[0.2, 0.9], [0.5, np.nan]])], ["tiaco"], axes, out,
...                      title="share", form="{:.2f}", metric="share")
>>> out.read_bytes()[:4] == b"\\x89PNG", len(fig.axes)
(True, 2)
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ..errors import InvalidParameter

_PANEL_INCHES = 3.6
_DPI = 80
#: higher is better for the share; lower is better for the others: good is always yellow
_COLOURS = {"share": "viridis", "gap": "viridis_r", "first_optimum": "viridis_r", "ms": "viridis_r"}


def _ticks(values: Sequence) -> list[str]:
    return [f"{v:g}" if isinstance(v, float) else str(v) for v in values]


def heatmap_figure(
    arrays: Sequence[np.ndarray],
    titles: Sequence[str],
    axes: Sequence,
    path: str | os.PathLike | None = None,
    *,
    title: str,
    form: str = "{:.2f}",
    metric: str = "share",
) -> Figure:
    """Draw one heat-map panel per array, side by side, with a shared colour bar.

    Parameters
    ----------
    arrays : sequence of 2-D arrays
        rows = values of ``axes[1]`` (one row with a single axis), columns = ``axes[0]``.
    titles : one panel title per array
    axes : the swept :class:`~antpath.experiments.sweep.Axis` objects (one or two)
    path : where to write the PNG (marked as antpath's in its metadata)
    title : the figure's title (the metric)
    form : format of each cell's annotation
    metric : picks the colour direction (good is yellow)

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    InvalidParameter
        When there is no panel or the titles do not match the arrays.
    """
    if not arrays or len(arrays) != len(titles):
        raise InvalidParameter("heatmap_figure needs one title per panel and at least one panel")
    n = len(arrays)
    ncols = min(n, 3)
    nrows = math.ceil(n / ncols)
    fig = Figure(figsize=(_PANEL_INCHES * ncols + 0.8, _PANEL_INCHES * 0.85 * nrows + 0.6), layout="constrained")
    FigureCanvasAgg(fig)
    panels = fig.subplots(nrows, ncols, squeeze=False).ravel()
    finite = np.concatenate([a[np.isfinite(a)] for a in arrays]) if arrays else np.array([])
    vmin, vmax = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 1.0)
    if metric == "share":
        vmin, vmax = 0.0, 1.0
    image = None
    for ax, values, name in zip(panels, arrays, titles):
        image = _panel(ax, np.asarray(values, float), name, axes, form, metric, vmin, vmax)
    for ax in panels[n:]:
        ax.set_axis_off()
    fig.colorbar(image, ax=list(panels[:n]), shrink=0.85)
    fig.suptitle(title, fontsize=10)
    if path is not None:
        fig.savefig(path, dpi=_DPI, metadata={"Software": "antpath sweep (matplotlib)"})
    return fig


def _panel(ax, values: np.ndarray, name: str, axes: Sequence, form: str, metric: str,
           vmin: float, vmax: float):
    from matplotlib import colormaps

    cmap = colormaps[_COLOURS.get(metric, "viridis")].with_extremes(bad="#b0b0b0")
    image = ax.imshow(np.ma.masked_invalid(values), cmap=cmap, vmin=vmin, vmax=vmax, origin="lower",
                      aspect="auto")
    ax.set_xticks(range(values.shape[1]), _ticks(axes[0].values))
    ax.set_xlabel(axes[0].name)
    if len(axes) > 1:
        ax.set_yticks(range(values.shape[0]), _ticks(axes[1].values))
        ax.set_ylabel(axes[1].name)
    else:
        ax.set_yticks([])
    middle = (vmin + vmax) / 2
    for (i, j), v in np.ndenumerate(values):
        text = "-" if not math.isfinite(v) else form.format(v)
        # dark text on the light half of viridis, light on the dark half
        light = math.isfinite(v) and ((v > middle) != _COLOURS.get(metric, "viridis").endswith("_r"))
        ax.text(j, i, text, ha="center", va="center", fontsize=8, color="black" if light else "white")
    ax.set_title(name, fontsize=9)
    return image
