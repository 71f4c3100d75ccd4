"""Poses in the map frame: exact arithmetic on a tiny map, the three file formats parsed back."""

from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest
import yaml

from antpath.coverage.result import CoverResult, Segment
from antpath.errors import InvalidParameter, OutputExists, UnsupportedOutput
from antpath.io.floorplan import generate_floorplan, save_floorplan
from antpath.io.poses import poses, save_poses, thin_collinear

# a 3 x 4 map, 0.5 m per cell, lower-left corner at (10, -2): row 2 is the bottom row
PATH = [[2, 0], [2, 1], [1, 1], [1, 1], [0, 2]]
EXPECTED = [  # x, y, yaw
    (10.25, -1.75, 0.0),  # east to (2, 1)
    (10.75, -1.75, math.pi / 2),  # north (row 2 -> 1 is up)
    (10.75, -1.25, math.pi / 2),  # a repeat next: keeps the heading
    (10.75, -1.25, math.pi / 4),  # north-east to (0, 2)
    (11.25, -0.75, math.pi / 4),  # the last keeps the previous
]


def _result(path=PATH, shape=(3, 4), resolution=0.5, origin=(10.0, -2.0)) -> CoverResult:
    path = np.array(path, dtype=np.int64)
    return CoverResult(path=path, segments=[Segment("lane", 0, len(path) - 1)], coverage=1.0,
                       coverage_free=1.0, overlap=1.0, length_m=1.0, resolution=resolution,
                       origin=origin, map_name="tiny", free=np.ones(shape, dtype=bool))


def test_pose_arithmetic_is_exact():
    got = poses(_result())
    assert len(got) == len(EXPECTED)
    for (x, y, yaw), (ex, ey, eyaw) in zip(got, EXPECTED):
        assert x == pytest.approx(ex, abs=1e-12)
        assert y == pytest.approx(ey, abs=1e-12)
        assert yaw == pytest.approx(eyaw, abs=1e-12)


def test_west_and_south_headings():
    got = poses(_result([[0, 3], [0, 2], [1, 2], [2, 2]]))
    assert [round(yaw, 12) for *_, yaw in got] == [round(math.pi, 12), round(-math.pi / 2, 12),
                                                   round(-math.pi / 2, 12), round(-math.pi / 2, 12)]


def test_height_comes_from_the_masks_or_the_argument():
    bare = CoverResult(path=np.array([[0, 0]]), segments=[], coverage=0.0, coverage_free=0.0,
                       overlap=0.0, length_m=0.0)
    with pytest.raises(InvalidParameter, match="height"):
        poses(bare)
    assert poses(bare, height=4) == [(0.5, 3.5, 0.0)]


def test_leading_repeat_takes_the_first_heading_and_a_still_path_yaw_zero():
    got = poses(_result([[1, 1], [1, 1], [1, 2]]))
    assert [yaw for *_, yaw in got] == [0.0, 0.0, 0.0]
    got = poses(_result([[1, 1], [1, 1], [0, 1]]))
    assert [yaw for *_, yaw in got] == pytest.approx([math.pi / 2] * 3)
    assert poses(_result([[1, 1]])) == [(10.75, -1.25, 0.0)]


def test_thinning_keeps_the_ends_and_the_turns():
    path = np.array([[0, 0], [0, 1], [0, 2], [1, 2], [2, 2], [2, 2], [2, 1], [2, 0], [1, 1]])
    assert thin_collinear(path).tolist() == [0, 2, 4, 7, 8]
    # a U-turn on the spot is a turn, not a straight run
    assert thin_collinear(np.array([[0, 0], [0, 1], [0, 0]])).tolist() == [0, 1, 2]
    thinned = poses(_result([[2, 0], [2, 1], [2, 2], [1, 2]]), thin=True)
    assert [(x, y) for x, y, _ in thinned] == [(10.25, -1.75), (11.25, -1.75), (11.25, -1.25)]
    assert thinned[0][2] == 0.0 and thinned[1][2] == pytest.approx(math.pi / 2)


def _check_message(message: dict) -> None:
    assert message["header"]["frame_id"] == "map"
    assert len(message["poses"]) == len(EXPECTED)
    for stamped, (x, y, yaw) in zip(message["poses"], EXPECTED):
        assert stamped["header"]["frame_id"] == "map"
        p, q = stamped["pose"]["position"], stamped["pose"]["orientation"]
        assert (p["x"], p["y"], p["z"]) == pytest.approx((x, y, 0.0), abs=1e-6)
        assert (q["x"], q["y"]) == (0.0, 0.0)
        assert (q["z"], q["w"]) == pytest.approx((math.sin(yaw / 2), math.cos(yaw / 2)), abs=1e-8)
        assert 2 * math.atan2(q["z"], q["w"]) == pytest.approx(yaw, abs=1e-8)


def test_yaml_is_a_nav_msgs_path(tmp_path):
    out = tmp_path / "plan.yaml"
    assert save_poses(_result(), out) == 5
    text = out.read_text()
    assert "&id" not in text  # no YAML anchors: ros2 topic pub and yaml-cpp read it plainly
    _check_message(yaml.safe_load(text))


def test_json_is_a_nav_msgs_path(tmp_path):
    out = tmp_path / "plan.json"
    save_poses(_result(), out)
    _check_message(json.loads(out.read_text()))


def test_csv_rows_are_x_y_yaw(tmp_path):
    out = tmp_path / "plan.csv"
    save_poses(_result(), out)
    rows = list(csv.reader(out.open()))
    assert rows[0] == ["x", "y", "yaw"]
    values = np.array([[float(v) for v in row] for row in rows[1:]])
    assert values == pytest.approx(np.array(EXPECTED), abs=1e-6)


def test_thin_flag_in_files(tmp_path):
    out = tmp_path / "plan.csv"
    save_poses(_result([[2, 0], [2, 1], [2, 2], [2, 3]]), out, thin=True)
    assert len(out.read_text().splitlines()) == 1 + 2


def test_never_overwrites_an_input(tmp_path):
    plan = generate_floorplan(0, width_m=6, height_m=5, rooms=(1, 2))
    save_floorplan(plan, tmp_path / "house.yaml")
    before = (tmp_path / "house.yaml").read_bytes()
    with pytest.raises(OutputExists):
        save_poses(_result(), tmp_path / "house.yaml")  # the map the plan was made on
    assert (tmp_path / "house.yaml").read_bytes() == before
    other = tmp_path / "notes.json"
    other.write_text('{"mine": 1}')
    with pytest.raises(OutputExists):
        save_poses(_result(), other)
    for name in ("plan.yaml", "plan.json", "plan.csv"):  # a rerun replaces its own output
        save_poses(_result(), tmp_path / name)
        save_poses(_result([[0, 0], [0, 1]]), tmp_path / name)
    assert len((tmp_path / "plan.csv").read_text().splitlines()) == 3
    save_poses(_result(), other, force=True)
    assert "poses" in json.loads(other.read_text())


def test_unsupported_extension(tmp_path):
    with pytest.raises(UnsupportedOutput, match=r"\.txt"):
        save_poses(_result(), tmp_path / "plan.txt")
    assert not (tmp_path / "plan.txt").exists()


def test_poses_land_on_the_path_cells_of_a_real_map():
    plan = generate_floorplan(3, width_m=8, height_m=6, rooms=(2, 3))
    grid = plan.grid
    free = np.argwhere(~grid.blocked)[::97]
    r = CoverResult(path=free, segments=[], coverage=0.0, coverage_free=0.0, overlap=0.0, length_m=0.0,
                    resolution=grid.resolution, origin=grid.origin, free=~grid.blocked)
    xy = np.array([(x, y) for x, y, _ in poses(r)])
    cols = np.rint((xy[:, 0] - grid.origin[0]) / grid.resolution - 0.5).astype(int)
    rows = grid.height - 1 - np.rint((xy[:, 1] - grid.origin[1]) / grid.resolution - 0.5).astype(int)
    assert (np.c_[rows, cols] == free).all()
