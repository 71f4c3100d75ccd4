"""Map formats: round trips, the forgiving text parser, ROS semantics, and one-line errors."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from PIL import Image

from antpath.errors import AntpathError, InvalidMap, InvalidParameter, MapNotFound, UnknownFormat
from antpath.grid import GridMap
from antpath.io import bundled_names, load_map, save_map
from antpath.io.text import parse_text

WRITABLE = ["map.txt", "map.dat", "map", "map.csv", "map.npy", "map.png", "map.pgm", "map.bmp",
            "map.map", "map.yaml", "map.yml"]

ROOM = np.array(
    [
        [0, 0, 0, 1, 0],
        [0, 1, 0, 1, 0],
        [0, 1, 0, 0, 0],
        [1, 1, 1, 1, 0],
    ],
    dtype=bool,
)


def write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


def write_gray(path: Path, pixels) -> Path:
    Image.fromarray(np.asarray(pixels, dtype=np.uint8)).save(path)
    return path


def write_ros(folder: Path, pixels, **keys) -> Path:
    """A ROS map YAML ``map.yaml`` and its ``map.pgm`` in ``folder``."""
    write_gray(folder / "map.pgm", pixels)
    info = {"image": "map.pgm", "resolution": 0.05, "origin": [0.0, 0.0, 0.0],
            "negate": 0, "occupied_thresh": 0.65, "free_thresh": 0.196}
    info.update(keys)
    info = {k: v for k, v in info.items() if v is not None}
    return write(folder / "map.yaml", yaml.safe_dump(info))


def one_line(exc: pytest.ExceptionInfo) -> str:
    message = str(exc.value)
    assert "\n" not in message, message
    return message


# -- round trips ---------------------------------------------------------------------
@pytest.mark.parametrize("filename", WRITABLE)
def test_round_trip_keeps_blocked_cells(tmp_path, filename):
    path = tmp_path / filename
    save_map(GridMap(ROOM), path)
    loaded = load_map(path)
    np.testing.assert_array_equal(loaded.blocked, ROOM)
    assert loaded.name == filename


@pytest.mark.parametrize("filename", ["map.yaml", "map.yml"])
def test_ros_round_trip_keeps_resolution_and_origin(tmp_path, filename):
    grid = GridMap(ROOM, resolution=0.05, origin=(-1.5, 2.25))
    save_map(grid, tmp_path / filename)
    assert (tmp_path / "map.pgm").is_file()
    loaded = load_map(tmp_path / filename)
    assert loaded.resolution == 0.05
    assert loaded.origin == (-1.5, 2.25)
    np.testing.assert_array_equal(loaded.blocked, ROOM)


def test_save_accepts_a_plain_array(tmp_path):
    save_map(ROOM.astype(int), tmp_path / "a.txt")
    assert (tmp_path / "a.txt").read_text().splitlines()[0] == "0 0 0 1 0"


def test_bundled_map_round_trips_through_every_format(tmp_path):
    grid = load_map("demo30")
    for filename in WRITABLE:
        save_map(grid, tmp_path / filename)
        np.testing.assert_array_equal(load_map(tmp_path / filename).blocked, grid.blocked, err_msg=filename)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(arrays(np.bool_, st.tuples(st.integers(1, 12), st.integers(1, 12))))
def test_random_grids_round_trip_through_every_writable_format(blocked):
    with tempfile.TemporaryDirectory() as folder:
        for filename in WRITABLE:
            path = Path(folder) / filename
            save_map(GridMap(blocked), path)
            np.testing.assert_array_equal(load_map(path).blocked, blocked, err_msg=filename)


def test_images_are_black_obstacles_on_white_with_row_zero_on_top(tmp_path):
    save_map(GridMap(ROOM), tmp_path / "m.png")
    pixels = np.asarray(Image.open(tmp_path / "m.png").convert("L"))
    assert pixels[0, 3] == 0 and pixels[0, 0] == 255 and pixels[3, 0] == 0


# -- the text parser -----------------------------------------------------------------
@pytest.mark.parametrize(
    "text",
    [
        "0 0 1\n1 0 0\n",
        "0,0,1\n1,0,0\n",
        "0, 0, 1\n1, 0, 0\n",
        "0;0;1\n1;0;0\n",
        "0\t0\t1\n1\t0\t0\n",
        "[0 0 1;\n1 0 0]\n",
        "G=[0 0 1;\n 1 0 0];\n",
        "G = [0 0 1; 1 0 0];\n",
        "map = [\n0 0 1\n1 0 0\n];\n",
        "0 0 1;\n1 0 0;\n",
        "# a comment\n\n0 0 1\n\n% matlab comment\n1 0 0\n\n",
        "0 0 1  # trailing comment\n1 0 0\n",
        "\ufeff0 0 1\r\n1 0 0\r\n",
        "0.0 0.0 1.0\n1.0 0 0\n",
    ],
)
def test_text_variants_parse_to_the_same_grid(text):
    assert parse_text(text).astype(int).tolist() == [[0, 0, 1], [1, 0, 0]]


def test_csv_file_with_comments(tmp_path):
    grid = load_map(write(tmp_path / "m.csv", "# exported\n0,1\n1,0\n"))
    assert grid.blocked.astype(int).tolist() == [[0, 1], [1, 0]]


def test_bool_npy_and_int_npy(tmp_path):
    np.save(tmp_path / "b.npy", ROOM)
    np.save(tmp_path / "i.npy", ROOM.astype(np.int64))
    np.save(tmp_path / "f.npy", ROOM.astype(np.float32))
    for name in ("b.npy", "i.npy", "f.npy"):
        np.testing.assert_array_equal(load_map(tmp_path / name).blocked, ROOM)


def test_bundled_name_and_file_name(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    for name in bundled_names():
        assert load_map(name).name == name
        assert load_map(f"{name}.txt").name == name
        assert load_map(Path(name)).name == name
    # a folder in front means a file path, not a bundled name
    with pytest.raises(MapNotFound):
        load_map(tmp_path / "demo20")


def test_a_real_file_wins_over_a_bundled_name(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    write(tmp_path / "demo20", "1 0\n0 0\n")
    assert load_map("demo20").shape == (2, 2)


# -- images --------------------------------------------------------------------------
def test_image_threshold_default_and_fraction(tmp_path):
    path = write_gray(tmp_path / "g.png", [[0, 127, 128, 200, 255]])
    assert load_map(path).blocked.tolist() == [[True, True, False, False, False]]
    assert load_map(path, threshold=0.9).blocked.tolist() == [[True, True, True, True, False]]
    assert load_map(path, threshold=0.0).blocked.tolist() == [[False] * 5]


@pytest.mark.parametrize("mode", ["1", "P", "LA", "RGBA"])
def test_bilevel_palette_and_alpha_images(tmp_path, mode):
    Image.fromarray(np.array([[0, 255, 0]], dtype=np.uint8)).convert(mode).save(tmp_path / "m.png")
    assert load_map(tmp_path / "m.png").blocked.tolist() == [[True, False, True]]


def test_ascii_pgm(tmp_path):
    path = write(tmp_path / "a.pgm", "P2\n# written by hand\n3 1\n255\n0 128 255\n")
    assert load_map(path).blocked.tolist() == [[True, False, False]]


def test_colour_image_is_read_as_grayscale(tmp_path):
    rgb = np.zeros((2, 2, 3), dtype=np.uint8)
    rgb[0, 0] = (255, 255, 255)
    rgb[1, 1] = (250, 240, 230)
    Image.fromarray(rgb).save(tmp_path / "c.png")
    assert load_map(tmp_path / "c.png").blocked.tolist() == [[False, True], [True, False]]


@pytest.mark.parametrize("threshold", [-0.1, 1.5, float("nan"), "dark"])
def test_image_threshold_out_of_range(tmp_path, threshold):
    path = write_gray(tmp_path / "g.png", [[0, 255]])
    with pytest.raises(InvalidParameter, match="threshold"):
        load_map(path, threshold=threshold)


# -- ROS map_server ------------------------------------------------------------------
# pixel values and their occupancy p = (255 - v) / 255: 0 -> 1.0, 100 -> 0.61, 254 -> 0.004
ROS_PIXELS = [[0, 100, 254]]


def test_ros_trinary_unknown_blocked_by_default(tmp_path):
    path = write_ros(tmp_path, ROS_PIXELS)
    assert load_map(path).blocked.tolist() == [[True, True, False]]
    assert load_map(path, unknown_as_free=True).blocked.tolist() == [[True, False, False]]


def test_ros_negate_flips_the_image(tmp_path):
    path = write_ros(tmp_path, ROS_PIXELS, negate=1)
    # negated: p = v / 255 -> 0.0, 0.39 (unknown), 0.996
    assert load_map(path).blocked.tolist() == [[False, True, True]]
    assert load_map(path, unknown_as_free=True).blocked.tolist() == [[False, False, True]]


def test_ros_thresholds_move_the_bands(tmp_path):
    path = write_ros(tmp_path, ROS_PIXELS, occupied_thresh=0.5, free_thresh=0.1)
    assert load_map(path, unknown_as_free=True).blocked.tolist() == [[True, True, False]]


def test_ros_resolution_and_origin(tmp_path):
    path = write_ros(tmp_path, ROS_PIXELS, resolution=0.025, origin=[-10.0, 5.5, 1.57])
    grid = load_map(path)
    assert grid.resolution == 0.025
    assert grid.origin == (-10.0, 5.5)
    assert grid.name == "map.yaml"


def test_ros_optional_keys_take_map_saver_defaults(tmp_path):
    write_gray(tmp_path / "map.pgm", ROS_PIXELS)
    path = write(tmp_path / "map.yaml", "image: map.pgm\nresolution: 0.1\n")
    grid = load_map(path)
    assert grid.origin == (0.0, 0.0)
    assert grid.blocked.tolist() == [[True, True, False]]


def test_ros_raw_mode_reads_percent_occupancy(tmp_path):
    # raw: 0 free, 50 unknown (between 19.6 % and 65 %), 100 occupied, 255 (-1) unknown
    path = write_ros(tmp_path, [[0, 50, 100, 255]], mode="raw")
    assert load_map(path).blocked.tolist() == [[False, True, True, True]]
    assert load_map(path, unknown_as_free=True).blocked.tolist() == [[False, False, True, False]]


def test_ros_scale_mode_binarises_like_trinary(tmp_path):
    path = write_ros(tmp_path, ROS_PIXELS, mode="scale")
    assert load_map(path).blocked.tolist() == [[True, True, False]]


def test_ros_image_is_relative_to_the_yaml_not_the_cwd(tmp_path, monkeypatch):
    folder = tmp_path / "maps" / "floor1"
    folder.mkdir(parents=True)
    path = write_ros(folder, ROS_PIXELS)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    # a decoy with the same name in the cwd must not be picked up
    write_gray(elsewhere / "map.pgm", [[255, 255, 255]])
    monkeypatch.chdir(elsewhere)
    assert load_map(os.path.relpath(path)).blocked.tolist() == [[True, True, False]]


def test_ros_image_in_a_subfolder_and_absolute(tmp_path):
    (tmp_path / "img").mkdir()
    write_gray(tmp_path / "img" / "floor.png", ROS_PIXELS)
    rel = write(tmp_path / "rel.yaml", "image: img/floor.png\nresolution: 0.05\n")
    absolute = write(tmp_path / "abs.yaml", f"image: {tmp_path / 'img' / 'floor.png'}\nresolution: 0.05\n")
    assert load_map(rel).blocked.tolist() == load_map(absolute).blocked.tolist() == [[True, True, False]]


# -- errors --------------------------------------------------------------------------
def test_missing_file_lists_bundled_maps(tmp_path):
    with pytest.raises(MapNotFound) as exc:
        load_map(tmp_path / "nowhere.txt")
    message = one_line(exc)
    assert "nowhere.txt" in message and "demo20" in message and "demo30" in message


def test_missing_file_is_also_a_file_not_found_error(tmp_path):
    with pytest.raises(FileNotFoundError):
        load_map("no-such-map")


def test_unknown_extension_lists_known_formats(tmp_path):
    path = write(tmp_path / "map.xyz", "0 1\n")
    with pytest.raises(UnknownFormat) as exc:
        load_map(path)
    message = one_line(exc)
    assert "map.xyz" in message and ".xyz" in message
    for ext in (".txt", ".csv", ".npy", ".png", ".map", ".yaml"):
        assert ext in message


def test_save_unknown_or_lossy_extension(tmp_path):
    with pytest.raises(UnknownFormat, match=r"\.xyz"):
        save_map(GridMap(ROOM), tmp_path / "m.xyz")
    with pytest.raises(UnknownFormat, match=r"\.jpg"):
        save_map(GridMap(ROOM), tmp_path / "m.jpg")


def test_save_into_a_missing_folder_is_a_typed_error(tmp_path):
    with pytest.raises(AntpathError, match="cannot write"):
        save_map(GridMap(ROOM), tmp_path / "missing" / "m.txt")


@pytest.mark.parametrize("filename", ["e.txt", "e.csv", "e.map", "e.yaml"])
def test_empty_file(tmp_path, filename):
    path = write(tmp_path / filename, "")
    with pytest.raises(InvalidMap) as exc:
        load_map(path)
    assert filename in one_line(exc) and "empty" in str(exc.value)


def test_only_comments_is_empty(tmp_path):
    with pytest.raises(InvalidMap, match="empty"):
        load_map(write(tmp_path / "c.txt", "# nothing here\n% nor here\n\n"))


def test_ragged_rows_name_both_rows_and_the_line(tmp_path):
    rows = ["0 " * 20] * 2 + ["0 " * 19]
    path = write(tmp_path / "r.txt", "# header\n" + "\n".join(r.strip() for r in rows) + "\n")
    with pytest.raises(InvalidMap) as exc:
        load_map(path)
    message = one_line(exc)
    assert "row 3 has 19 values, row 1 has 20" in message
    assert "line 4" in message and "r.txt" in message


@pytest.mark.parametrize("value", ["2", "-1", "x", "0.5", "True"])
def test_values_other_than_zero_or_one(tmp_path, value):
    path = write(tmp_path / "v.txt", f"0 0\n0 {value}\n")
    with pytest.raises(InvalidMap) as exc:
        load_map(path)
    message = one_line(exc)
    assert repr(value) in message and "line 2" in message and "0 or 1" in message


def test_nan_in_text_and_npy(tmp_path):
    with pytest.raises(InvalidMap, match="line 1.*NaN"):
        load_map(write(tmp_path / "n.txt", "0 nan\n0 0\n"))
    np.save(tmp_path / "n.npy", np.array([[0.0, np.nan]]))
    with pytest.raises(InvalidMap, match="NaN"):
        load_map(tmp_path / "n.npy")


@pytest.mark.parametrize(
    "array, words",
    [
        (np.zeros((2, 2, 2)), "3-D"),
        (np.zeros(4), "1-D"),
        (np.array([[0, 3]]), "not 0 or 1"),
        (np.array([["a", "b"]]), "type"),
        (np.zeros((0, 3)), "empty"),
    ],
)
def test_bad_npy_arrays(tmp_path, array, words):
    np.save(tmp_path / "a.npy", array)
    with pytest.raises(InvalidMap, match=words) as exc:
        load_map(tmp_path / "a.npy")
    assert "a.npy" in one_line(exc)


def test_npy_garbage_and_pickles_are_refused(tmp_path):
    (tmp_path / "g.npy").write_bytes(b"not an array at all")
    with pytest.raises(InvalidMap, match="g.npy"):
        load_map(tmp_path / "g.npy")
    np.save(tmp_path / "p.npy", np.array([[{"a": 1}]], dtype=object), allow_pickle=True)
    with pytest.raises(InvalidMap, match="p.npy"):
        load_map(tmp_path / "p.npy")


def test_binary_garbage_in_a_text_file(tmp_path):
    (tmp_path / "b.txt").write_bytes(b"\x89PNG\r\n\x1a\n\xff\xfe\x00binary")
    with pytest.raises(InvalidMap) as exc:
        load_map(tmp_path / "b.txt")
    assert "b.txt" in one_line(exc) and "binary" in str(exc.value)


def test_nul_bytes_in_a_text_file(tmp_path):
    (tmp_path / "z.txt").write_bytes(b"0 0\x00\n0 0\n")
    with pytest.raises(InvalidMap, match="NUL"):
        load_map(tmp_path / "z.txt")


@pytest.mark.parametrize("filename", ["folder", "folder.txt", "folder.png", "folder.yaml"])
def test_directory_instead_of_file(tmp_path, filename):
    (tmp_path / filename).mkdir()
    with pytest.raises(InvalidMap) as exc:
        load_map(tmp_path / filename)
    assert "directory" in one_line(exc)


@pytest.mark.skipif(hasattr(os, "geteuid") and os.geteuid() == 0, reason="root can read any file")
def test_unreadable_file(tmp_path):
    path = write(tmp_path / "locked.txt", "0 0\n")
    path.chmod(0)
    try:
        with pytest.raises(InvalidMap, match="permission denied"):
            load_map(path)
    finally:
        path.chmod(0o644)


def test_unreadable_file_via_os_error(tmp_path, monkeypatch):
    # the same path for root, who can read mode-000 files: make the read itself fail
    path = write(tmp_path / "locked.txt", "0 0\n")

    def deny(self):
        raise PermissionError(13, "Permission denied", str(self))

    monkeypatch.setattr(Path, "read_bytes", deny)
    with pytest.raises(InvalidMap) as exc:
        load_map(path)
    assert "locked.txt" in one_line(exc) and "permission denied" in str(exc.value)


@pytest.mark.parametrize("filename", ["bad.png", "bad.pgm", "bad.bmp", "bad.jpg"])
def test_image_it_cannot_read(tmp_path, filename):
    (tmp_path / filename).write_bytes(b"this is not an image")
    with pytest.raises(InvalidMap) as exc:
        load_map(tmp_path / filename)
    assert filename in one_line(exc) and "cannot read image" in str(exc.value)


def test_truncated_png(tmp_path):
    write_gray(tmp_path / "t.png", np.zeros((50, 50)))
    data = (tmp_path / "t.png").read_bytes()
    (tmp_path / "t.png").write_bytes(data[: len(data) // 2])
    with pytest.raises(InvalidMap, match="t.png"):
        load_map(tmp_path / "t.png")


@pytest.mark.parametrize(
    "text, words",
    [
        ("image: [unclosed\nresolution: 0.05\n", "line"),
        ("just a string\n", "mapping"),
        ("resolution: 0.05\n", "'image'"),
        ("image: map.pgm\n", "'resolution'"),
        ("image: map.pgm\nresolution: fine\n", "'resolution' must be a number"),
        ("image: map.pgm\nresolution: -1\n", "positive"),
        ("image: map.pgm\nresolution: 0.05\norigin: [1]\n", "origin"),
        ("image: map.pgm\nresolution: 0.05\nnegate: 2\n", "negate"),
        ("image: map.pgm\nresolution: 0.05\nmode: fancy\n", "mode"),
        ("image: map.pgm\nresolution: 0.05\nfree_thresh: 0.7\noccupied_thresh: 0.65\n", "0 <= free_thresh < occupied_thresh <= 1"),
        ("image: map.pgm\nresolution: 0.05\noccupied_thresh: 1.5\n", "0 <= free_thresh < occupied_thresh <= 1"),
        ("image: map.pgm\nresolution: 0.05\nfree_thresh: -0.1\n", "0 <= free_thresh < occupied_thresh <= 1"),
        ("image: gone.pgm\nresolution: 0.05\n", "gone.pgm.*not found"),
        ("image: 12\nresolution: 0.05\n", "'image' must be a file name"),
    ],
)
def test_bad_ros_yaml(tmp_path, text, words):
    write_gray(tmp_path / "map.pgm", ROS_PIXELS)
    path = write(tmp_path / "floor.yaml", text)
    with pytest.raises(InvalidMap, match=words) as exc:
        load_map(path)
    assert "floor.yaml" in one_line(exc)


def test_ros_yaml_naming_an_unreadable_image(tmp_path):
    (tmp_path / "map.pgm").write_bytes(b"P5 garbage")
    path = write(tmp_path / "floor.yaml", "image: map.pgm\nresolution: 0.05\n")
    with pytest.raises(InvalidMap, match="map.pgm"):
        load_map(path)


@pytest.mark.parametrize(
    "text, words",
    [
        ("height 2\nwidth 2\nmap\n..\n..\n", "line 1"),
        ("type octile\nheight two\nwidth 2\nmap\n..\n..\n", "line 2"),
        ("type octile\nheight 2\nwidth 2\n..\n..\n", "line 4.*'map'"),
        ("type octile\nheight 2\n", "line 3"),
        ("type octile\nheight 2\nwidth 3\nmap\n...\n..\n", "line 6.*row 2 has 2 characters"),
        ("type octile\nheight 3\nwidth 2\nmap\n..\n..\n", "2 map rows.*height 3"),
        ("type octile\nheight 1\nwidth 2\nmap\n..\n..\n", "more than the 1 rows"),
    ],
)
def test_bad_movingai_map(tmp_path, text, words):
    path = write(tmp_path / "bad.map", text)
    with pytest.raises(InvalidMap, match=words) as exc:
        load_map(path)
    assert "bad.map" in one_line(exc)


def test_movingai_terrain_characters(tmp_path):
    path = write(tmp_path / "t.map", "type octile\nwidth 7\nheight 1\nmap\n.GS@OTW\n")
    assert load_map(path).blocked.astype(int).tolist() == [[0, 0, 0, 1, 1, 1, 1]]


@pytest.mark.parametrize(
    "setup",
    [
        lambda p: write(p / "x.txt", "0 1\n1 2\n"),
        lambda p: write(p / "x.csv", "0,1\n1\n"),
        lambda p: write(p / "x.yaml", "{{{\n"),
        lambda p: write(p / "x.yaml", "- a\n- b\n"),
        lambda p: write(p / "x.map", "type octile\nheight x\n"),
        lambda p: (p / "x.png").write_bytes(os.urandom(64)),
        lambda p: (p / "x.npy").write_bytes(b"\x93NUMPY" + os.urandom(64)),
        lambda p: (p / "x.txt").write_bytes(os.urandom(64) + b"\xff"),
    ],
)
def test_no_raw_python_exception_escapes(tmp_path, setup):
    setup(tmp_path)
    (path,) = list(tmp_path.iterdir())
    with pytest.raises(AntpathError) as exc:
        load_map(path)
    one_line(exc)
