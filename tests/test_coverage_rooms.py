"""Rooms: watershed segmentation through doors, none, labels (array and image), bad shapes."""

from __future__ import annotations

import numpy as np
import pytest

from antpath.coverage.rooms import segment_rooms
from antpath.coverage.space import configuration_space
from antpath.errors import InvalidParameter, RoomLabelsMismatch
from antpath.grid import GridMap


def two_rooms(door: int = 10):
    """Two 2 m x 2 m rooms (0.05 m cells) joined by a door ``door`` cells wide."""
    blocked = np.zeros((40, 81), bool)
    blocked[:, 40] = True
    blocked[20 - door // 2:20 + door // 2, 40] = False
    return configuration_space(GridMap(blocked, resolution=0.05), (20, 10), robot_radius_m=0.15)


def test_auto_splits_at_the_door():
    space = two_rooms()
    labels = segment_rooms(space, "auto")
    assert labels.max() == 2
    assert labels[20, 10] != labels[20, 70]
    assert ((labels > 0) == space.reachable).all()
    for k in (1, 2):  # each room is one piece
        from scipy import ndimage

        assert ndimage.label(labels == k)[1] == 1


def test_auto_keeps_a_wide_opening_open():
    # a 2.5 m opening is no door: one room
    assert segment_rooms(two_rooms(door=50), "auto").max() == 1


def test_none_is_one_room():
    space = two_rooms()
    assert segment_rooms(space, "none").max() == 1


def test_labels_array_and_unlabelled_cells():
    space = two_rooms()
    labels = np.zeros(space.shape, np.int64)
    labels[:, :30] = 1
    labels[:, 50:] = 2  # the door region is unlabelled: it takes the nearest label
    rooms = segment_rooms(space, labels)
    assert rooms.max() == 2 and ((rooms > 0) == space.reachable).all()


def test_labels_image_by_colour(tmp_path):
    from PIL import Image

    space = two_rooms()
    pixels = np.zeros(space.shape + (3,), np.uint8)
    pixels[:, :41] = (255, 0, 0)
    pixels[:, 41:] = (0, 0, 255)
    Image.fromarray(pixels).save(tmp_path / "rooms.png")
    rooms = segment_rooms(space, str(tmp_path / "rooms.png"))
    assert rooms.max() == 2 and rooms[20, 10] != rooms[20, 70]


def test_small_rooms_are_merged():
    space = two_rooms()
    labels = np.ones(space.shape, np.int64)
    labels[18:22, 60:64] = 2  # a 16-cell "room" (0.04 m^2) inside room 1
    assert segment_rooms(space, labels).max() == 1


def test_labels_of_another_shape():
    with pytest.raises(RoomLabelsMismatch, match="but the map is 40x81"):
        segment_rooms(two_rooms(), np.ones((40, 80), np.int64))


def test_bad_rooms_value():
    with pytest.raises(InvalidParameter):
        segment_rooms(two_rooms(), 3.5)


def test_large_rooms_are_cleaned_zone_by_zone():
    space = configuration_space(GridMap(np.zeros((200, 400), bool), resolution=0.05), robot_radius_m=0.15)
    whole = segment_rooms(space, "none", max_room_m2=None)
    zones = segment_rooms(space, "none", max_room_m2=60.0)  # a 20 x 10 m hall, 24,000-cell zones
    assert whole.max() == 1 and 4 <= zones.max() <= 9
    assert ((zones > 0) == space.reachable).all()
    assert np.bincount(zones.ravel())[1:].max() <= 2 * 24_000
