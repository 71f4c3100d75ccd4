"""Fuzz every map loader with random bytes and mutated valid files; count what happens.

Each loader (0/1 text ``.txt`` and ``.csv``, ``.npy``, images ``.png`` ``.pgm`` ``.bmp``,
ROS ``.yaml`` with its image, MovingAI ``.map`` and ``.scen``) is fed hypothesis-drawn
inputs: random bytes, and valid files put through one to three mutations (bit flips,
truncation, inserted junk lines such as ``height 99999999``, deleted or repeated lines,
swapped header values, numbers replaced by huge ones, overwritten or inserted bytes).
Every outcome must be a valid map (a non-empty 2-D bool ``GridMap``; for ``.scen`` a
list of in-range scenarios) or an :class:`antpath.errors.AntpathError`; anything else
(a raw ``ValueError``, ``KeyError``, pillow, YAML or numpy error, ``MemoryError``) is a
crash. The script prints, per loader: examples run, loaded ok, clean errors, crashes,
and the first crashing inputs.

    python benchmarks/fuzz.py [--examples 3000] [--loaders txt,map,...] [--seed 0]

``tests/test_fuzz_loaders.py`` runs the same strategies with a few dozen examples per
loader. The address space is capped (``--memory-gib``, default 8) so a loader that tried
to allocate a header's billions of cells would show as a crash, not be killed by the OS.
"""

from __future__ import annotations

import argparse
import io
import math
import sys
import tempfile
import time
import warnings
from collections.abc import Callable
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import seed as hypothesis_seed
from hypothesis import strategies as st
from PIL import Image

from antpath.errors import AntpathError
from antpath.grid import GridMap
from antpath.io import load_map, save_map
from antpath.io.movingai import Scenario, read_scen

# -- valid files to start from -----------------------------------------------------------
_RNG = np.random.default_rng(20240611)
GRIDS = [
    GridMap(_RNG.random((6, 7)) < 0.3),
    GridMap(np.zeros((1, 1), dtype=bool)),
    GridMap(np.array([[0, 1, 0, 0, 1]], dtype=bool)),
    GridMap(_RNG.random((12, 3)) < 0.4),
]


def _saved(grid: GridMap, name: str) -> dict[str, bytes]:
    """The files ``save_map(grid, name)`` writes, by file name."""
    with tempfile.TemporaryDirectory() as folder:
        save_map(grid, Path(folder) / name)
        return {p.name: p.read_bytes() for p in Path(folder).iterdir()}


def _one(grid: GridMap, name: str) -> bytes:
    return _saved(grid, name)[name]


def _png(pixels, mode: str = "L") -> bytes:
    buffer = io.BytesIO()
    Image.fromarray(np.asarray(pixels, dtype=np.uint8)).convert(mode).save(buffer, format="PNG")
    return buffer.getvalue()


def _npy(array: np.ndarray) -> bytes:
    buffer = io.BytesIO()
    np.save(buffer, array, allow_pickle=False)
    return buffer.getvalue()


ROS_IMAGE = _one(GRIDS[0], "map.pgm")
ROS_YAML_FULL = (
    b"image: map.pgm\nresolution: 0.05\norigin: [-1.5, 2.0, 0.0]\nnegate: 0\n"
    b"occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n"
)
SCEN = (
    b"version 1\n"
    b"0\tmap.map\t7\t6\t0\t0\t6\t5\t7.82842712\n"
    b"1\tmaps/dao/map.map\t7\t6\t3\t2\t1\t4\t2.41421356\n"
)

#: loader name -> valid files to mutate
SEEDS: dict[str, list[bytes]] = {
    "txt": [_one(g, "m.txt") for g in GRIDS]
    + [b"G=[0 0 1;\n 1 0 0];\n", b"# room\n0;1;0\n1;0;0\n", b"\xef\xbb\xbf0.0 1.0\r\n1 0\r\n"],
    "csv": [_one(g, "m.csv") for g in GRIDS] + [b"# exported\n0,1\n1,0\n"],
    "npy": [_one(g, "m.npy") for g in GRIDS]
    + [_npy(GRIDS[0].blocked.astype(np.int64)), _npy(GRIDS[3].blocked.astype(np.float32))],
    "png": [_one(g, "m.png") for g in GRIDS] + [_png([[0, 255, 0]], "P"), _png([[0, 128, 255]], "RGBA")],
    "pgm": [_one(g, "m.pgm") for g in GRIDS] + [b"P2\n# by hand\n3 1\n255\n0 128 255\n"],
    "bmp": [_one(g, "m.bmp") for g in GRIDS],
    "yaml": [_saved(GRIDS[0], "map.yaml")["map.yaml"], ROS_YAML_FULL,
             ROS_YAML_FULL.replace(b"trinary", b"raw"), b"image: map.pgm\nresolution: 1\n"],
    "yaml-image": [ROS_IMAGE, _one(GRIDS[3], "m.pgm"), _one(GRIDS[0], "m.png")],
    "map": [_one(g, "m.map") for g in GRIDS] + [b"type octile\nwidth 3\nheight 2\nmap\n.GS\nT@W\n\n"],
    "scen": [SCEN, SCEN.replace(b"\t", b"    "), b"0 map.map 7 6 0 0 1 1 1.41421\n"],
}
LOADERS = tuple(SEEDS)

# -- mutations --------------------------------------------------------------------------
HUGE_NUMBERS = [b"0", b"-1", b"-0", b"99999999", b"2147483648", b"4294967297", b"18446744073709551617",
                b"9" * 30, b"9" * 400, b"9" * 5000, b"1e400", b"1.0e999", b"nan", b".nan", b"inf", b"\xc2\xb2"]
JUNK_LINES = [
    b"height 99999999", b"width 99999999", b"height 200000", b"width 200000", b"height 0", b"width -3",
    b"height " + b"9" * 5000, b"type octile", b"map", b"nan", b"inf", b"1e999", b"-1", b"2", b"0.5",
    b"[[[[[[[[", b"]]]];", b"G = [", b"%", b"#", b";;;", b",,,", b"\x00\x01\xff\xfe", b"\xef\xbb\xbf",
    b"image: /dev/zero", b"image: " + b"a" * 5000, b"image: ''", b"image: [1, 2]", b"image: map.yaml",
    b"resolution: -1", b"resolution: " + b"9" * 400, b"resolution: .inf", b"origin: [.nan, 0, 0]",
    b"origin: 7", b"occupied_thresh: 7", b"free_thresh: -1", b"free_thresh: 0.9", b"mode: banana",
    b"negate: 5", b"negate: [1]", b"&a [*a]", b"{{{{", b"- - - - -", b"? [a]\n: b", b"!!python/object:os.system",
    b"P5", b"255", b"65535", b"99999 99999", b"version 1", b"0\tx.map\t99999999\t2\t0\t0\t1\t1\t1.0",
    b"0\tx.map\t2\t2\t-5\t0\t1\t1\t1.0", b"0\tx.map\t2\t2\t0\t0\t1\t1\tnan", b"1 0 1 0 1 0 1 0 1 0 1 0",
    b"\t\t\t", b"  ", b"",
]


def _lines(data: bytearray) -> list[bytes]:
    return bytes(data).split(b"\n")


def _numbers(data: bytes) -> list[tuple[int, int]]:
    spans, start = [], None
    for i, b in enumerate(data + b" "):
        if 48 <= b <= 57:
            start = i if start is None else start
        elif start is not None:
            spans.append((start, i))
            start = None
    return spans


def _flip(draw, data: bytearray) -> bytearray:
    if data:
        for _ in range(draw(st.integers(1, 8))):
            i = draw(st.integers(0, len(data) - 1))
            data[i] ^= 1 << draw(st.integers(0, 7))
    return data


def _truncate(draw, data: bytearray) -> bytearray:
    return data[: draw(st.integers(0, max(len(data) - 1, 0)))]


def _insert_line(draw, data: bytearray) -> bytearray:
    lines = _lines(data)
    lines.insert(draw(st.integers(0, len(lines))), draw(st.sampled_from(JUNK_LINES)))
    return bytearray(b"\n".join(lines))


def _delete_line(draw, data: bytearray) -> bytearray:
    lines = _lines(data)
    if len(lines) > 1:
        del lines[draw(st.integers(0, len(lines) - 1))]
    return bytearray(b"\n".join(lines))


def _repeat_line(draw, data: bytearray) -> bytearray:
    lines = _lines(data)
    i = draw(st.integers(0, len(lines) - 1))
    lines[i:i] = [lines[i]] * draw(st.integers(1, 20))
    return bytearray(b"\n".join(lines))


def _swap_numbers(draw, data: bytearray) -> bytearray:
    """Swap two numbers (header values such as height and width, or PGM's W and H)."""
    spans = _numbers(bytes(data[:4096]))
    if len(spans) < 2:
        return data
    i, j = sorted(draw(st.lists(st.integers(0, len(spans) - 1), min_size=2, max_size=2, unique=True)))
    (a0, a1), (b0, b1) = spans[i], spans[j]
    return data[:a0] + data[b0:b1] + data[a1:b0] + data[a0:a1] + data[b1:]


def _huge_number(draw, data: bytearray) -> bytearray:
    """Replace one number (in binary files too: a size byte) by a huge or odd one."""
    spans = _numbers(bytes(data[:4096]))
    if not spans:
        return data
    a0, a1 = spans[draw(st.integers(0, len(spans) - 1))]
    return data[:a0] + draw(st.sampled_from(HUGE_NUMBERS)) + data[a1:]


def _overwrite(draw, data: bytearray) -> bytearray:
    chunk = draw(st.binary(min_size=1, max_size=16))
    i = draw(st.integers(0, len(data)))
    return data[:i] + chunk + data[i + len(chunk):]


def _insert_bytes(draw, data: bytearray) -> bytearray:
    i = draw(st.integers(0, len(data)))
    return data[:i] + draw(st.binary(min_size=1, max_size=64)) + data[i:]


def _binary_size(draw, data: bytearray) -> bytearray:
    """Set a 4-byte little- or big-endian word to a huge value (image width/height fields)."""
    if len(data) < 8:
        return data
    i = draw(st.integers(0, min(len(data), 64) - 4))
    value = draw(st.sampled_from([0, 1, 2**16 - 1, 99999, 200000, 2**31 - 1, 2**32 - 1]))
    order = draw(st.sampled_from(["little", "big"]))
    return data[:i] + bytearray(value.to_bytes(4, order)) + data[i + 4:]


MUTATIONS: list[Callable] = [_flip, _truncate, _insert_line, _delete_line, _repeat_line, _swap_numbers,
                             _huge_number, _overwrite, _insert_bytes, _binary_size]


@st.composite
def mutated(draw, loader: str) -> bytes:
    data = bytearray(draw(st.sampled_from(SEEDS[loader])))
    for _ in range(draw(st.integers(1, 3))):
        data = draw(st.sampled_from(MUTATIONS))(draw, data)
    return bytes(data)


def inputs(loader: str) -> st.SearchStrategy[bytes]:
    """Hostile inputs for one loader: mostly mutated valid files, some random bytes."""
    return st.one_of(mutated(loader), mutated(loader), mutated(loader), st.binary(max_size=600))


# -- running one input --------------------------------------------------------------------
def _write(path: Path, data: bytes) -> Path:
    path.write_bytes(data)
    return path


def load(loader: str, data: bytes, folder: Path):
    """Feed ``data`` to one loader through a file in ``folder``; return what it loads."""
    if loader == "yaml":
        _write(folder / "map.pgm", ROS_IMAGE)
        return load_map(_write(folder / "map.yaml", data))
    if loader == "yaml-image":
        _write(folder / "map.yaml", ROS_YAML_FULL)
        _write(folder / "map.pgm", data)
        return load_map(folder / "map.yaml")
    if loader == "scen":
        return read_scen(_write(folder / "m.scen", data))
    return load_map(_write(folder / f"m.{loader}", data))


def check_loaded(loader: str, result) -> None:
    """Raise AssertionError unless ``result`` is a valid map (or valid scenario list)."""
    if loader == "scen":
        assert isinstance(result, list)
        for s in result:
            assert isinstance(s, Scenario) and s.width > 0 and s.height > 0
            for row, col in (s.start, s.goal):
                assert 0 <= row < s.height and 0 <= col < s.width, s
            assert math.isfinite(s.optimal) and s.optimal >= 0
        return
    assert isinstance(result, GridMap), type(result)
    assert result.blocked.ndim == 2 and result.blocked.dtype == bool and result.blocked.size > 0
    assert result.resolution > 0 and all(math.isfinite(v) for v in result.origin)


def outcome(loader: str, data: bytes, folder: Path) -> str:
    """``"ok"`` or ``"error"`` (an AntpathError); anything else propagates: a crash.

    A warning counts as a crash too: the CLI would print it beside its one-line error.
    """
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            result = load(loader, data, folder)
        except AntpathError as exc:
            result = exc
    assert not caught, f"a warning escaped: {caught[0].category.__name__}: {str(caught[0].message):.200}"
    if isinstance(result, AntpathError):
        assert str(result) and "\n" not in str(result), f"multi-line message: {result!s:.300}"
        return "error"
    check_loaded(loader, result)
    return "ok"


# -- the benchmark ------------------------------------------------------------------------
def fuzz(loader: str, examples: int, folder: Path, seed: int) -> dict:
    counts = {"examples": 0, "ok": 0, "error": 0, "crash": 0}
    crashes: list[str] = []

    @hypothesis_seed(seed)
    @settings(max_examples=examples, deadline=None, database=None,
              phases=[Phase.generate], suppress_health_check=list(HealthCheck))
    @given(data=inputs(loader))
    def run(data: bytes) -> None:
        counts["examples"] += 1
        try:
            counts[outcome(loader, data, folder)] += 1
        except Exception as exc:  # a crash: record it and go on
            counts["crash"] += 1
            if len(crashes) < 5:
                crashes.append(f"{type(exc).__name__}: {str(exc)[:160]} <- {data[:120]!r}")

    run()
    counts["crashes"] = crashes
    return counts


def _cap_memory(gib: float) -> None:
    try:
        import resource

        limit = int(gib * 2**30)
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    except (ImportError, ValueError, OSError):  # pragma: no cover - not POSIX
        pass


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--examples", type=int, default=3000, help="examples per loader (default 3000)")
    parser.add_argument("--loaders", default=",".join(LOADERS), help=f"comma separated, of {', '.join(LOADERS)}")
    parser.add_argument("--seed", type=int, default=0, help="hypothesis seed (default 0)")
    parser.add_argument("--memory-gib", type=float, default=8.0, help="address-space cap (default 8 GiB)")
    args = parser.parse_args(argv)
    _cap_memory(args.memory_gib)
    names = [n for n in args.loaders.split(",") if n]
    unknown = sorted(set(names) - set(LOADERS))
    if unknown:
        parser.error(f"unknown loader {', '.join(unknown)}")
    print(f"{'loader':<11} {'examples':>8} {'loaded ok':>9} {'clean errors':>12} {'crashes':>7} {'seconds':>7}")
    total = {"examples": 0, "ok": 0, "error": 0, "crash": 0}
    all_crashes = []
    with tempfile.TemporaryDirectory() as tmp:
        for name in names:
            folder = Path(tmp) / name
            folder.mkdir()
            t0 = time.perf_counter()
            counts = fuzz(name, args.examples, folder, args.seed)
            seconds = time.perf_counter() - t0
            for key in total:
                total[key] += counts[key]
            all_crashes += [f"{name}: {c}" for c in counts["crashes"]]
            print(f"{name:<11} {counts['examples']:>8} {counts['ok']:>9} {counts['error']:>12} "
                  f"{counts['crash']:>7} {seconds:>7.1f}", flush=True)
    print(f"{'total':<11} {total['examples']:>8} {total['ok']:>9} {total['error']:>12} {total['crash']:>7}")
    for line in all_crashes:
        print("crash:", line)
    return 1 if total["crash"] else 0


if __name__ == "__main__":
    sys.exit(main())
