"""Every bad input of docs/errors.md, through the command and through the API.

The command gives one line ``antpath: error: ...`` on stderr, nothing on stdout, exit
code 2 and no traceback; the API raises the typed exception, a subclass of
:class:`antpath.errors.AntpathError`. The rows ``tests/test_cli.py`` already checks
(missing file, unknown extension, ragged rows, value 2, start/goal outside or blocked,
malformed ROS YAML and .map header, garbage image, --start syntax, negative radius,
--plot, unknown --algorithm) and the colony flags ``tests/test_aco_cli.py`` checks are not
repeated. Valid corner cases (1x1 and 1xN maps, start == goal) are checked at the end.

The cases in ``FIXED`` were bugs outside the loaders when this file was written; each
keeps the fix it got beside it.
"""

from __future__ import annotations

import io
import json
import math
import os
import struct
import zlib
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import antpath
import antpath.cli as cli
from antpath.errors import (
    AntpathError,
    GoalOccupied,
    InvalidMap,
    InvalidParameter,
    MapNotFound,
    MapTooLarge,
    NoPath,
    OutputExists,
    OutsideMap,
    StartOccupied,
)
from antpath.grid import GridMap
from antpath.io import _files
from antpath.metrics import validate_path
from antpath.outputs import check_output
from antpath.planner import algorithm_names, colony_presets
from conftest import assert_one_line_error

DOCS = Path(__file__).resolve().parents[1] / "docs" / "errors.md"
OPEN = "0 0 0\n0 0 0\n0 0 0\n"  # 3x3, all free
COLONY = sorted(colony_presets())
SMALL = dict(ants=8, iterations=5)


def _npy(array: np.ndarray, **kw) -> bytes:
    buffer = io.BytesIO()
    np.save(buffer, array, **kw)
    return buffer.getvalue()


def _png_header(width: int, height: int) -> bytes:
    def chunk(kind: bytes, body: bytes) -> bytes:
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))

    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)) \
        + chunk(b"IEND", b"")


def _png_bytes(pixels) -> bytes:
    from PIL import Image

    buffer = io.BytesIO()
    Image.fromarray(np.asarray(pixels, dtype=np.uint8)).save(buffer, format="PNG")
    return buffer.getvalue()


def _pgm(pixels) -> bytes:
    from PIL import Image

    buffer = io.BytesIO()
    Image.fromarray(np.asarray(pixels, dtype=np.uint8)).save(buffer, format="PPM")
    return buffer.getvalue()


PGM = _pgm([[0, 254, 254], [254, 254, 254]])
# a 144-byte .npy whose header declares 1e10 float64 cells (80 GB): refused before np.load
_HEADER = io.BytesIO()
np.lib.format.write_array_header_1_0(_HEADER, {"descr": "<f8", "fortran_order": False, "shape": (100000, 100000)})
HUGE_NPY = _HEADER.getvalue() + b"\0" * 16


@dataclass
class Case:
    """One bad input: the command line (map first), the API call, and what each gives."""

    argv: list[str]
    error: type[AntpathError] | None  # the API's exception (None: the CLI only, e.g. argparse)
    words: list[str]  # the message names these (case-insensitive)
    files: dict[str, str | bytes | None] = field(default_factory=dict)  # None: a folder
    api: Callable[[Path], Any] | None = None  # default: load_map(the map)
    exit: int = 2


def _plan_on(text: str = OPEN, **kwargs) -> Callable[[Path], Any]:
    def call(tmp: Path):
        grid = GridMap(np.loadtxt(io.StringIO(text), ndmin=2).astype(bool))
        return antpath.plan(grid, **kwargs)

    return call


def _colony(flag: str, value: str, field_name: str, api_value: Any, words: list[str]) -> Case:
    return Case(["ok.txt", "--algorithm", "aco", "--seed", "1", flag, value], InvalidParameter, words,
                {"ok.txt": OPEN}, _plan_on(algorithm="aco", seed=1, **{field_name: api_value}))


CASES: dict[str, Case] = {
    # -- files ---------------------------------------------------------------------------
    "empty-file": Case(["e.txt"], InvalidMap, ["e.txt", "empty"], {"e.txt": ""}),
    "empty-csv": Case(["e.csv"], InvalidMap, ["e.csv", "empty"], {"e.csv": "# only a comment\n"}),
    "non-numeric-cell": Case(["v.txt"], InvalidMap, ["v.txt line 2", "'x'", "0 or 1"], {"v.txt": "0 0\n0 x\n"}),
    "nan-cell": Case(["n.txt"], InvalidMap, ["n.txt line 1", "NaN"], {"n.txt": "0 nan\n0 0\n"}),
    "fraction-cell": Case(["f.csv"], InvalidMap, ["'0.5'", "0 or 1"], {"f.csv": "0,0.5\n0,0\n"}),
    "binary-as-text": Case(["b.txt"], InvalidMap, ["b.txt", "UTF-8"], {"b.txt": b"\x89PNG\r\n\x1a\n\xff\xfe"}),
    "directory": Case(["maps"], InvalidMap, ["maps", "directory"], {"maps": None}),
    "path-too-long": Case(["x" * 5000 + ".txt"], InvalidMap, ["File name too long"]),
    "npy-3d": Case(["a.npy"], InvalidMap, ["a.npy", "3-D"], {"a.npy": _npy(np.zeros((2, 2, 2)))}),
    "npy-pickle": Case(["p.npy"], InvalidMap, ["p.npy"],
                       {"p.npy": _npy(np.array([[{"a": 1}]], dtype=object), allow_pickle=True)}),
    "npy-nan": Case(["n.npy"], InvalidMap, ["n.npy", "NaN"], {"n.npy": _npy(np.array([[0.0, np.nan]]))}),
    "npy-truncated": Case(["t.npy"], InvalidMap, ["t.npy", "truncated"],
                          {"t.npy": _npy(np.zeros((30, 30), dtype=bool))[:-100]}),
    # -- ROS YAML -------------------------------------------------------------------------
    "ros-no-image-key": Case(["r.yaml"], InvalidMap, ["r.yaml", "no 'image' key"], {"r.yaml": "resolution: 0.05\n"}),
    "ros-no-resolution-key": Case(["r.yaml"], InvalidMap, ["no 'resolution' key"],
                                  {"r.yaml": "image: r.pgm\n", "r.pgm": PGM}),
    "ros-image-missing": Case(["r.yaml"], InvalidMap, ["gone.pgm", "not found", "relative to the YAML"],
                              {"r.yaml": "image: gone.pgm\nresolution: 0.05\n"}),
    "ros-image-unreadable": Case(["r.yaml"], InvalidMap, ["cannot read image"],
                                 {"r.yaml": "image: r.pgm\nresolution: 0.05\n", "r.pgm": b"P5 garbage"}),
    "ros-thresholds-crossed": Case(["r.yaml"], InvalidMap, ["thresholds out of range", "0.7"],
                                   {"r.yaml": "image: r.pgm\nresolution: 1\nfree_thresh: 0.7\n", "r.pgm": PGM}),
    "ros-threshold-above-1": Case(["r.yaml"], InvalidMap, ["thresholds out of range", "1.5"],
                                  {"r.yaml": "image: r.pgm\nresolution: 1\noccupied_thresh: 1.5\n", "r.pgm": PGM}),
    "ros-resolution-not-positive": Case(["r.yaml"], InvalidMap, ["'resolution' must be positive"],
                                        {"r.yaml": "image: r.pgm\nresolution: 0\n", "r.pgm": PGM}),
    "ros-resolution-huge-number": Case(["r.yaml"], InvalidMap, ["'resolution' must be a number"],
                                       {"r.yaml": "image: r.pgm\nresolution: " + "9" * 400 + "\n", "r.pgm": PGM}),
    "ros-bad-origin": Case(["r.yaml"], InvalidMap, ["'origin' must be [x, y, yaw]"],
                           {"r.yaml": "image: r.pgm\nresolution: 1\norigin: [.nan, 0, 0]\n", "r.pgm": PGM}),
    "ros-bad-negate": Case(["r.yaml"], InvalidMap, ["'negate' must be 0 or 1"],
                           {"r.yaml": "image: r.pgm\nresolution: 1\nnegate: 2\n", "r.pgm": PGM}),
    "ros-unknown-mode": Case(["r.yaml"], InvalidMap, ["unknown mode", "banana"],
                             {"r.yaml": "image: r.pgm\nresolution: 1\nmode: banana\n", "r.pgm": PGM}),
    "ros-not-a-mapping": Case(["r.yaml"], InvalidMap, ["not a mapping"], {"r.yaml": "- a\n- b\n"}),
    "ros-too-deep": Case(["r.yaml"], InvalidMap, ["nests too deeply"], {"r.yaml": "a: " + "[" * 3000}),
    # -- MovingAI -------------------------------------------------------------------------
    "map-row-shorter-than-width": Case(["m.map"], InvalidMap, ["m.map line 6", "row 2 has 2 characters", "width 3"],
                                       {"m.map": "type octile\nheight 2\nwidth 3\nmap\n...\n..\n"}),
    "map-fewer-rows-than-height": Case(["m.map"], InvalidMap, ["2 map rows", "height 3"],
                                       {"m.map": "type octile\nheight 3\nwidth 2\nmap\n..\n..\n"}),
    "map-more-rows-than-height": Case(["m.map"], InvalidMap, ["more than the 1 rows"],
                                      {"m.map": "type octile\nheight 1\nwidth 2\nmap\n..\n..\n"}),
    "map-no-type-line": Case(["m.map"], InvalidMap, ["line 1", "type octile"], {"m.map": "height 1\nwidth 1\nmap\n.\n"}),
    "map-no-map-line": Case(["m.map"], InvalidMap, ["line 4", "expected 'map'"],
                            {"m.map": "type octile\nheight 1\nwidth 1\ngrid\n.\n"}),
    "map-swapped-header-values": Case(["m.map"], InvalidMap, ["2 map rows", "height 3"],
                                      {"m.map": "type octile\nheight 3\nwidth 2\nmap\n...\n...\n"}),
    "map-zero-height": Case(["m.map"], InvalidMap, ["positive integer"], {"m.map": "type octile\nheight 0\nwidth 2\nmap\n"}),
    "map-superscript-digit": Case(["m.map"], InvalidMap, ["positive integer"],
                                  {"m.map": "type octile\nheight \u00b2\nwidth 1\nmap\n.\n.\n"}),
    # -- sizes beyond memory ---------------------------------------------------------------
    "map-huge-header": Case(["h.map"], MapTooLarge, ["200000x200000", "40,000,000,000 cells"],
                            {"h.map": "type octile\nheight 200000\nwidth 200000\nmap\n..\n"}),
    "npy-huge-header": Case(["h.npy"], MapTooLarge, ["100000x100000"],
                            {"h.npy": HUGE_NPY}),
    "image-huge-header": Case(["h.png"], MapTooLarge, ["h.png", "pixels"], {"h.png": _png_header(100000, 100000)}),
    # -- cells ------------------------------------------------------------------------------
    "1x1-blocked": Case(["one.txt"], StartOccupied, ["start 0,0", "inside an obstacle"], {"one.txt": "1\n"},
                        api=_plan_on("1")),
    "goal-blocked-corner": Case(["g.txt"], GoalOccupied, ["goal 1,1", "inside an obstacle"],
                                {"g.txt": "0 0\n0 1\n"}, api=_plan_on("0 0\n0 1")),
    "start-far-outside": Case(["ok.txt", "--start", "99999999999999999999,0"], OutsideMap, ["outside the 3x3 map"],
                              {"ok.txt": OPEN}, api=_plan_on(start=(99999999999999999999, 0))),
    "start-three-numbers": Case(["ok.txt", "--start", "1,2,3"], InvalidParameter, ["start"],
                                {"ok.txt": OPEN}, api=_plan_on(start=(1, 2, 3))),
    "start-not-whole": Case(["ok.txt", "--start", "0.5,1"], InvalidParameter, ["start"],
                            {"ok.txt": OPEN}, api=_plan_on(start=(0.5, 1))),
    # -- move rule and map parameters ---------------------------------------------------------
    "connectivity-6": Case(["ok.txt", "--connectivity", "6"], InvalidParameter, ["connectivity"],
                           {"ok.txt": OPEN}, api=_plan_on(connectivity=6)),
    "robot-radius-nan": Case(["ok.txt", "--robot-radius", "nan"], InvalidParameter, ["robot radius", "nan"],
                             {"ok.txt": OPEN}, api=_plan_on(robot_radius=math.nan)),
    "robot-radius-m-negative": Case(["ok.txt", "--robot-radius-m", "-0.5"], InvalidParameter, ["robot radius"],
                                    {"ok.txt": OPEN}, api=_plan_on(robot_radius_m=-0.5)),
    "robot-radius-twice": Case(["ok.txt", "--robot-radius", "1", "--robot-radius-m", "1"], InvalidParameter,
                               ["radius"], {"ok.txt": OPEN},
                               api=_plan_on(robot_radius=1, robot_radius_m=1)),
    "threshold-out-of-range": Case(["i.pgm", "--threshold", "2"], InvalidParameter, ["threshold", "between 0 and 1"],
                                   {"i.pgm": PGM}, api=lambda tmp: antpath.load_map(tmp / "i.pgm", threshold=2)),
    # -- colony parameters (beyond tests/test_aco_cli.py) -----------------------------------
    "ants-zero": _colony("--ants", "0", "ants", 0, ["ants must be a whole number >= 1"]),
    "ants-huge": _colony("--ants", str(10**12), "ants", 10**12, ["ants must be at most 1,000,000"]),
    "ants-not-whole": _colony("--ants", "2.5", "ants", 2.5, ["ants"]),
    "iterations-huge": _colony("--iterations", str(10**9), "iterations", 10**9, ["iterations must be at most"]),
    "iterations-negative": _colony("--iterations", "-3", "iterations", -3, ["iterations must be"]),
    "alpha-negative": _colony("--alpha", "-1", "alpha", -1.0, ["alpha must be >= 0"]),
    "alpha-nan": _colony("--alpha", "nan", "alpha", math.nan, ["alpha must be a finite number"]),
    "beta-inf": _colony("--beta", "inf", "beta", math.inf, ["beta must be a finite number"]),
    "rho-zero": _colony("--rho", "0", "rho", 0.0, ["rho must lie strictly between 0 and 1"]),
    "rho-one": _colony("--rho", "1", "rho", 1.0, ["rho must lie strictly between 0 and 1"]),
    "rho-nan": _colony("--rho", "nan", "rho", math.nan, ["rho must be a finite number"]),
    "q-negative": _colony("--q", "-1", "q", -1.0, ["q (pheromone intensity Q) must be > 0"]),
    "seed-negative": Case(["ok.txt", "--algorithm", "aco", "--seed", "-1"], InvalidParameter,
                          ["seed must be a non-negative whole number"], {"ok.txt": OPEN},
                          api=_plan_on(algorithm="aco", seed=-1)),
    "colony-parameter-unknown": Case(["ok.txt", "--algorithm", "aco", "--colour", "red"], InvalidParameter,
                                     ["colour"], {"ok.txt": OPEN},
                                     api=_plan_on(algorithm="aco", seed=1, colour="red")),
    # -- --config TOML (beyond tests/test_aco_cli.py) ----------------------------------------
    "config-is-a-directory": Case(["ok.txt", "--algorithm", "aco", "--config", "{tmp}/conf"], None,
                                  ["cannot read config file"], {"ok.txt": OPEN, "conf": None}),
    "config-wrong-type": Case(["ok.txt", "--algorithm", "aco", "--config", "{tmp}/c.toml"], None,
                              ["ants must be a whole number"], {"ok.txt": OPEN, "c.toml": 'ants = "ten"\n'}),
    "config-bool-as-text": Case(["ok.txt", "--algorithm", "aco", "--config", "{tmp}/c.toml"], None,
                                ["directional must be true or false"],
                                {"ok.txt": OPEN, "c.toml": '[colony]\ndirectional = "yes"\n'}),
    "config-colony-not-a-table": Case(["ok.txt", "--algorithm", "aco", "--config", "{tmp}/c.toml"], None,
                                      ["'colony' must be a table"], {"ok.txt": OPEN, "c.toml": "colony = 5\n"}),
    "config-for-an-exact-planner": Case(["ok.txt", "--algorithm", "astar", "--config", "{tmp}/c.toml"], None,
                                        ["astar is exact and takes no colony parameters"],
                                        {"ok.txt": OPEN, "c.toml": "ants = 5\n"}),
}

# issue 9: inputs that were silently ignored, misread or misreported (docs/errors.md, "Issue 9")
WALL = "0 0 1 0 0\n" * 5  # a wall down column 2: with radius 1, columns 1 and 3 are within reach of it
PHOTO = b"\x89PNG\r\n\x1a\n a holiday photo"
ISSUE_9: dict[str, Case] = {
    "start-unicode-digits": Case(["ok.txt", "--start", "\u0663,\u0664"], InvalidParameter, ["start", "integers"],
                                 {"ok.txt": OPEN}, api=_plan_on(start=("\u0663", "\u0664"))),
    "start-underscore-digits": Case(["ok.txt", "--start", "1_0,1"], InvalidParameter, ["start", "integers"],
                                    {"ok.txt": OPEN}, api=_plan_on(start=("1_0", 1))),
    "map-type-hex": Case(["m.map"], InvalidMap, ["m.map line 1", "'hex'", "octile"],
                         {"m.map": "type hex\nheight 1\nwidth 2\nmap\n..\n"}),
    # the API warns instead (tests/test_outputs.py): a program may iterate over move rules
    "connectivity-4-corner-cutting": Case(["ok.txt", "--connectivity", "4", "--corner-cutting"], None,
                                          ["corner cutting", "connectivity 4"], {"ok.txt": OPEN}),
    "threshold-on-a-text-map": Case(["ok.txt", "--threshold", "0.3"], InvalidParameter, ["--threshold", "image"],
                                    {"ok.txt": OPEN}, api=lambda tmp: antpath.load_map(tmp / "ok.txt", threshold=0.3)),
    "unknown-as-free-on-a-text-map": Case(["ok.txt", "--unknown-as-free"], InvalidParameter,
                                          ["--unknown-as-free", "ROS"], {"ok.txt": OPEN},
                                          api=lambda tmp: antpath.load_map(tmp / "ok.txt", unknown_as_free=True)),
    "robot-radius-m-without-resolution": Case(["ok.txt", "--robot-radius-m", "0.3"], InvalidParameter,
                                              ["needs the map's resolution", "--resolution", "--robot-radius"],
                                              {"ok.txt": OPEN}, api=_plan_on(robot_radius_m=0.3)),
    "resolution-not-positive": Case(["ok.txt", "--resolution", "0"], InvalidParameter, ["resolution must be a positive"],
                                    {"ok.txt": OPEN}, api=lambda tmp: antpath.load_map(tmp / "ok.txt", resolution=0)),
    "resolution-contradicts-ros": Case(["r.yaml", "--resolution", "0.1"], InvalidParameter,
                                       ["declares resolution 0.05", "drop --resolution"],
                                       {"r.yaml": "image: r.pgm\nresolution: 0.05\n", "r.pgm": PGM},
                                       api=lambda tmp: antpath.load_map(tmp / "r.yaml", resolution=0.1)),
    "start-within-robot-radius": Case(["w.txt", "--start", "0,1", "--goal", "4,0", "--robot-radius", "1"],
                                      StartOccupied, ["start 0,1 is free but within the robot radius",
                                                      "nearest cell clear of it is 0,0"],
                                      {"w.txt": WALL}, api=_plan_on(WALL, start=(0, 1), goal=(4, 0), robot_radius=1)),
    "default-start-blocked": Case(["c.txt"], StartOccupied, ["the default start 0,0", "--start ROW,COL", "nearest free cell"],
                                  {"c.txt": "1 0\n0 0\n"}, api=_plan_on("1 0\n0 0")),
    "no-optimum-for-an-exact-planner": Case(["ok.txt", "--algorithm", "astar", "--no-optimum"], None,
                                            ["--no-optimum", "exact"], {"ok.txt": OPEN}),
    "plot-over-the-map": Case(["m.png", "--plot", "{tmp}/m.png", "--force"], OutputExists, ["is an input of this run"],
                              {"m.png": _png_bytes([[0, 0], [0, 0]])},
                              api=lambda tmp: check_output(tmp / "m.png", "--plot", inputs=[tmp / "m.png"], force=True)),
    "plot-over-a-foreign-file": Case(["ok.txt", "--plot", "{tmp}/fig.png"], OutputExists,
                                     ["exists and antpath did not write it", "--force"],
                                     {"ok.txt": OPEN, "fig.png": PHOTO},
                                     api=lambda tmp: check_output(tmp / "fig.png", "--plot")),
    "save-map-over-a-file": Case(["ok.txt"], OutputExists, ["save_map", "exists", "force=True"], {"ok.txt": OPEN},
                                 api=lambda tmp: antpath.save_map(GridMap(np.zeros((2, 2), dtype=bool)), tmp / "ok.txt")),
    "plot-and-animate-one-file": Case(["ok.txt", "--algorithm", "aco", "--seed", "1", "--plot", "{tmp}/x.gif",
                                       "--animate", "{tmp}/x.gif"], None, ["--plot and --animate both name"],
                                      {"ok.txt": OPEN}),
    "config-unknown-table": Case(["ok.txt", "--algorithm", "aco", "--config", "{tmp}/c.toml"], None,
                                 ["unknown table [colour]"], {"ok.txt": OPEN, "c.toml": "[colour]\nred = 1\n"}),
    "config-key-twice": Case(["ok.txt", "--algorithm", "aco", "--config", "{tmp}/c.toml"], None,
                             ["ants given both at the top and under [colony]"],
                             {"ok.txt": OPEN, "c.toml": "ants = 5\n[colony]\nants = 6\n"}),
    "config-unknown-key-in-colony": Case(["ok.txt", "--algorithm", "aco", "--config", "{tmp}/c.toml"], None,
                                         ["unknown key [colony] colour"],
                                         {"ok.txt": OPEN, "c.toml": "ants = 5\n[colony]\ncolour = 6\n"}),
}
CASES.update(ISSUE_9)

# once bugs outside the loaders (docs/errors.md, "Fixed"): each case with the fix it got
FIXED: dict[str, tuple[Case, str]] = {
    "config-nan-ants": (
        Case(["ok.txt", "--algorithm", "aco", "--config", "{tmp}/c.toml"], InvalidParameter, ["ants"],
             {"ok.txt": OPEN, "c.toml": "ants = nan\n"}, api=_plan_on(algorithm="aco", seed=1, ants=math.nan)),
        "aco/config.py: int(nan) raises a raw ValueError in ColonyConfig.__post_init__ (traceback from the CLI); "
        "check math.isfinite before int()",
    ),
    "config-inf-iterations": (
        Case(["ok.txt", "--algorithm", "aco", "--config", "{tmp}/c.toml"], InvalidParameter, ["iterations"],
             {"ok.txt": OPEN, "c.toml": "iterations = inf\n"},
             api=_plan_on(algorithm="aco", seed=1, iterations=math.inf)),
        "aco/config.py: int(inf) raises a raw OverflowError; check math.isfinite before int()",
    ),
    "config-400-digit-alpha": (
        Case(["ok.txt", "--algorithm", "aco", "--config", "{tmp}/c.toml"], InvalidParameter, ["alpha"],
             {"ok.txt": OPEN, "c.toml": "alpha = 1" + "0" * 400 + "\n"},
             api=_plan_on(algorithm="aco", seed=1, alpha=10**400)),
        "aco/config.py: math.isfinite(10**400) raises OverflowError; convert with float() inside try/except "
        "OverflowError and refuse with InvalidParameter",
    ),
    "start-infinite": (
        Case(["ok.txt"], InvalidParameter, ["start"], {"ok.txt": OPEN}, api=_plan_on(start=(math.inf, 0))),
        "planner.py: _cell() catches TypeError/ValueError but int(inf) raises OverflowError; add it to the except",
    ),
    "algorithm-not-a-string": (
        Case(["ok.txt"], InvalidParameter, ["algorithm"], {"ok.txt": OPEN}, api=_plan_on(algorithm=5)),
        "planner.py: algorithm.lower() raises AttributeError for a non-string; check isinstance(algorithm, str)",
    ),
    "robot-radius-text": (
        Case(["ok.txt"], InvalidParameter, ["radius"], {"ok.txt": OPEN}, api=_plan_on(robot_radius="1")),
        "grid.py: GridMap.inflate calls math.isfinite on the raw value (TypeError for a str); "
        "convert with float() inside try and raise InvalidParameter",
    ),
    "gridmap-ragged-rows": (
        Case(["ok.txt"], InvalidMap, ["2-D"], {"ok.txt": OPEN}, api=lambda tmp: GridMap([[0, 1], [1]])),
        "grid.py: np.asarray of ragged rows raises a raw ValueError in GridMap.__post_init__; catch it and "
        "raise InvalidMap",
    ),
    "gridmap-resolution-text": (
        Case(["ok.txt"], InvalidParameter, ["resolution"], {"ok.txt": OPEN},
             api=lambda tmp: GridMap(np.zeros((2, 2), dtype=bool), resolution="fine")),
        "grid.py: float(resolution) raises a raw ValueError for text; catch (TypeError, ValueError, "
        "OverflowError) and raise InvalidParameter",
    ),
}
CASES.update({name: case for name, (case, _fix) in FIXED.items()})
#: fixed cases that only the API can receive (the CLI parses these inputs itself)
_CLI_OK = {"start-infinite", "algorithm-not-a-string", "robot-radius-text", "gridmap-ragged-rows",
           "gridmap-resolution-text", "save-map-over-a-file"}


def _setup(tmp: Path, case: Case) -> list[str]:
    for name, content in case.files.items():
        path = tmp / name
        if content is None:
            path.mkdir()
        elif isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content)
    first, *rest = case.argv
    first = str(tmp / first) if first in case.files else first  # else a path as given
    return [first] + [a.replace("{tmp}", str(tmp)) for a in rest]


def run_cli(capsys, argv: list[str]) -> tuple[int, str, str]:
    code = cli.main(["plan", *argv])
    out, err = capsys.readouterr()
    return code, out, err


# -- the table, row by row -------------------------------------------------------------------
_CLI_PARAMS = [pytest.param(name, CASES[name], id=name) for name in CASES if name not in _CLI_OK]
_API_PARAMS = [pytest.param(name, CASES[name], id=name) for name in CASES if CASES[name].error is not None]


@pytest.mark.parametrize("name, case", _CLI_PARAMS)
def test_cli_bad_input_is_one_line_and_exit_2(capsys, tmp_path, name, case):
    code, out, err = run_cli(capsys, _setup(tmp_path, case))
    assert_one_line_error(code, out, err, case.words, case.exit)


@pytest.mark.parametrize("name, case", _API_PARAMS)
def test_api_bad_input_raises_the_typed_error(tmp_path, name, case):
    argv = _setup(tmp_path, case)
    call = case.api or (lambda tmp: antpath.load_map(argv[0]))
    with pytest.raises(AntpathError) as exc:
        call(tmp_path)
    assert isinstance(exc.value, case.error), f"{type(exc.value).__name__}: {exc.value}"
    assert "\n" not in str(exc.value)
    for word in case.words:
        assert word.lower() in str(exc.value).lower(), str(exc.value)


def test_unreadable_file_cli_and_api(capsys, tmp_path, monkeypatch):
    # root reads mode-000 files, so make the read itself fail (as tests/test_io.py does)
    path = tmp_path / "locked.txt"
    path.write_text("0 0\n0 0\n")

    def deny(self):
        raise PermissionError(13, "Permission denied", str(self))

    monkeypatch.setattr(Path, "read_bytes", deny)
    with pytest.raises(InvalidMap, match="permission denied"):
        antpath.load_map(path)
    code, out, err = run_cli(capsys, [str(path)])
    assert_one_line_error(code, out, err, ["locked.txt", "permission denied"])


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="no /dev/zero")
def test_endless_device_cli_and_api(capsys, monkeypatch):
    # /dev/zero never ends: it is read up to a bound (256 MiB; 4 KiB here), then refused
    monkeypatch.setattr(_files, "MAX_STREAM_BYTES", 4096)
    with pytest.raises(MapTooLarge, match="not a regular file"):
        antpath.load_map("/dev/zero")
    code, out, err = run_cli(capsys, ["/dev/zero"])
    assert_one_line_error(code, out, err, ["/dev/zero", "not a regular file", "4,096 bytes"])


def test_unreachable_goal_api_found_false_or_no_path():
    grid = GridMap(np.array([[0, 1, 0], [0, 1, 0]], dtype=bool))
    for name in algorithm_names():
        params = SMALL if name in COLONY else {}
        r = antpath.plan(grid, algorithm=name, seed=1, **params)
        assert not r.found and r.path == [] and r.optimal_length is None, name
    with pytest.raises(NoPath) as exc:
        antpath.plan(grid, raise_on_no_path=True)
    assert exc.value.exit_code == 1 and "no path" in str(exc.value)


def test_every_case_is_a_row_of_docs_errors_md():
    text = DOCS.read_text()
    missing = [name for name in CASES if f"`{name}`" not in text]
    assert not missing, f"add these rows to docs/errors.md: {missing}"


# -- sizes and work beyond the machine --------------------------------------------------------
def _tiny_machine(monkeypatch, megabytes: int) -> None:
    """Pretend the machine has ``megabytes`` of memory, for the planners' guards only."""
    real = os.sysconf

    def sysconf(name):
        if name == "SC_PHYS_PAGES":
            return megabytes * 2**20 // real("SC_PAGE_SIZE")
        return real(name)

    monkeypatch.setattr(os, "sysconf", sysconf)  # loaders and planners share antpath.memory


@pytest.fixture
def open_300(tmp_path) -> Path:
    path = tmp_path / "open300.npy"
    np.save(path, np.zeros((300, 300), dtype=bool))
    return path


@pytest.mark.skipif(not COLONY, reason="no colony presets")
def test_colony_run_too_large_for_memory_is_refused(capsys, monkeypatch, open_300):
    _tiny_machine(monkeypatch, 8)
    code, out, err = run_cli(capsys, [str(open_300), "--algorithm", COLONY[0], "--seed", "1"])
    line = assert_one_line_error(code, out, err, ["needs about", "90000 cells", "GiB"])
    assert "a run may use at most" in line and "80 % of the machine's" in line  # the limit it applies
    with pytest.raises(MapTooLarge):
        antpath.plan(GridMap(np.zeros((300, 300), dtype=bool)), algorithm=COLONY[0], seed=1)


def test_exact_planner_too_large_for_memory_is_refused(capsys, monkeypatch, open_300):
    _tiny_machine(monkeypatch, 8)
    code, out, err = run_cli(capsys, [str(open_300), "--algorithm", "astar"])
    assert_one_line_error(code, out, err, ["90000 cells", "astar", "330 bytes per cell", "80 % of the machine's"])


def test_colony_memory_guard_comes_before_the_exact_planner(monkeypatch):
    import antpath.planner as planner

    def exact_first(*args, **kwargs):
        raise AssertionError("the exact planner ran before the memory guard")

    _tiny_machine(monkeypatch, 8)
    monkeypatch.setattr(planner.exact, "dijkstra", exact_first)
    with pytest.raises(MapTooLarge):
        antpath.plan(GridMap(np.zeros((300, 300), dtype=bool)), algorithm=COLONY[0], seed=1)


class _Started(Exception):
    """Raised by the iteration hook: the run began instead of being refused."""


def test_huge_work_is_refused_up_front():
    def stop(view):
        raise _Started

    grid = GridMap(np.zeros((2, 2), dtype=bool))
    with pytest.raises(InvalidParameter):
        antpath.plan(grid, algorithm=COLONY[0], seed=1, ants=10**6, iterations=10**6, on_iteration=stop)


# -- valid corner cases: what they give ---------------------------------------------------------
def _all(capsys, path: Path, *extra: str) -> tuple[int, dict]:
    code, out, err = run_cli(capsys, [str(path), "--algorithm", "all", "--seed", "1", "--json",
                                      "--ants", "8", "--iterations", "5", *extra])
    return code, json.loads(out)


def test_1x1_map_start_is_goal_zero_length_path(capsys, tmp_path):
    path = tmp_path / "one.txt"
    path.write_text("0\n")
    code, data = _all(capsys, path)
    assert code == 0 and data["start"] == data["goal"] == [0, 0]
    for r in data["results"]:
        assert r["found"] and r["path"] == [[0, 0]] and r["length"] == 0 and r["turns"] == 0, r["algorithm"]
        assert r["optimal_length"] == 0
    grid = GridMap(np.zeros((1, 1), dtype=bool))
    for name in algorithm_names():
        r = antpath.plan(grid, algorithm=name, seed=1, **(SMALL if name in COLONY else {}))
        assert r.found and r.path == [(0, 0)] and r.length == 0, name


@pytest.mark.parametrize("shape", [(1, 7), (7, 1)])
def test_1xn_and_nx1_maps_give_the_straight_path(capsys, tmp_path, shape):
    path = tmp_path / "line.npy"
    np.save(path, np.zeros(shape, dtype=bool))
    code, data = _all(capsys, path)
    n = max(shape)
    assert code == 0
    for r in data["results"]:
        assert r["found"] and r["length"] == n - 1 and len(r["path"]) == n and r["turns"] == 0, r["algorithm"]
    # a blocked cell in the middle of a corridor splits it: no path, exit 1
    blocked = np.zeros(shape, dtype=bool)
    blocked.flat[n // 2] = True
    np.save(path, blocked)
    code, data = _all(capsys, path)
    assert code == 1 and not any(r["found"] for r in data["results"])


def test_start_equal_to_goal_is_a_zero_length_path(capsys, tmp_path):
    path = tmp_path / "ok.txt"
    path.write_text(OPEN)
    code, data = _all(capsys, path, "--start", "1,1", "--goal", "1,1")
    assert code == 0
    for r in data["results"]:
        assert r["found"] and r["path"] == [[1, 1]] and r["length"] == 0, r["algorithm"]
    grid = GridMap(np.zeros((3, 3), dtype=bool))
    for name in algorithm_names():
        r = antpath.plan(grid, (1, 1), (1, 1), algorithm=name, seed=1, **(SMALL if name in COLONY else {}))
        assert validate_path(grid, r.path, (1, 1), (1, 1), claimed_length=r.length) is None


def test_1x1_map_with_a_robot_radius_and_no_obstacles(capsys, tmp_path):
    path = tmp_path / "one.txt"
    path.write_text("0\n")
    code, out, err = run_cli(capsys, [str(path), "--robot-radius", "5", "--json"])
    assert code == 0 and json.loads(out)["length"] == 0


def test_missing_bundled_name_is_a_file_not_found_error_too():
    with pytest.raises(MapNotFound) as exc:
        antpath.load_map("demo99")
    assert isinstance(exc.value, FileNotFoundError) and "demo20" in str(exc.value)


def test_wrong_argument_type_for_load_map():
    with pytest.raises(InvalidParameter, match="file path or a bundled map name"):
        antpath.load_map(None)  # type: ignore[arg-type]
