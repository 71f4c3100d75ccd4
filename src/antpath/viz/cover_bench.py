"""The figure of a cover campaign: per-ordering distributions of its metrics, read from its CSV rows.

One panel per metric -- coverage, overlap, length ratio, execution time, planning seconds
(and the per-room coverage when the campaign scored rooms) -- each a box per ordering and
radius over the whole-map runs that were planned (the box the quartiles, the whiskers the
5th and 95th percentiles, the dots the runs beyond them).

Examples
--------
>>> import tempfile, pathlib
>>> from antpath.viz.cover_bench import cover_bench_figure
>>> rows = [{"room": "", "status": "ok", "method": m, "radius_m": "0.15", "coverage": c, "overlap": "1.2",
...          "length_ratio": "1.3", "execution_s": "600", "seconds": "0.4"} for m, c in (("aco", "0.99"), ("nn2opt", "0.98"))]
>>> out = pathlib.Path(tempfile.mkdtemp()) / "cb.png"
>>> fig = cover_bench_figure(rows, out)
>>> out.read_bytes()[:4] == b"\\x89PNG", [ax.get_title() for ax in fig.axes][:2]
(True, ['coverage %', 'overlap (mean passes)'])
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ..errors import PlotWriteError
from ..outputs import figure_save_options

#: (column, panel title, scale): what each panel shows
PANELS = (("coverage", "coverage %", 100.0), ("overlap", "overlap (mean passes)", 1.0),
          ("length_ratio", "length ratio (length / (area / tool width))", 1.0),
          ("execution_s", "execution time (min)", 1 / 60), ("seconds", "plan seconds", 1.0))
_DPI = 80


def _values(rows: Sequence[Mapping[str, str]], column: str, scale: float) -> list[float]:
    return [float(r[column]) * scale for r in rows if r.get(column, "") not in ("", None)]


def _boxes(rows: Sequence[Mapping[str, str]]) -> dict[str, list[Mapping[str, str]]]:
    """Planned rows by ``ordering r=radius``, orderings in first-seen order, radii ascending."""
    methods = list(dict.fromkeys(r["method"] for r in rows))
    keys = sorted({(r["method"], float(r["radius_m"])) for r in rows}, key=lambda k: (methods.index(k[0]), k[1]))
    return {f"{m}\nr={radius:g} m": [r for r in rows if r["method"] == m and float(r["radius_m"]) == radius]
            for m, radius in keys}


def cover_bench_figure(rows: Sequence[Mapping[str, str]], path: str | os.PathLike | None = None) -> Figure:
    """Draw the campaign's distributions (and write them to ``path``, format from the extension).

    Parameters
    ----------
    rows : CSV rows of ``runs.csv`` (strings, as ``read_rows`` gives them)
    path : path, optional

    Returns
    -------
    Figure

    Raises
    ------
    PlotWriteError
        When ``path`` cannot be written.
    """
    planned = [r for r in rows if r.get("status") == "ok"]
    whole = [r for r in planned if r.get("room", "") == ""]
    rooms = [r for r in planned if r.get("room", "") != ""]
    panels = list(PANELS) + ([("coverage", "per-room coverage %", 100.0)] if rooms else [])
    boxes = _boxes(whole)
    width = max(2.6, 0.75 * len(boxes) + 1.0)
    fig = Figure(figsize=(width * min(len(panels), 3), 3.3 * ((len(panels) + 2) // 3)), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots((len(panels) + 2) // 3, min(len(panels), 3), squeeze=False).ravel()
    for ax in axes[len(panels):]:
        ax.set_axis_off()
    for i, (ax, (column, title, scale)) in enumerate(zip(axes, panels)):
        source = _boxes(rooms) if i == len(PANELS) else boxes
        data = [_values(runs, column, scale) for runs in source.values()]
        if any(data):
            ax.boxplot([d if d else [float("nan")] for d in data], whis=(5, 95), widths=0.6,
                       flierprops={"markersize": 3, "alpha": 0.5})
            ax.set_xticks(range(1, len(source) + 1), list(source), fontsize=8)
        ax.set_title(title, fontsize=10)
        ax.grid(axis="y", alpha=0.3)
    fig.suptitle(f"antpath cover-bench: {len(whole)} whole-map runs" + (f", {len(rooms)} room runs" if rooms else ""),
                 fontsize=11)
    if path is not None:
        try:
            fig.savefig(Path(path), dpi=_DPI, **figure_save_options(path))
        except OSError as exc:
            raise PlotWriteError(f"cannot write plot {path}: {exc.strerror or exc}") from None
    return fig
