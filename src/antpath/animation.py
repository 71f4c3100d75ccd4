"""A GIF of a colony run, iteration by iteration: pheromone, best walk, best so far.

The colony records no per-iteration pheromone, and this module does not reach into its
loop. Frame k is instead the same seed re-run with ``iterations=k`` (a few ms each): the
run is deterministic, so its first k iterations are the first k of the full run *as
long as nothing in them depends on the total iteration count*. One thing does: stage 3
of the adaptive rho (formula 6) uses rho0^((n_max - n + 1)/n_max) with n_max the total,
so for ``tiaco`` the frames after nTb can differ from the full run. Each frame is
therefore checked rather than assumed: its history (iteration best, best so far, mean,
rho, arrivals, deadlocks) must equal the first k entries of the full run's; a frame
that fails is marked "approximate" in its title. The last frame is always the full run.
An exact animation of every preset needs a per-iteration callback in the colony loop
(see docs/reproduce.md).

Examples
--------
>>> import antpath, tempfile, pathlib
>>> from antpath.animation import colony_frames
>>> grid = antpath.load_map("demo20")
>>> frames = colony_frames(grid, algorithm="aco", seed=1, ants=10, iterations=4)
>>> [f.iteration for f in frames], all(f.exact for f in frames)
([1, 2, 3, 4], True)
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .errors import AntpathError, InvalidParameter
from .grid import GridMap
from .result import PlanResult

Cell = tuple[int, int]

#: history series whose prefix must match for a frame to count as exact
_FINGERPRINT = ("best", "best_so_far", "mean", "rho", "arrived", "deadlocked")


@dataclass
class Frame:
    """The colony after ``iteration`` iterations."""

    iteration: int
    result: PlanResult  # the re-run with iterations=iteration: its pheromone and best path
    exact: bool  # its history equals the full run's first ``iteration`` entries


def _same_prefix(short: dict, full: dict, k: int) -> bool:
    for name in _FINGERPRINT:
        a, b = short.get(name), full.get(name)
        if a is None or b is None:
            continue
        if not np.array_equal(np.asarray(a[:k], float), np.asarray(b[:k], float), equal_nan=True):
            return False
    return True


def colony_frames(
    grid: GridMap,
    start: Cell | None = None,
    goal: Cell | None = None,
    *,
    algorithm: str = "tiaco",
    seed: int = 0,
    every: int = 1,
    **parameters: Any,
) -> list[Frame]:
    """One frame per ``every`` iterations (and the last), by deterministic re-runs."""
    from .planner import plan

    full = plan(grid, start, goal, algorithm=algorithm, seed=seed, **parameters)
    if full.history is None:
        raise ValueError(f"{algorithm} is not a colony planner: there is nothing to animate")
    total = len(full.history["best_so_far"])
    steps = sorted(set(range(every, total, max(every, 1))) | {1, total}) if total > 1 else [1]
    frames = []
    for k in steps:
        if k == total:
            frames.append(Frame(k, full, True))
            continue
        run = plan(grid, start, goal, algorithm=algorithm, seed=seed, **{**parameters, "iterations": k})
        frames.append(Frame(k, run, _same_prefix(run.history, full.history, k)))
    return frames


def _title(frame: Frame, total: int) -> str:
    h = frame.result.history
    k = frame.iteration
    best, so_far, rho = h["best"][k - 1], h["best_so_far"][k - 1], h["rho"][k - 1]

    def length(x: float) -> str:
        return "none" if x is None or not math.isfinite(x) else f"{x:.4f}"

    note = "" if frame.exact else "  (approximate: rho stage 3 depends on the total)"
    return (f"{frame.result.algorithm}, seed {frame.result.seed}: iteration {k}/{total}{note}\n"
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
        raise ValueError("no frames to animate")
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
    best_line, = heat_ax.plot([], [], color="cyan", linewidth=1.2)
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
    images[0].save(path, save_all=True, append_images=images[1:], duration=durations, loop=0, optimize=True)
    return len(images)


def save_colony_animation(
    grid: GridMap,
    path: str | os.PathLike,
    start: Cell | None = None,
    goal: Cell | None = None,
    *,
    algorithm: str = "tiaco",
    seed: int = 0,
    every: int = 1,
    fps: float = 8.0,
    **parameters: Any,
) -> list[Frame]:
    """Re-run, check and draw a colony run as ``path`` (a .gif); returns the frames."""
    frames = colony_frames(grid, start, goal, algorithm=algorithm, seed=seed, every=every, **parameters)
    save_animation(grid, frames, path, optimum=frames[-1].result.optimal_length, fps=fps)
    return frames


class AnimationWriteError(AntpathError):
    """The GIF could not be written (bad directory, permissions, full disk)."""


def check_target(path: str, algorithm: str) -> None:
    """Refuse up front what ``antpath plan --animate`` cannot do (before any run)."""
    from .planner import colony_presets

    if not str(path).lower().endswith(".gif"):
        raise InvalidParameter(f"--animate {path}: the animation is a GIF; name the file FILE.gif")
    if algorithm not in colony_presets():
        raise InvalidParameter(
            f"--animate needs one colony algorithm ({', '.join(colony_presets())}), got {algorithm!r}")


def write_for_cli(grid: GridMap, path: str, start: Cell, goal: Cell, **kwargs: Any) -> list[Frame]:
    """:func:`save_colony_animation` with a write failure as a typed, one-line error."""
    try:
        return save_colony_animation(grid, path, start, goal, **kwargs)
    except OSError as exc:
        raise AnimationWriteError(f"cannot write animation {path}: {exc.strerror or exc}") from None
