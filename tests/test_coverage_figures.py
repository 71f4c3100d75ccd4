"""Coverage figures and animation, drawn on hand-made plans of a generated floor plan."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from PIL import Image  # noqa: E402
from scipy import ndimage  # noqa: E402

from antpath.coverage.result import CoverResult, Segment  # noqa: E402
from antpath.errors import InvalidParameter, OutputExists, UnsupportedOutput  # noqa: E402
from antpath.io import save_map  # noqa: E402
from antpath.io.floorplan import generate_floorplan  # noqa: E402
from antpath.viz.coverage import first_cleaned, save_cover_animation, save_cover_figure  # noqa: E402

RADIUS_M = 0.3


def _serpentine(plan, reachable: np.ndarray, spacing: int) -> tuple[list, list]:
    """Serpentine lanes along rows of each room; straight transits between them."""
    points: list[tuple[int, int]] = []
    segments: list[Segment] = []
    flip = False
    for room in range(1, plan.n_rooms + 1):
        inside = reachable & (plan.rooms == room)
        for row in np.flatnonzero(inside.any(axis=1))[::spacing]:
            cols = np.flatnonzero(inside[row])
            run = max(np.split(cols, np.flatnonzero(np.diff(cols) > 1) + 1), key=len)
            lane = [(int(row), int(c)) for c in (run[::-1] if flip else run)]
            flip = not flip
            if points:
                a, b = np.array(points[-1]), np.array(lane[0])
                n = int(np.abs(b - a).max())
                hop = [tuple(int(v) for v in np.rint(a + (b - a) * k / n)) for k in range(1, n + 1)] if n else []
                segments.append(Segment("transit", len(points) - 1, len(points) - 1 + len(hop)))
                points += hop[:-1]
            segments.append(Segment("lane", len(points), len(points) + len(lane) - 1))
            points += lane
    return points, segments


def toy_result(plan) -> CoverResult:
    """A plan of the right shape (not a good one): an edge run, serpentine lanes, transits."""
    grid = plan.grid
    r = RADIUS_M / grid.resolution
    free = ~grid.blocked & ~plan.keepout
    admissible = ndimage.distance_transform_edt(np.pad(free, 1))[1:-1, 1:-1] > r
    labels, _ = ndimage.label(admissible)
    reachable = labels == np.bincount(labels.ravel())[1:].argmax() + 1
    start = tuple(int(v) for v in np.argwhere(reachable & (plan.rooms == 1))[0])
    edge = [(start[0], start[1] + k) for k in range(5) if reachable[start[0], start[1] + k]]
    points, segments = _serpentine(plan, reachable, int(1.6 * r))
    shift = len(edge)
    segments = [Segment("edge", 0, shift - 1), Segment("transit", shift - 1, shift)] + [
        Segment(s.kind, s.start + shift, s.end + shift) for s in segments]
    path = np.array(edge + points, dtype=np.int64)
    passes = np.zeros(grid.shape, dtype=np.int32)
    for s in segments:
        away = np.ones(grid.shape, dtype=bool)
        away[tuple(path[s.start:s.end + 1].T)] = False
        passes += (ndimage.distance_transform_edt(away) <= r) & free
    covered = passes > 0
    sweepable = (ndimage.distance_transform_edt(~reachable) <= r) & free
    length = float(np.hypot(*np.diff(path, axis=0).T).sum()) * grid.resolution
    return CoverResult(
        path=path, segments=segments, coverage=float((covered & sweepable).sum() / sweepable.sum()),
        coverage_free=float(covered.sum() / free.sum()), overlap=float(passes[covered].mean()),
        length_m=length, execution_s=length / 0.3, order="toy", order_cost=10.0, yardstick_cost=9.5,
        resolution=grid.resolution, origin=grid.origin, map_name=grid.name,
        parameters={"robot_radius_m": RADIUS_M}, free=~grid.blocked, reachable=reachable,
        sweepable=sweepable, covered=covered, passes=passes, rooms=plan.rooms, forbidden=plan.keepout)


@pytest.fixture(scope="module")
def drawn():
    plan = generate_floorplan(5, width_m=8, height_m=6, rooms=(2, 4), keepout=True)
    return plan, toy_result(plan)


def test_figure_written_with_every_layer_in_the_legend(tmp_path, drawn):
    plan, result = drawn
    out = tmp_path / "cover.png"
    fig = save_cover_figure(plan.grid, result, out, unknown=plan.unknown)
    image = Image.open(out)
    assert image.format == "PNG" and image.size[0] > 800 and image.size[1] > 400
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    for wanted in ("lanes", "transits", "edge pass", "dock / start", "wall / obstacle",
                   "keepout (forbidden)", "missed sweepable", "rooms, tinted"):
        assert any(label.startswith(wanted) for label in labels), (wanted, labels)
    missed = int((result.sweepable & ~result.covered).sum())
    assert any(f"({missed} cells" in label for label in labels)
    title = fig.texts[0].get_text() if fig.texts else fig._suptitle.get_text()
    assert f"{result.coverage:.1%}" in title and f"{result.length_m:.1f} m" in title and "execution" in title
    plan_ax, passes_ax = fig.axes[:2]
    assert plan_ax.get_xlabel() == "x [m]" and passes_ax.get_title().startswith("coverage count")
    assert len(fig.axes) == 3  # the two panels and the passes colour bar


def test_axes_are_map_frame_metres(drawn, tmp_path):
    plan, result = drawn
    fig = save_cover_figure(plan.grid, result, tmp_path / "m.png")
    lanes = fig.axes[0].lines[0]  # the first kind drawn: the edge run, starting at the dock
    x0, y0 = lanes.get_xdata()[0], lanes.get_ydata()[0]
    row, col = result.path[0]
    g = plan.grid
    assert x0 == pytest.approx(g.origin[0] + (col + 0.5) * g.resolution)
    assert y0 == pytest.approx(g.origin[1] + (g.height - row - 0.5) * g.resolution)
    left, right = fig.axes[0].get_xlim()
    assert g.origin[0] <= left < right <= g.origin[0] + g.width * g.resolution


def test_pdf_and_svg_too(drawn, tmp_path):
    plan, result = drawn
    for name in ("cover.pdf", "cover.svg"):
        save_cover_figure(plan.grid, result, tmp_path / name)
        assert b"antpath figure" in (tmp_path / name).read_bytes()
        save_cover_figure(plan.grid, result, tmp_path / name)  # a rerun replaces its own figure


@pytest.mark.parametrize("name", ["cover.jpg", "cover.gif", "cover.txt", "cover"])
def test_figure_refuses_an_unsupported_extension(drawn, tmp_path, name):
    plan, result = drawn
    with pytest.raises(UnsupportedOutput, match="extension"):
        save_cover_figure(plan.grid, result, tmp_path / name)
    assert not (tmp_path / name).exists()


@pytest.mark.parametrize("name", ["sweep.png", "sweep.mp4"])
def test_animation_refuses_an_unsupported_extension(drawn, tmp_path, name):
    plan, result = drawn
    with pytest.raises(UnsupportedOutput, match=r"\.gif"):
        save_cover_animation(plan.grid, result, tmp_path / name, frames=2)


def test_never_overwrites_an_input_map_image(drawn, tmp_path):
    plan, result = drawn
    image = tmp_path / "house.png"
    save_map(plan.grid, image)  # the map as a PNG: an input
    before = image.read_bytes()
    with pytest.raises(OutputExists):
        save_cover_figure(plan.grid, result, image)
    gif = tmp_path / "sweep.gif"
    gif.write_bytes(b"GIF89a not ours")
    with pytest.raises(OutputExists):
        save_cover_animation(plan.grid, result, gif, frames=2)
    assert image.read_bytes() == before and gif.read_bytes() == b"GIF89a not ours"
    save_cover_figure(plan.grid, result, image, force=True)
    assert image.read_bytes() != before


def test_mask_of_another_shape_is_refused(drawn, tmp_path):
    plan, result = drawn
    import dataclasses

    wrong = dataclasses.replace(result, passes=np.zeros((3, 3), dtype=int))
    with pytest.raises(InvalidParameter, match="passes mask has shape"):
        save_cover_figure(plan.grid, wrong, tmp_path / "x.png")


def test_gif_frames_show_the_cleaned_area_growing(drawn, tmp_path):
    plan, result = drawn
    out = tmp_path / "sweep.gif"
    assert save_cover_animation(plan.grid, result, out, frames=5, fps=5, unknown=plan.unknown) == 5
    gif = Image.open(out)
    assert gif.n_frames == 5 and gif.info.get("duration") == 200
    cleaned_blue = []
    for k in range(gif.n_frames):
        gif.seek(k)
        rgb = np.asarray(gif.convert("RGB")).astype(int)
        # the cleaned tint: light blue over the floor (blue channel well above red)
        cleaned_blue.append(int(((rgb[..., 2] - rgb[..., 0]) > 50).sum()))
    assert cleaned_blue == sorted(cleaned_blue) and cleaned_blue[-1] > cleaned_blue[0]
    save_cover_animation(plan.grid, result, out, frames=2)  # its own GIF: replaced
    assert Image.open(out).n_frames == 2
    with pytest.raises(InvalidParameter, match="frames"):
        save_cover_animation(plan.grid, result, out, frames=1)


def test_first_cleaned_covers_the_path_and_grows():
    path = np.array([[2, 2], [2, 9], [6, 9]])
    result = CoverResult(path=path, segments=[Segment("lane", 0, 2)], coverage=1.0, coverage_free=1.0,
                         overlap=1.0, length_m=11.0)
    first = first_cleaned(result, (9, 12), 1.5)
    assert first[2, 2] == 0.0 and 1.5 < first[6, 9] <= 2.0  # reached before the last point, by the radius
    assert np.isfinite(first[tuple(path.T)]).all()
    assert np.isinf(first[8, 0]) and np.isinf(first[0, 11])  # far from the path
    assert first[2, 5] < first[2, 8] < first[4, 9]  # along the path, in order
