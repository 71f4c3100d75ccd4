"""Per-room evaluation (antpath.coverage.per_room) against a hand-made labels image with known answers."""

from __future__ import annotations

import math

import numpy as np
import pytest
from PIL import Image

from antpath.coverage.per_room import (
    NO_ADMISSIBLE_CELL,
    evaluate_rooms,
    read_room_labels,
    room_areas,
    room_map,
    score_room,
    summarize_rooms,
)
from antpath.errors import InvalidParameter, RoomLabelsMismatch
from antpath.grid import GridMap

OPTIONS = dict(robot_radius=1, order="nn2opt", seed=0, yardstick=False)
RES = 0.1


def three_rooms():
    """A 14x40 map at 0.1 m: room 1 (12x20) and room 2 (12x12) joined by an open door, room 3 a 2-cell corridor.

    Walls are blocked; the door cells (free) carry no label. With a radius of 1 cell the
    robot fits rooms 1 and 2 (a clearance of up to 6 cells) but not the corridor (1 cell).
    """
    blocked = np.ones((14, 40), bool)
    labels = np.zeros((14, 40), np.int64)
    blocked[1:13, 1:21] = False
    labels[1:13, 1:21] = 1
    blocked[1:13, 22:34] = False
    labels[1:13, 22:34] = 2
    blocked[5:8, 21] = False  # the door: free, no room
    blocked[1:13, 36:38] = False
    labels[1:13, 36:38] = 3
    return GridMap(blocked, resolution=RES, name="three"), labels


def test_each_room_is_planned_alone_with_known_areas_and_scores():
    grid, labels = three_rooms()
    done = evaluate_rooms(grid, labels, min_room_m2=0.2, **OPTIONS)
    by_room = {r["room"]: r for r in done.rows}
    assert sorted(by_room) == [1, 2, 3]
    areas = {1: 12 * 20 * RES ** 2, 2: 12 * 12 * RES ** 2, 3: 12 * 2 * RES ** 2}
    for k, area in areas.items():
        assert by_room[k]["area_m2"] == pytest.approx(area)
    # rooms 1 and 2 alone: the room is the whole map, so its free cells are the room's, the door is a wall
    for k, cells in ((1, 240), (2, 144)):
        row = by_room[k]
        assert row["status"] == "ok"
        assert row["counts"]["free"] == cells
        assert row["coverage"] == 1.0
        assert labels[row["dock"]] == k  # the dock lies inside the room, in the full map's cells
    assert by_room[3]["status"] == NO_ADMISSIBLE_CELL
    assert by_room[3]["coverage"] == 0.0 and "length_m" not in by_room[3]
    # the mean over rooms counts every room once; the weighted figure weighs each by its floor
    assert done.mean["coverage"] == pytest.approx(2 / 3)
    assert done.weighted["coverage"] == pytest.approx((areas[1] + areas[2]) / sum(areas.values()))
    # length is defined only for the rooms that were planned
    assert done.mean["length_m"] == pytest.approx((by_room[1]["length_m"] + by_room[2]["length_m"]) / 2)


def test_a_room_alone_drives_less_than_the_whole_map_and_stays_in_its_room():
    grid, labels = three_rooms()
    part, corner = room_map(grid, labels, 2)
    assert corner == (0, 21)
    assert part.shape == (14, 14)
    assert int((~part.blocked).sum()) == 144
    assert part.blocked[6, 0]  # the door cell is outside room 2: blocked
    row = score_room(grid, labels, 1, **OPTIONS)
    assert row["counts"]["reachable"] < 240  # the centre keeps a cell from the walls


def test_labels_image_one_colour_per_room_black_is_none(tmp_path):
    grid, labels = three_rooms()
    palette = np.array([[0, 0, 0], [200, 30, 30], [30, 200, 30], [30, 30, 200]], np.uint8)
    Image.fromarray(palette[labels]).save(tmp_path / "rooms.png")
    read = read_room_labels(tmp_path / "rooms.png", grid)
    # colours are numbered in the order of their RGB values: blue (30,30,200) < green < red
    assert set(np.unique(read)) == {0, 1, 2, 3}
    assert (read == 0).sum() == (labels == 0).sum()
    mapping = {int(a): int(b) for a, b in zip(labels.ravel(), read.ravel())}
    assert mapping == {0: 0, 1: 3, 2: 2, 3: 1}
    done = evaluate_rooms(grid, tmp_path / "rooms.png", min_room_m2=0.2, **OPTIONS)
    assert done.mean["coverage"] == pytest.approx(2 / 3)


def test_labels_of_another_shape_are_refused(tmp_path):
    grid, _ = three_rooms()
    np.save(tmp_path / "small.npy", np.ones((5, 5), np.int64))
    with pytest.raises(RoomLabelsMismatch, match="are 5x5 but the map three is 14x40"):
        evaluate_rooms(grid, tmp_path / "small.npy", **OPTIONS)
    with pytest.raises(RoomLabelsMismatch, match="integer labels"):
        read_room_labels(np.zeros((14, 40), float), grid)


def test_small_labels_are_no_room_and_no_room_at_all_is_an_error():
    grid, labels = three_rooms()
    labels = labels.copy()
    labels[2, 2] = 9  # one cell of 0.01 m^2: a speck
    rooms, small = room_areas(grid, labels, 0.5)
    assert sorted(rooms) == [1, 2] and small == [3, 9]
    done = evaluate_rooms(grid, labels, min_room_m2=0.5, **OPTIONS)
    assert [r["room"] for r in done.rows] == [1, 2] and done.left_out == [3, 9]
    with pytest.raises(InvalidParameter, match="no room"):
        evaluate_rooms(grid, np.zeros(grid.shape, np.int64), **OPTIONS)


def test_summaries_skip_undefined_values():
    rows = [{"area_m2": 1.0, "coverage": 1.0, "length_m": 10.0}, {"area_m2": 3.0, "coverage": 0.5, "length_m": None},
            {"area_m2": 4.0, "coverage": 0.0, "length_m": ""}]
    mean, weighted = summarize_rooms(rows)
    assert mean["coverage"] == pytest.approx(0.5)
    assert weighted["coverage"] == pytest.approx((1.0 + 1.5) / 8)
    assert mean["length_m"] == weighted["length_m"] == 10.0
    assert math.isnan(mean["overlap"])
