"""Issue 16: ``antpath cover`` as a new user meets it (every item but 13, the lane stage).

Errors before any work (every number, every output), atomic outputs, keepout masks of
another geometry, array-likes, honest warnings (the floor the robot cannot reach and why, a
tool wider than the robot, a map without a resolution), enough digits, the best of
``--order all`` written, progress, the memory guard, the compile notice, the yardstick's
budget, thinned and labelled poses. ``CASES``: one per row of docs/errors.md, "Coverage
planning: what a new user met".
"""

from __future__ import annotations

import csv
import io
import json
import subprocess
import sys
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
import yaml

import antpath
from antpath.coverage import checks
from antpath.coverage.planner import STAGES, cover
from antpath.coverage.reach import reach_warning, unreachable_report
from antpath.coverage.space import configuration_space
from antpath.coverage.words import count, percent
from antpath.errors import AntpathWarning, InvalidParameter, KeepoutMismatch, MapTooLarge
from antpath.grid import GridMap
from antpath.io.poses import pose_kinds, save_poses, selected, thin_indices
from antpath.io.ros import save_ros
from conftest import assert_one_line_error, run

DOCS = Path(__file__).resolve().parents[1] / "docs" / "errors.md"


def two_rooms(door: int = 16) -> GridMap:
    """Two 2 x 2 m rooms at 0.05 m side by side, a wall between them with a door ``door`` cells wide."""
    blocked = np.zeros((40, 81), bool)
    blocked[:, 40] = True
    blocked[12:12 + door, 40] = False
    return GridMap(blocked, resolution=0.05, name="two_rooms")


@pytest.fixture
def house(tmp_path) -> Path:
    save_ros(two_rooms(), tmp_path / "house.yaml")
    return tmp_path / "house.yaml"


@pytest.fixture
def no_plan(monkeypatch):
    """cover() replaced by a function that fails the test: the refusal must come before any planning."""
    def planned(*args, **kwargs):
        raise AssertionError("planned before the bad input was refused")

    monkeypatch.setattr(antpath.coverage, "cover", planned)


QUICK = ["--order", "nn2opt", "--no-yardstick", "--no-progress", "--start", "10,10"]


# -- 1. every number checked, from the command and from Python ------------------------------
@dataclass(frozen=True)
class Case:
    argv: tuple  # after "antpath cover MAP"
    words: tuple  # in the one error line


CASES = {
    "cover-max-room-nan": Case(("--max-room-m2", "nan"), ("--max-room-m2", "got nan")),
    "cover-max-room-zero": Case(("--max-room-m2", "0"), ("--max-room-m2", "from 1 to", "got 0")),
    "cover-max-room-negative": Case(("--max-room-m2", "-3"), ("--max-room-m2", "got -3")),
    "cover-speed-inf": Case(("--speed-mps", "inf"), ("--speed-mps", "got inf")),
    "cover-speed-another-unit": Case(("--speed-mps", "300"), ("--speed-mps", "<= 20", "got 300")),
    "cover-turn-speed-nan": Case(("--turn-speed-radps", "nan"), ("--turn-speed-radps", "got nan")),
    "cover-radius-zero": Case(("--robot-radius", "0"), ("--robot-radius", "> 0", "got 0")),
    "cover-radius-m-nan": Case(("--robot-radius-m", "nan"), ("--robot-radius-m", "got nan")),
    "cover-tool-width-inf": Case(("--tool-width-m", "inf"), ("--tool-width-m", "got inf")),
    "cover-lane-overlap-nan": Case(("--lane-overlap-m", "nan"), ("--lane-overlap-m", "got nan")),
    "cover-seed-negative": Case(("--seed", "-1"), ("--seed", "got -1")),
    "cover-seed-unicode-digits": Case(("--seed", "٣"), ("--seed", "invalid whole number")),
    "cover-number-underscore": Case(("--speed-mps", "1_0"), ("--speed-mps", "invalid number")),
    "cover-yardstick-budget-zero": Case(("--yardstick-budget-s", "0"), ("--yardstick-budget-s", "got 0")),
    "cover-thin-tolerance-negative": Case(("--thin-tolerance-m", "-1"), ("--thin-tolerance-m", "got -1")),
    "cover-resolution-nan": Case(("--resolution", "nan"), ("--resolution", "got nan")),
    "cover-plot-bad-extension": Case(("--plot", "OUT/plan.gif"), ("--plot", "'.gif'", ".png")),
    "cover-plot-missing-folder": Case(("--plot", "OUT/no/plan.png"), ("--plot", "does not exist")),
    "cover-animate-bad-extension": Case(("--animate", "OUT/sweep.mp4"), ("--animate", ".gif")),
    "cover-poses-bad-extension": Case(("--poses", "OUT/plan.txt"), ("poses", "'.txt'")),
    "cover-poses-missing-folder": Case(("--poses", "OUT/no/plan.csv"), ("--poses", "does not exist")),
    "cover-poses-foreign-file": Case(("--poses", "OUT/notes.csv"), ("notes.csv", "--force")),
    "cover-json-out-bad-extension": Case(("--json-out", "OUT/plan.txt"), ("--json-out", ".json")),
    "cover-json-out-foreign-file": Case(("--json-out", "OUT/notes.json"), ("notes.json", "--force")),
    "cover-two-outputs-one-file": Case(("--poses", "OUT/a.json", "--json-out", "OUT/a.json"), ("both name",)),
    "cover-keepout-resolution": Case(("--keepout", "COARSE"), ("keepout mask", "0.1 m per cell", "0.05 m per cell")),
    "cover-keepout-origin": Case(("--keepout", "SHIFTED"), ("keepout mask", "origin (1, 0)", "Nav2 places")),
    "cover-keepout-speed-mask": Case(("--keepout", "SPEED"), ("speed mask", "mode: scale", "forbids no cell")),
}


def _argv(case: Case, tmp_path: Path) -> list[str]:
    (tmp_path / "notes.csv").write_text("my own notes\n")
    (tmp_path / "notes.json").write_text('{"mine": 1}\n')
    masks = {"COARSE": GridMap(np.zeros((40, 81), bool), resolution=0.1),
             "SHIFTED": GridMap(np.zeros((40, 81), bool), resolution=0.05, origin=(1.0, 0.0))}
    out = []
    for a in case.argv:
        if a in masks:
            save_ros(masks[a], tmp_path / f"{a.lower()}.yaml")
            a = str(tmp_path / f"{a.lower()}.yaml")
        elif a == "SPEED":
            save_ros(GridMap(np.zeros((40, 81), bool), resolution=0.05), tmp_path / "speed.yaml")
            text = (tmp_path / "speed.yaml").read_text().replace("mode: trinary", "mode: scale")
            (tmp_path / "speed.yaml").write_text(text)
            a = str(tmp_path / "speed.yaml")
        out.append(a.replace("OUT", str(tmp_path)))
    return out


@pytest.mark.parametrize("name", list(CASES))
def test_bad_input_is_one_line_before_any_planning(name, house, tmp_path, capsys, request):
    if not name.startswith("cover-keepout"):  # a mask is read (and refused) as the space stage starts
        request.getfixturevalue("no_plan")
    assert_one_line_error(*run(capsys, "cover", house, *QUICK, *_argv(CASES[name], tmp_path)),
                          list(CASES[name].words))


def test_every_case_is_a_row_of_docs_errors_md():
    text = DOCS.read_text()
    missing = [name for name in CASES if f"`{name}`" not in text]
    assert missing == []


@pytest.mark.parametrize("options, words", [
    ({"max_room_m2": float("nan")}, "max_room_m2"), ({"max_room_m2": 0}, "max_room_m2"),
    ({"max_room_m2": -3}, "max_room_m2"), ({"speed_mps": float("inf")}, "speed_mps"),
    ({"robot_radius": 0}, "robot_radius"), ({"seed": 1.5}, "seed"), ({"seed": -1}, "seed"),
    ({"edges": "no"}, "edges"), ({"yardstick": 1}, "yardstick"), ({"yardstick_budget_s": float("nan")}, "budget"),
])
def test_python_callers_get_the_same_checks(options, words):
    with pytest.raises(InvalidParameter, match=words):
        cover(two_rooms(), (10, 10), order="nn2opt", **options)


def test_max_room_none_never_cuts_zones(capsys, house):
    code, out, _ = run(capsys, "cover", house, *QUICK, "--max-room-m2", "none", "--rooms", "none")
    assert code == 0 and "1 room;" in out


@pytest.mark.parametrize("argv, words", [
    (["--width-m", "nan"], ["width_m", "finite", "nan"]), (["--height-m", "inf"], ["height_m", "finite", "inf"]),
    (["--resolution", "0"], ["resolution", "got 0"]), (["--width-m", "1_0"], ["--width-m", "invalid number"]),
    (["--seed", "٣"], ["--seed", "invalid whole number"]), (["--rooms", "0"], ["rooms", "1 <= min"]),
])
def test_generate_floorplan_numbers_are_checked(argv, words, tmp_path, capsys):
    code, out, err = run(capsys, "generate", "floorplan", "--seed", "1", "--out", tmp_path / "g.yaml", *argv)
    assert_one_line_error(code, out, err, words)
    assert not (tmp_path / "g.yaml").exists()


# -- 2. advice that fits the command ----------------------------------------------------
def test_force_replaces_a_foreign_file_and_never_an_input(capsys, house, tmp_path):
    notes = tmp_path / "notes.csv"
    notes.write_text("mine\n")
    assert run(capsys, "cover", house, *QUICK, "--poses", notes, "--force")[0] == 0
    assert notes.read_text().startswith("x,y,yaw,kind\n")
    code, out, err = run(capsys, "cover", house, *QUICK, "--poses", house, "--force")
    assert_one_line_error(code, out, err, ["input of this run"])


def test_a_map_without_free_floor_says_so_not_a_radius_below_zero():
    with pytest.raises(antpath.errors.NothingAdmissible, match="no free cell") as info:
        cover(np.ones((5, 5), bool), robot_radius=1)
    assert "below 0" not in str(info.value)


# -- 3. outputs: atomic, before stdout --------------------------------------------------------
def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path, monkeypatch):
    from antpath import outputs

    r = cover(two_rooms(), (10, 10), order="nn2opt", yardstick=False)
    out = tmp_path / "plan.csv"
    save_poses(r, out)
    before = out.read_bytes()

    def full_disk(stream_self, *a):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(outputs.os, "fsync", lambda fd: full_disk(None))
    with pytest.raises(antpath.errors.OutputWriteError, match="No space left"):
        save_poses(r, out, thin=True)
    assert out.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["plan.csv"]


def test_a_closed_pipe_does_not_lose_the_poses(house, tmp_path):
    out = tmp_path / "plan.csv"
    command = [sys.executable, "-m", "antpath", "cover", str(house), *QUICK, "--poses", str(out)]
    proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    first = proc.stdout.readline()
    proc.stdout.close()  # `| head -1`
    proc.wait(timeout=120)
    assert first.startswith(b"map ")
    rows = list(csv.reader(out.open()))
    assert rows[0] == ["x", "y", "yaw", "kind"] and len(rows) > 10 and all(len(r) == 4 for r in rows)


def test_json_out_is_the_json_and_marked(capsys, house, tmp_path):
    out = tmp_path / "plan.json"
    assert run(capsys, "cover", house, *QUICK, "--json-out", out)[0] == 0
    payload = json.loads(out.read_text())
    assert payload["written_by"] == "antpath cover" and "unreachable" in payload and "warnings" in payload
    assert run(capsys, "cover", house, *QUICK, "--json-out", out)[0] == 0  # its own file: replaced


# -- 4. keepout masks -------------------------------------------------------------------------
def test_real_speed_mask_is_refused(benchmarks_dir):
    folder = benchmarks_dir / "floorplans" / "nav2"
    grid = antpath.load_map(folder / "depot.yaml")
    with pytest.raises(KeepoutMismatch, match="speed mask"):
        configuration_space(grid, robot_radius_m=0.15, keepout=folder / "depot_speed.yaml")
    space = configuration_space(grid, robot_radius_m=0.15, keepout=folder / "depot_keepout.yaml")
    assert space.forbidden.any()  # the keepout mask itself: same geometry, accepted


def test_a_keepout_of_the_same_geometry_is_accepted(tmp_path):
    mask = np.zeros((40, 81), bool)
    mask[30:35, 5:10] = True
    save_ros(GridMap(mask, resolution=0.05), tmp_path / "keep.yaml")
    space = configuration_space(two_rooms(), (10, 10), robot_radius_m=0.15, keepout=tmp_path / "keep.yaml")
    assert space.forbidden[32, 7] and not space.forbidden[10, 10]


# -- 5. array-likes -----------------------------------------------------------------------
@pytest.mark.parametrize("convert", [np.asarray, lambda a: a.astype(int).tolist()])
def test_cover_takes_array_likes_as_plan_does(convert, check_cover):
    blocked = np.zeros((12, 15), bool)
    blocked[6, 3:12] = True
    r = check_cover(cover(convert(blocked), robot_radius=1, order="nn2opt", yardstick=False))
    assert r.coverage >= 0.99 and r.free.shape == (12, 15)


# -- 6. radius, tool width, no resolution -------------------------------------------------
def test_a_tool_wider_than_the_robot_is_a_warning():
    with pytest.warns(AntpathWarning, match="wider than the robot"):
        r = cover(two_rooms(), (10, 10), robot_radius_m=0.15, tool_width_m=1.0, order="nn2opt", yardstick=False)
    assert any("wider than the robot" in w for w in r.warnings)
    with warnings.catch_warnings():
        warnings.simplefilter("error", AntpathWarning)
        cover(two_rooms(), (10, 10), robot_radius_m=0.15, order="nn2opt", yardstick=False)


def test_a_map_without_resolution_refuses_metres_and_warns_of_cells(capsys, tmp_path):
    np.savetxt(tmp_path / "m.txt", np.zeros((12, 20), int), fmt="%d")
    for argv in (["--poses", tmp_path / "p.csv"], ["--start-m", "1,1"], ["--max-room-m2", "30"]):
        code, out, err = run(capsys, "cover", tmp_path / "m.txt", "--no-progress", "--order", "nn2opt", *argv)
        assert_one_line_error(code, out, err, ["needs the map's resolution", "--resolution"])
    assert not (tmp_path / "p.csv").exists()
    code, out, err = run(capsys, "cover", tmp_path / "m.txt", "--no-progress", "--order", "nn2opt")
    assert code == 0 and "lengths are in cells" in err and "length cells" in out and "no resolution" in out


# -- 7. counts and digits --------------------------------------------------------------------
def test_rooms_none_is_one_room_in_zones(capsys, benchmarks_dir):
    house = benchmarks_dir / "floorplans" / "aws_small_house" / "map.yaml"
    code, out, _ = run(capsys, "cover", house, "--rooms", "none", "--order", "nn2opt", "--no-yardstick",
                       "--no-progress", "--robot-radius-m", "0.3", "--max-room-m2", "40")
    rooms_line = [line for line in out.splitlines() if "zone" in line][0]
    assert code == 0 and rooms_line.startswith("1 room, cleaned in ") and "zones of at most 40 m^2" in rooms_line


def test_percent_never_rounds_a_miss_away():
    assert percent(0.9997) == "99.97" and percent(0.99997) == "99.997" and percent(1.0) == "100.00"
    assert percent(0.00001, 1) == "0.001" and percent(0.0) == "0.00"
    assert count(1, "room") == "1 room" and count(3, "room") == "3 rooms"


# -- 8. --order all writes its best --------------------------------------------------------
def test_order_all_writes_the_fastest_plan(capsys, house, tmp_path):
    out = tmp_path / "plan.json"
    code, stdout, _ = run(capsys, "cover", house, "--order", "all", "--seed", "1", "--no-yardstick",
                          "--no-progress", "--json-out", out)
    assert code == 0
    payload = json.loads(out.read_text())
    fastest = min(payload["results"], key=lambda r: r["execution_s"])
    assert payload["best"] == fastest["order"]
    starred = [line.split()[0] for line in stdout.splitlines() if line.endswith("  *")]
    assert starred == [fastest["order"]] and "lowest execution time" in stdout


# -- 9. (and issue 15's 5) the floor the robot cannot reach -----------------------------------
def _space(blocked, start, radius, keepout=None):
    return configuration_space(GridMap(blocked, resolution=0.1), start, robot_radius=radius, keepout=keepout)


def test_each_reason_on_a_map_made_for_it():
    blocked = np.zeros((14, 40), bool)
    blocked[:, 13] = True           # room A | room B: a door 3 cells wide, narrower than the robot (4)
    blocked[6:9, 13] = False
    blocked[:, 26] = True           # room B | room C: no opening at all
    report = unreachable_report(_space(blocked, (6, 5), 2))
    by_reason = {r.reason: r for r in report if r.fits_robot}
    assert set(by_reason) == {"opening", "closed"}
    assert by_reason["opening"].opening_m == pytest.approx(0.3)   # the door's 3 cells
    assert by_reason["opening"].area_m2 == pytest.approx(by_reason["closed"].area_m2, rel=0.2)
    assert 13 < by_reason["closed"].cell[1] or by_reason["closed"].cell[1] > 26
    # a keepout line instead of the wall: cut off by keepout zones
    keep = np.zeros_like(blocked)
    keep[:, 20] = True
    open_map = np.zeros_like(blocked)
    assert unreachable_report(_space(open_map, (6, 5), 1, keep))[0].reason == "keepout"


def test_a_diagonal_gap_is_named():
    diag = np.ones((12, 12), bool)
    diag[1:6, 1:6] = False
    diag[6:11, 6:11] = False         # touching only diagonally at (5, 5)-(6, 6)
    space = configuration_space(GridMap(diag, resolution=0.1), (3, 3), robot_radius=0.5)
    assert [r.reason for r in unreachable_report(space) if r.fits_robot] == ["diagonal"]


def test_the_warning_says_how_much_where_and_why(capsys, tmp_path):
    blocked = two_rooms(door=7).blocked   # a 0.35 m door: the robot of 0.4 m does not pass
    save_ros(GridMap(blocked, resolution=0.05), tmp_path / "h.yaml")
    code, out, err = run(capsys, "cover", tmp_path / "h.yaml", *QUICK, "--robot-radius-m", "0.2")
    assert code == 0
    warning = [line for line in err.splitlines() if line.startswith("antpath: warning:")]
    assert len(warning) == 1
    assert "the robot can clean only" in warning[0] and "opening about 0.35 m wide" in warning[0]
    assert "narrower than the robot (0.4 m)" in warning[0] and "(x, y) = (" in warning[0]
    row = [line for line in out.splitlines() if line.startswith("nn2opt")][0].split()
    assert float(row[1]) > 99 and float(row[2]) < 50   # coverage of sweepable, then of the free floor
    r = cover(GridMap(blocked, resolution=0.05), (10, 10), robot_radius_m=0.2, order="nn2opt", yardstick=False)
    assert r.unreachable[0]["reason"] == "opening" and r.unreachable[0]["fits_robot"]
    assert r.to_dict()["unreachable"][0]["area_m2"] == pytest.approx(r.unreachable[0]["area_m2"])


def test_no_warning_where_the_robot_reaches_everything(benchmarks_dir):
    space = configuration_space(antpath.load_map(benchmarks_dir / "floorplans" / "aws_small_house" / "map.yaml"),
                                robot_radius_m=0.15)
    assert reach_warning(space, unreachable_report(space)) is None


def test_the_figure_shows_unreachable_floor_apart(tmp_path):
    from antpath.viz.coverage import save_cover_figure

    grid = two_rooms(door=6)
    r = cover(grid, (10, 10), robot_radius_m=0.2, order="nn2opt", yardstick=False)
    fig = save_cover_figure(grid, r, tmp_path / "f.png")
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert any(label.startswith("free, out of the robot's reach (") for label in labels)


# -- 10. progress and memory ------------------------------------------------------------------
def test_progress_hears_every_stage_in_order():
    heard = []
    cover(two_rooms(), (10, 10), order="nn2opt", yardstick=False, progress=heard.append)
    assert heard[0] == "space" and heard[1] == "rooms" and heard[-1] == "evaluation"
    assert set(heard) <= set(STAGES) and len(heard) > len(set(heard))  # stages recur, room by room


def test_progress_lines_in_a_log_every_few_seconds():
    from antpath.cli.stages import StageProgress

    log = io.StringIO()
    now = iter([0.0, 2.0, 5.5, 5.5, 9.0, 11.0, 11.0, 12.0])
    bar = StageProgress(STAGES, stream=log, clock=lambda: next(now), thread=False)
    for step in ("space", "tick", "rooms", "tick", "ordering", "tick", "tick"):
        bar.tick() if step == "tick" else bar(step)
    bar.close()
    lines = log.getvalue().splitlines()
    n = len(STAGES)
    assert lines == [f"antpath: cover: rooms (2 of {n} stages begun), 0:06 elapsed",
                     f"antpath: cover: ordering (3 of {n} stages begun), 0:11 elapsed",
                     "antpath: cover: done in 0:12"]


def test_memory_guard_refuses_before_any_work_and_states_the_limit(monkeypatch):
    import antpath.memory as memory

    monkeypatch.setattr(memory, "memory_budget", lambda: 1e5)
    started = []
    with pytest.raises(MapTooLarge, match=rf"needs about .* GiB \({checks.BYTES_PER_CELL} bytes per cell\) but may use"):
        cover(two_rooms(), (10, 10), order="nn2opt", progress=started.append)
    assert started == []
    assert checks.cover_memory(4_000_000) == 4_000_000 * checks.BYTES_PER_CELL


# -- 11. compiling, and the yardstick's budget ---------------------------------------------------
def test_the_compile_notice_comes_before_the_work(capsys, house, monkeypatch):
    import antpath.coverage.compiled as compiled

    monkeypatch.setattr(compiled, "cold_kernels", lambda: ["antpath.coverage.transit.bucket_dijkstra"])
    code, _, err = run(capsys, "cover", house, "--order", "nn2opt", "--no-yardstick", "--start", "10,10")
    assert code == 0 and err.splitlines()[0] == (f"antpath: compiling 1 kernel (first run only, ~{compiled.COLD_COMPILE_S} "
                                                  "s; later runs load them from the cache)")


def test_an_empty_numba_cache_is_seen_as_cold(tmp_path):
    code = "from antpath.coverage.compiled import cold_kernels; print(len(cold_kernels()))"
    env = {**__import__("os").environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert int(out.stdout) >= 5


def test_a_spent_yardstick_budget_says_so():
    with pytest.warns(AntpathWarning, match="budget of 1e-06 s ran out"):
        r = cover(two_rooms(), (10, 10), order="nn2opt", yardstick_budget_s=1e-6)
    assert r.counts["yardstick_over_budget"] >= 1 and r.parameters["yardstick_budget_s"] == 1e-6
    assert r.yardstick_cost is not None and "yardstick" in r.stage_seconds


def test_the_table_has_the_yardstick_seconds_apart(capsys, house):
    code, out, _ = run(capsys, "cover", house, "--order", "nn2opt", "--no-progress", "--start", "10,10")
    header = [line for line in out.splitlines() if line.startswith("order ")][0]
    assert code == 0 and header.split()[-2:] == ["ystick", "s"] and "of free %" in header


# -- 12. poses a robot can take --------------------------------------------------------------
def _staircase_result():
    """A hand-made plan: a staircase transit (a line at slope 2/5 on the 8-connected grid), a
    lane, a U-turn, a lane back and a staircase home, as an unsmoothed planner draws them."""
    from antpath.coverage.result import CoverResult, Segment

    stairs = [(0, 0), (0, 1), (1, 2), (1, 3), (1, 4), (2, 5), (2, 6), (3, 7), (3, 8), (3, 9), (4, 10)]
    lane = [(4, c) for c in range(11, 30)]
    turn = [(5, 29), (6, 29)]
    back = [(6, c) for c in range(28, 9, -1)]
    home = [(5, 9), (5, 8), (4, 7), (4, 6), (3, 5), (2, 4), (2, 3), (1, 2), (1, 1), (0, 0)]
    path = np.array(stairs + lane + turn + back + home)
    a, b, c = len(stairs) - 1, len(stairs) + len(lane) - 1, len(stairs) + len(lane) + len(turn)
    segments = [Segment("transit", 0, a), Segment("lane", a, b), Segment("transit", b, c),
                Segment("lane", c, c + len(back) - 1), Segment("transit", c + len(back) - 1, len(path) - 1)]
    r = CoverResult(path=path, segments=segments, coverage=1.0, coverage_free=1.0, overlap=1.0, length_m=1.0,
                    resolution=0.05, free=np.ones((8, 32), bool))
    return r, path


def _distance_to_polyline(points: np.ndarray, line: np.ndarray) -> np.ndarray:
    a, b = line[:-1], line[1:]
    ab = b - a
    length2 = np.maximum((ab**2).sum(1), 1e-12)
    t = np.clip(((points[:, None, :] - a[None]) * ab[None]).sum(2) / length2[None], 0, 1)
    nearest = a[None] + t[..., None] * ab[None]
    return np.sqrt(((points[:, None, :] - nearest) ** 2).sum(2)).min(1)


@pytest.mark.parametrize("tolerance", [0.0, 0.5, 1.5])
def test_thinning_keeps_segment_ends_and_stays_within_the_tolerance(tolerance):
    r, path = _staircase_result()
    ends = sorted({i for s in r.segments for i in (s.start, s.end)})
    keep = thin_indices(path, ends, tolerance)
    assert set(ends) <= set(keep.tolist()) and keep[0] == 0 and keep[-1] == len(path) - 1
    assert len(keep) < len(path) / 2
    if tolerance >= 1:  # this staircase strays at most 0.56 cells from its chord: its inner points go
        assert not set(range(1, 10)) & set(keep.tolist())
    far = _distance_to_polyline(path.astype(float), path[keep].astype(float))
    assert far.max() <= tolerance + 1e-9


def test_every_turn_over_the_tolerance_is_kept():
    path = np.array([[0, 0], [0, 5], [3, 5], [3, 0], [3, 0], [0, 0]])
    assert thin_indices(path, tolerance=0.5).tolist() == [0, 1, 2, 3, 5]


def test_each_pose_has_its_kind_in_every_format(tmp_path):
    r, path = _staircase_result()
    kinds = pose_kinds(r)
    assert len(kinds) == len(path) and set(kinds) <= {"lane", "transit", "edge"}
    for s in r.segments:
        if s.kind == "lane":
            assert kinds[s.start] == kinds[s.end] == "lane"
    save_poses(r, tmp_path / "p.csv", thin=True, labels=True)
    rows = list(csv.DictReader((tmp_path / "p.csv").open()))
    assert [row["kind"] for row in rows] == [kinds[i] for i in selected(r, thin=True)]
    save_poses(r, tmp_path / "p.yaml", thin=True)
    text = (tmp_path / "p.yaml").read_text()
    message = yaml.safe_load(text)
    pose_lines = [line for line in text.splitlines() if line.startswith("- {header")]
    assert len(pose_lines) == len(message["poses"]) == len(rows)
    assert [line.rsplit("# ", 1)[1] for line in pose_lines] == [row["kind"] for row in rows]
    first = message["poses"][0]["pose"]["position"]
    assert (first["x"], first["y"]) == pytest.approx((float(rows[0]["x"]), float(rows[0]["y"])))
    assert isinstance(first["x"], float) and message["header"]["frame_id"] == "map"


def test_thinned_poses_of_a_real_plan_are_few(benchmarks_dir, tmp_path):
    grid = antpath.load_map(benchmarks_dir / "floorplans" / "aws_small_house" / "map.yaml")
    r = cover(grid, robot_radius_m=0.15, order="nn2opt", yardstick=False)
    full = save_poses(r, tmp_path / "full.yaml")
    thin = save_poses(r, tmp_path / "thin.yaml", thin=True)
    assert thin < full and len(selected(r, thin=True)) == thin
    kept = set(selected(r, thin=True).tolist())
    assert all(s.start in kept and s.end in kept for s in r.segments)


def test_a_large_map_states_its_memory_and_the_limit_before_the_work():
    from types import SimpleNamespace

    from antpath.cli.cover import announce

    log = io.StringIO()
    announce(SimpleNamespace(n_cells=4_000_000), True, stream=log)
    first = log.getvalue().splitlines()[0]
    assert first.startswith("antpath: cover: 4,000,000 cells: about 1.8 GiB of memory (480 bytes per cell)")
    assert "within the limit of 80 % of the machine's" in first
    quiet = io.StringIO()
    announce(SimpleNamespace(n_cells=4_000_000), False, stream=quiet)
    assert quiet.getvalue() == ""
