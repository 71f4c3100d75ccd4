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


def _title(frame: Frame, total: int) -> str:
    h = frame.result.history
    k = frame.iteration
    best, so_far, rho = h["best"][k - 1], h["best_so_far"][k - 1], h["rho"][k - 1]

    def length(x: float) -> str:
        return "none" if x is None or not math.isfinite(x) else f"{x:.4f}"

    return (f"{frame.result.algorithm}, seed {frame.result.seed}: iteration {k}/{total}\n"
            f"this iteration's best {length(best)}, best so far {length(so_far)}, rho {rho:.3g}")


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
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.colors import LogNorm
    from matplotlib.figure import Figure
    from PIL import Image

    from .figures import heat_colours, pheromone_per_cell

    if not frames:
        raise InvalidParameter("no frames to animate")
    total = frames[-1].iteration
    full = frames[-1].result.history
    fig = Figure(figsize=(8.0, 4.0), layout="constrained", dpi=80)
    canvas = FigureCanvasAgg(fig)
    heat_ax, curve_ax = fig.subplots(1, 2, width_ratios=(1, 1.2))
    # one colour scale for the whole animation, so frames compare
    cells = [np.ma.masked_array(pheromone_per_cell(f.result, grid), mask=grid.blocked) for f in frames]
    positive = np.concatenate([c.compressed()[c.compressed() > 0] for c in cells])
    norm = LogNorm(vmin=float(positive.min()), vmax=max(float(positive.max()), float(positive.min()) * 10))
    image = heat_ax.imshow(cells[0], cmap=heat_colours(), norm=norm, interpolation="nearest")
    walk_line, = heat_ax.plot([], [], color="white", linewidth=0.8, linestyle=":", label="iteration's best walk")
    best_line, = heat_ax.plot([], [], color="cyan", linewidth=1.2, label="best so far")
    heat_ax.legend(fontsize=6, loc="lower left")
    heat_ax.set_xticks([])
    heat_ax.set_yticks([])
    fig.colorbar(image, ax=heat_ax, shrink=0.8, label="pheromone per cell")
    iterations = np.arange(1, total + 1)
    series = {name: np.array([np.nan if v is None else v for v in full[name]], float) for name in ("best", "best_so_far")}
    iteration_line, = curve_ax.plot([], [], ".", color="tab:orange", markersize=3, label="iteration best")
    so_far_line, = curve_ax.plot([], [], color="tab:blue", label="best so far")
    if optimum is not None:
        curve_ax.axhline(optimum, color="black", linestyle="--", linewidth=1, label="exact optimum")
    finite = series["best"][np.isfinite(series["best"])]
    if finite.size:
        low = min(finite.min(), optimum or finite.min())
        curve_ax.set_ylim(low * 0.98, float(np.percentile(finite, 95)) * 1.05)
    curve_ax.set_xlim(0.5, total + 0.5)
    curve_ax.set_xlabel("iteration")
    curve_ax.set_ylabel("length (cells)")
    curve_ax.legend(fontsize=7, loc="upper right")
    curve_ax.grid(alpha=0.3)
    title = fig.suptitle("", fontsize=8)

    images = []
    for frame, data in zip(frames, cells):
        k = frame.iteration
        image.set_data(data)
        path_cells = frame.result.path
        best_line.set_data([c for _, c in path_cells], [r for r, _ in path_cells])
        walk_line.set_data([c for _, c in frame.walk], [r for r, _ in frame.walk])
        iteration_line.set_data(iterations[:k], series["best"][:k])
        so_far_line.set_data(iterations[:k], series["best_so_far"][:k])
        title.set_text(_title(frame, total))
        canvas.draw()
        # the layout is fixed after the first frame; recomputing it would double the time
        fig.set_layout_engine("none")
        rgba = np.asarray(canvas.buffer_rgba())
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
