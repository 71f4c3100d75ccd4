"""A GIF of a colony run, iteration by iteration: pheromone, that iteration's best walk,
best so far.

The frames come from the run itself: a :class:`FrameRecorder` passed as ``on_iteration``
to :func:`antpath.plan` keeps the pheromone and walks after every iteration, which does
not change the run (a test holds the watched and the unwatched run equal), so every frame
is exact for every preset. Drawing only: this module never plans.

Examples
--------
>>> import antpath
>>> from antpath.viz.animation import FrameRecorder
>>> grid = antpath.load_map("demo20")
>>> recorder = FrameRecorder()
>>> result = antpath.plan(grid, algorithm="tiaco", seed=1, ants=10, iterations=4, on_iteration=recorder)
>>> [f.iteration for f in recorder.frames(result)]
[1, 2, 3, 4]
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np

from ..errors import AnimationWriteError, InvalidParameter
from ..grid import GridMap
from ..metrics import count_turns, path_length
from ..outputs import MARK
from ..result import PlanResult


@dataclass
class Frame:
    """The colony after ``iteration`` iterations."""

    iteration: int
    result: PlanResult  # the run's result, with the pheromone and best path of this iteration
    walk: list  # this iteration's best walk ([] if no ant arrived)


class FrameRecorder:
    """An ``on_iteration`` hook that keeps the colony every ``every`` iterations.

    Pass it to the one :func:`antpath.plan` call whose result you report, then ask for
    :meth:`frames` of that result: the animation draws the run itself, not a re-run.
    """

    def __init__(self, every: int = 1):
        self.every = max(int(every), 1)
        self.snapshots: list[tuple[int, np.ndarray, list, list]] = []

    def __call__(self, view) -> None:
        if view.n == 1 or view.n % self.every == 0:
            self.snapshots.append((view.n, view.pheromone.copy(), list(view.walk), list(view.best)))

    def frames(self, full: PlanResult) -> list[Frame]:
        """The frames of the run that produced ``full`` (its last frame is the whole run)."""
        import dataclasses

        total = len(full.history["best_so_far"]) if full.history else 0
        snapshots = list(self.snapshots)
        if not snapshots or total == 0:
            raise InvalidParameter("the run has no iterations to animate (start equals goal?)")
        if snapshots[-1][0] != total:
            snapshots.append((total, full.pheromone, [], full.path))
        frames = []
        for n, pheromone, walk, best in snapshots:
            result = dataclasses.replace(full, path=best, found=bool(best), pheromone=pheromone,
                                         length=path_length(best) if best else math.inf, turns=count_turns(best))
            frames.append(Frame(n, result, walk))
        return frames


#: the GIF's size: inches at FIGURE_DPI (1000 x 500 pixels)
FIGURE_INCHES = (10.0, 5.0)
FIGURE_DPI = 100


def curve_range(lengths: np.ndarray, optimum: float | None) -> tuple[float, float]:
    """The y range of the curve: from just under the optimum (so its line shows) up to the 95th percentile of the lengths.

    Examples
    --------
    >>> import numpy as np
    >>> low, high = curve_range(np.array([60.0, 50.0, 48.0, np.inf]), 45.0)
    >>> low < 45.0 < 48.0 < high
    True

    Raises
    ------
    ValueError
        Never: no finite length gives the range around the optimum (or 0-1).
    """
    finite = lengths[np.isfinite(lengths)]
    if finite.size:
        low, high = float(finite.min()), float(np.percentile(finite, 95))
        if optimum is not None:
            low = min(low, optimum)
    elif optimum is not None:
        low = high = optimum
    else:
        low, high = 0.0, 1.0
    span = max(high - low, 0.02 * max(abs(low), 1.0))
    return low - 0.05 * span, high + 0.05 * span


def _title(frame: Frame, total: int) -> str:
    h = frame.result.history
    k = frame.iteration
    best, so_far, rho = h["best"][k - 1], h["best_so_far"][k - 1], h["rho"][k - 1]

    def length(x: float) -> str:
        return "none" if x is None or not math.isfinite(x) else f"{x:.4f}"

    return (f"{frame.result.algorithm}, seed {frame.result.seed}: iteration {k}/{total}\n"
            f"this iteration's best {length(best)}, best so far {length(so_far)}, rho {rho:.3g}")


class AnimationFigure(NamedTuple):
    """The GIF's figure and the artists each frame updates."""

    fig: Any
    canvas: Any
    heat_ax: Any
    curve_ax: Any
    image: Any  # the pheromone heat map
    walk_line: Any  # this iteration's best walk
    best_line: Any  # the best walk so far
    iteration_line: Any  # iteration bests on the curve
    so_far_line: Any  # best so far on the curve
    title: Any
    cells: list  # per frame: pheromone per cell, obstacles masked
    series: dict  # "best", "best_so_far": per iteration


def animation_figure(grid: GridMap, frames: Sequence[Frame], optimum: float | None = None) -> AnimationFigure:
    """The GIF's figure (1000 x 500 px): heat map with its legend below it, and the length curve down to the optimum.

    Examples
    --------
    >>> import antpath
    >>> grid = antpath.load_map("demo20")
    >>> recorder = FrameRecorder()
    >>> r = antpath.plan(grid, algorithm="aco", seed=1, ants=5, iterations=2, on_iteration=recorder)
    >>> animation_figure(grid, recorder.frames(r), r.optimal_length).curve_ax.get_xlabel()
    'iteration'

    Raises
    ------
    InvalidParameter
        No frames.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.colors import LogNorm
    from matplotlib.figure import Figure

    from .figures import heat_colours, pheromone_per_cell

    if not frames:
        raise InvalidParameter("no frames to animate")
    total = frames[-1].iteration
    full = frames[-1].result.history
    fig = Figure(figsize=FIGURE_INCHES, layout="constrained", dpi=FIGURE_DPI)
    canvas = FigureCanvasAgg(fig)
    heat_ax, curve_ax = fig.subplots(1, 2, width_ratios=(1, 1.2))
    # one colour scale for the whole animation, so frames compare
    cells = [np.ma.masked_array(pheromone_per_cell(f.result, grid), mask=grid.blocked) for f in frames]
    positive = np.concatenate([c.compressed()[c.compressed() > 0] for c in cells])
    norm = LogNorm(vmin=float(positive.min()), vmax=max(float(positive.max()), float(positive.min()) * 10))
    image = heat_ax.imshow(cells[0], cmap=heat_colours(), norm=norm, interpolation="nearest")
    walk_line, = heat_ax.plot([], [], color="#7fff00", linewidth=0.9, linestyle=":", label="iteration's best walk")
    best_line, = heat_ax.plot([], [], color="cyan", linewidth=1.2, label="best so far")
    # below the map, never over it
    heat_ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.01), ncol=2, frameon=False)
    heat_ax.set_xticks([])
    heat_ax.set_yticks([])
    fig.colorbar(image, ax=heat_ax, shrink=0.8, label="pheromone per cell")
    series = {name: np.array([np.nan if v is None else v for v in full[name]], float) for name in ("best", "best_so_far")}
    iteration_line, = curve_ax.plot([], [], ".", color="tab:orange", markersize=3, label="iteration best")
    so_far_line, = curve_ax.plot([], [], color="tab:blue", label="best so far")
    if optimum is not None:
        # drawn over the best-so-far line, which ends on it when the colony finds the optimum
        curve_ax.axhline(optimum, color="tab:red", linestyle="--", linewidth=1.2, zorder=3,
                         label=f"exact optimum {optimum:.4f}")
    curve_ax.set_ylim(*curve_range(series["best"], optimum))
    curve_ax.set_xlim(0.5, total + 0.5)
    curve_ax.set_xlabel("iteration")
    curve_ax.set_ylabel("length (cells)")
    curve_ax.legend(fontsize=8, loc="upper right")
    curve_ax.grid(alpha=0.3)
    title = fig.suptitle("", fontsize=8)
    return AnimationFigure(fig, canvas, heat_ax, curve_ax, image, walk_line, best_line, iteration_line, so_far_line,
                           title, cells, series)


def save_animation(
    grid: GridMap,
    frames: Sequence[Frame],
    path: str | os.PathLike,
    *,
    optimum: float | None = None,
    fps: float = 8.0,
) -> int:
    """Write ``frames`` as a GIF (pillow): heat map with best-so-far path, and the curve.

    Returns the number of frames written.
    """
    from PIL import Image

    a = animation_figure(grid, frames, optimum)
    total = frames[-1].iteration
    iterations = np.arange(1, total + 1)
    images = []
    for frame, data in zip(frames, a.cells):
        k = frame.iteration
        a.image.set_data(data)
        path_cells = frame.result.path
        a.best_line.set_data([c for _, c in path_cells], [r for r, _ in path_cells])
        a.walk_line.set_data([c for _, c in frame.walk], [r for r, _ in frame.walk])
        a.iteration_line.set_data(iterations[:k], a.series["best"][:k])
        a.so_far_line.set_data(iterations[:k], a.series["best_so_far"][:k])
        a.title.set_text(_title(frame, total))
        a.canvas.draw()
        # the layout is fixed after the first frame; recomputing it would double the time
        a.fig.set_layout_engine("none")
        rgba = np.asarray(a.canvas.buffer_rgba())
        images.append(Image.fromarray(rgba[..., :3].copy()).quantize(colors=128))
    duration = int(1000 / fps)
    durations = [duration] * (len(images) - 1) + [duration * 8]  # hold the last frame
    images[0].save(path, save_all=True, append_images=images[1:], duration=durations, loop=0, optimize=True,
                   comment=f"{MARK} animation".encode())  # the mark antpath.outputs looks for
    return len(images)


def write_for_cli(grid: GridMap, frames: Sequence[Frame], path: str) -> int:
    """:func:`save_animation` of recorded frames, a write failure as a typed, one-line error.

    Raises
    ------
    AnimationWriteError
        When the GIF cannot be written (bad directory, permissions, full disk).
    """
    try:
        return save_animation(grid, frames, path, optimum=frames[-1].result.optimal_length)
    except OSError as exc:
        raise AnimationWriteError(f"cannot write animation {path}: {exc.strerror or exc}") from None
