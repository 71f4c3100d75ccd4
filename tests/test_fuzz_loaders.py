"""Fuzzed loaders: every hostile file gives a valid map or an AntpathError, nothing else.

The strategies (random bytes, and valid files put through bit flips, truncation, junk
lines, swapped header values and huge numbers) live in ``benchmarks/fuzz.py``, which runs
thousands of examples per loader; here each loader gets a few dozen. Below them, the
inputs the fuzzer found crashing the loaders, kept as plain regression cases, and the
huge declared sizes, which must be refused before anything is allocated.
"""

from __future__ import annotations

import importlib.util
import io
import os
import struct
import sys
import zlib
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import antpath.memory
from antpath.errors import AntpathError, InvalidMap, MapTooLarge
from antpath.io import load_map, read_scen

_FUZZ_PATH = Path(__file__).resolve().parents[1] / "benchmarks" / "fuzz.py"
_spec = importlib.util.spec_from_file_location("antpath_benchmarks_fuzz", _FUZZ_PATH)
fuzz = importlib.util.module_from_spec(_spec)
sys.modules[_spec.name] = fuzz
_spec.loader.exec_module(fuzz)


@pytest.fixture(scope="module")
def folders(tmp_path_factory):
    """One scratch folder per loader, reused across examples (files are overwritten)."""
    root = tmp_path_factory.mktemp("fuzz")
    made = {}
    for name in fuzz.LOADERS:
        (root / name).mkdir()
        made[name] = root / name
    return made


@pytest.mark.parametrize("loader", fuzz.LOADERS)
@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_fuzzed_input_loads_or_raises_an_antpath_error(folders, loader, data):
    blob = data.draw(fuzz.inputs(loader), label="file bytes")
    assert fuzz.outcome(loader, blob, folders[loader]) in ("ok", "error")


@pytest.mark.parametrize("loader", fuzz.LOADERS)
def test_every_seed_file_loads(folders, loader):
    # the unmutated seeds are valid: the fuzzer mutates real files, not noise
    for blob in fuzz.SEEDS[loader]:
        assert fuzz.outcome(loader, blob, folders[loader]) == "ok"


# -- inputs that crashed the loaders before they were fixed (found by benchmarks/fuzz.py) --
FOUND = {
    "map-superscript-height": ("map", "type octile\nheight \u00b2\nwidth 3\nmap\n...\n"),
    "map-5000-digit-width": ("map", "type octile\nheight 1\nwidth " + "9" * 5000 + "\nmap\n.\n"),
    "yaml-5000-digit-resolution": ("yaml", "image: map.pgm\nresolution: " + "9" * 5000 + "\n"),
    "yaml-400-digit-resolution": ("yaml", "image: map.pgm\nresolution: " + "9" * 400 + "\n"),
    "yaml-400-digit-origin": ("yaml", "image: map.pgm\nresolution: 1\norigin: [" + "9" * 400 + ", 0, 0]\n"),
    "yaml-bad-date": ("yaml", "image: map.pgm\nresolution: 1\nstamp: 2001-13-45\n"),
    "yaml-deep-nesting": ("yaml", "a: " + "[" * 5000),
    "yaml-image-name-too-long": ("yaml", "image: " + "a" * 5000 + "\nresolution: 1\n"),
    "scen-negative-goal": ("scen", "0 map.map 7 6 0 1 0 -1 1.41421\n"),
    "scen-start-beyond-width": ("scen", "0\tmap.map\t7\t6\t7\t0\t1\t1\t1.0\n"),
    "scen-negative-width": ("scen", "0 map.map -1 6 0 0 1 1 1.41421\n"),
    "scen-nan-optimum": ("scen", "0 map.map 7 6 0 0 1 1 nan\n"),
    "pgm-bomb-warning": ("pgm", b"P5\n99999999 1\n255\n\xff\x00\xff\xff\x00"),
}


@pytest.mark.parametrize("case", list(FOUND), ids=list(FOUND))
def test_inputs_the_fuzzer_found_are_clean_errors(folders, case):
    loader, content = FOUND[case]
    blob = content.encode() if isinstance(content, str) else content
    # outcome() also fails on any warning (pillow's bomb warning broke the one-line stderr)
    assert fuzz.outcome(loader, blob, folders[loader]) == "error"


def test_scen_map_name_too_long_is_a_clean_error(tmp_path):
    from antpath.io import scen_map_path

    scen = tmp_path / "s.scen"
    scen.write_text("0\t" + "a" * 5000 + ".map\t2\t2\t0\t0\t1\t1\t1.0\n")
    (scenario,) = read_scen(scen)
    with pytest.raises(AntpathError) as exc:
        scen_map_path(scen, scenario)
    assert len(str(exc.value)) < 600


def test_map_path_too_long_is_a_clean_error():
    with pytest.raises(AntpathError) as exc:
        load_map("x" * 5000 + ".txt")
    assert len(str(exc.value)) < 600 and "\n" not in str(exc.value)


# -- huge declared sizes: refused before allocation -----------------------------------------
def _npy_header(shape, descr="|b1") -> bytes:
    buffer = io.BytesIO()
    np.lib.format.write_array_header_1_0(buffer, {"descr": descr, "fortran_order": False, "shape": shape})
    return buffer.getvalue()


def _png_header(width: int, height: int) -> bytes:
    ihdr = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    chunk = b"IHDR" + ihdr
    end = struct.pack(">I", 0) + b"IEND" + struct.pack(">I", zlib.crc32(b"IEND"))
    return b"\x89PNG\r\n\x1a\n" + struct.pack(">I", len(ihdr)) + chunk + struct.pack(">I", zlib.crc32(chunk)) + end


def _bmp_header(width: int, height: int) -> bytes:
    info = struct.pack("<IiiHHIIiiII", 40, width, height, 1, 8, 0, 0, 2835, 2835, 0, 0)
    return b"BM" + struct.pack("<IHHI", 14 + len(info), 0, 0, 14 + len(info) + 1024) + info


HUGE = {
    # the example: a MovingAI header claiming 200000 x 200000 (4e10 cells)
    "map-200000x200000": ("h.map", b"type octile\nheight 200000\nwidth 200000\nmap\n..\n", MapTooLarge),
    "map-99999999-rows": ("h.map", b"type octile\nheight 99999999\nwidth 99\nmap\n..\n", MapTooLarge),
    "npy-100000x100000-float": ("h.npy", _npy_header((100000, 100000), "<f8") + b"\0" * 64, MapTooLarge),
    # fits the cell limit, but 16 bytes of data cannot back 1.6e9 cells: no allocation
    "npy-40000x40000-truncated": ("h.npy", _npy_header((40000, 40000)) + b"\0" * 16, InvalidMap),
    "pgm-99999x99999": ("h.pgm", b"P5\n99999 99999\n255\n\0\0\0", MapTooLarge),
    "png-100000x100000": ("h.png", _png_header(100000, 100000), MapTooLarge),
    "bmp-200000x200000": ("h.bmp", _bmp_header(200000, 200000), AntpathError),
}


@pytest.mark.parametrize("case", list(HUGE), ids=list(HUGE))
def test_huge_declared_sizes_are_refused_up_front(tmp_path, case):
    name, content, error = HUGE[case]
    (tmp_path / name).write_bytes(content)
    with pytest.raises(error) as exc:
        load_map(tmp_path / name)
    message = str(exc.value)
    assert "\n" not in message and name in message
    if error is MapTooLarge:  # the message names the declared size
        assert any(size in message for size in ("200000x200000", "99999999x99", "100000x100000", "pixels")), message


def test_size_refused_for_the_memory_this_machine_has(tmp_path, monkeypatch):
    # the cell limit is one guard; the other is memory: with 64 KiB of "physical memory"
    # a 400x400 map (160,000 cells) cannot be loaded, and the message says so
    (tmp_path / "m.map").write_text("type octile\nheight 400\nwidth 400\nmap\n" + ("." * 400 + "\n") * 400)
    np.save(tmp_path / "m.npy", np.zeros((400, 400), dtype=bool))
    (tmp_path / "m.txt").write_text(("0 " * 400 + "\n") * 400)
    from PIL import Image

    Image.fromarray(np.full((400, 400), 255, dtype=np.uint8)).save(tmp_path / "m.png")
    # a header alone is a few bytes: only its declared size can refuse it
    (tmp_path / "header.map").write_text("type octile\nheight 400\nwidth 400\nmap\n")
    names = ("m.map", "m.npy", "m.txt", "m.png", "header.map")
    assert load_map(tmp_path / "m.png").shape == (400, 400)
    monkeypatch.setattr(antpath.memory, "physical_memory", lambda: 2**16)
    for name in names:
        with pytest.raises(MapTooLarge) as exc:
            load_map(tmp_path / name)
        assert "GiB" in str(exc.value) and name in str(exc.value)
    for name in ("header.map", "m.png"):
        assert "400x400" in str(pytest.raises(MapTooLarge, load_map, tmp_path / name).value)


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="no /dev/zero")
def test_an_endless_device_is_refused_not_read_forever():
    with pytest.raises(MapTooLarge, match="not a regular file"):
        load_map("/dev/zero")


def test_only_the_documented_image_formats_are_decoded(tmp_path):
    # a GIF named .png: pillow would read it; antpath decodes PNG, PNM, BMP and JPEG only
    from PIL import Image

    Image.fromarray(np.zeros((2, 2), dtype=np.uint8)).save(tmp_path / "g.png", format="GIF")
    with pytest.raises(InvalidMap, match="g.png"):
        load_map(tmp_path / "g.png")
