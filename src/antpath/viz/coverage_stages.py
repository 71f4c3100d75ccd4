"""The coverage stages side by side: wall passes, then lanes, then the whole plan with its transits.

Reads a :class:`~antpath.coverage.result.CoverResult` only (its path and segments), like the
rest of :mod:`antpath.viz`, and draws three panels on the same map: the ``edge`` segments
(the wall passes, driven first in every room), the ``lane`` segments (the lanes over what
the wall passes left), and every segment with the transits and the dock.

Examples
--------
>>> import numpy as np, tempfile, pathlib
>>> from antpath.grid import GridMap
>>> from antpath.coverage.planner import cover
>>> from antpath.viz.coverage_stages import save_stage_figure
>>> grid = GridMap(np.pad(np.zeros((14, 20), bool), 1, constant_values=True), resolution=0.05)
>>> r = cover(grid, (3, 3), robot_radius=1, order="nn2opt", yardstick=False)
>>> out = pathlib.Path(tempfile.mkdtemp()) / "stages.png"
>>> [ax.get_title().split(":")[0] for ax in save_stage_figure(grid, r, out).axes]
['1 walls first', '2 lanes over what is left', '3 the plan']
"""

from __future__ import annotations

import os

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ..coverage.result import CoverResult
from ..grid import GridMap
from .coverage import FIGURE_FORMATS, KINDS, _background, _figure_path, _Frame, _kind_metres, _kind_polylines, _line_width, _save

PANELS = (("1 walls first", ("edge",)), ("2 lanes over what is left", ("lane",)),
          ("3 the plan", ("edge", "lane", "transit")))


def save_stage_figure(grid: GridMap, result: CoverResult, path: str | os.PathLike, *, force: bool = False) -> Figure:
    """Write the three stage panels of ``result`` on ``grid`` to ``path`` (.png, .pdf or .svg).

    Raises
    ------
    UnsupportedOutput, OutputExists
        For another extension, or an existing file antpath did not write (unless ``force``).
    """
    out = _figure_path(path, FIGURE_FORMATS, "figure", force)
    frame = _Frame(grid)
    fig = Figure(figsize=(15, 5.2))
    FigureCanvasAgg(fig)
    polylines = _kind_polylines(result)
    metres = _kind_metres(result, frame.res)
    width = _line_width(frame)
    for k, (title, kinds) in enumerate(PANELS):
        ax = fig.add_subplot(1, 3, k + 1)
        ax.imshow(_background(grid, result, None), extent=frame.extent, origin="upper", interpolation="nearest")
        for kind in kinds:
            if kind in polylines:
                x, y = frame.xy(polylines[kind])
                ax.plot(x, y, color=KINDS[kind][0], linewidth=width, solid_capstyle="butt")
        frame.setup(ax)
        parts = ", ".join(f"{KINDS[kind][1]} {metres.get(kind, 0.0):.0f} {frame.unit}" for kind in kinds)
        ax.set_title(f"{title}: {parts}", fontsize=9)
    fig.suptitle(f"{result.map_name or 'map'}: execution {result.execution_s:.0f} s, overlap {result.overlap:.2f}, "
                 f"{result.rotations_30} turns over 30 degrees", fontsize=10)
    fig.tight_layout()
    _save(fig, out, 110)
    return fig
