"""The ``antpath`` command: output formats, plots, exit codes, one-line errors.

Most runs call :func:`antpath.cli.main` in-process (fast, capsys captures); one runs
``python -m antpath`` in a subprocess to check the real entry point and stream split.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import antpath.cli as cli
from antpath.grid import GridMap
from antpath.metrics import validate_path
from antpath.planner import algorithm_names
from conftest import run

SQRT2 = math.sqrt(2.0)
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"

# 6x6, a wall in column 3 from row 0 to row 4: the way round goes through row 5
WALL_MAP = """\
0 0 0 1 0 0
0 0 0 1 0 0
0 0 0 1 0 0
0 0 0 1 0 0
0 0 0 1 0 0
0 0 0 0 0 0
"""
# by hand: (5,3) below the wall's end can only be entered straight from (5,2), because
# the diagonal from (4,2) passes the blocked (4,3); so the shortest path is
# (0,0) -> (5,2) [2 diagonals + 3 straight] -> (5,5) [3 straight]
WALL_OPTIMUM = 2 * SQRT2 + 3 + 3
# a full wall in column 2: no path between the corners
SPLIT_MAP = "0 0 1 0\n0 0 1 0\n0 0 1 0\n"


def write(tmp_path: Path, name: str, content: str | bytes) -> Path:
    path = tmp_path / name
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content)
    return path


@pytest.fixture
def wall_map(tmp_path) -> Path:
    return write(tmp_path, "wall.txt", WALL_MAP)


# -- normal runs ----------------------------------------------------------------------
def test_table_output(capsys, wall_map):
    code, out, err = run(capsys, "plan", wall_map, "--algorithm", "dijkstra")
    assert code == 0 and err == ""
    header, *rows = out.strip().splitlines()
    for column in ("map", "size", "algorithm", "found", "length", "optimal", "gap %", "turns", "seconds"):
        assert column in header
    assert len(rows) == 1
    row = rows[0]
    assert "dijkstra" in row and "6x6" in row and "yes" in row
    assert f"{WALL_OPTIMUM:.4f}" in row


def test_json_is_exactly_one_object_with_the_result(capsys, wall_map):
    code, out, err = run(capsys, "plan", wall_map, "--algorithm", "astar", "--json")
    assert code == 0 and err == ""
    assert out.count("\n") == 1  # one line, one object
    data = json.loads(out)
    assert isinstance(data, dict)
    for key in ("algorithm", "found", "path", "length", "turns", "optimal_length", "seconds", "map", "start", "goal"):
        assert key in data
    assert data["algorithm"] == "astar" and data["found"] is True
    assert data["start"] == [0, 0] and data["goal"] == [5, 5]
    assert data["map"] == str(wall_map)
    assert data["length"] == pytest.approx(WALL_OPTIMUM)
    assert data["optimal_length"] == pytest.approx(WALL_OPTIMUM)
    grid = GridMap(np.loadtxt(wall_map, dtype=int))
    path = [tuple(c) for c in data["path"]]
    assert validate_path(grid, path, (0, 0), (5, 5), claimed_length=data["length"]) is None


def test_start_goal_and_move_rule_options(capsys, wall_map):
    code, out, _ = run(capsys, "plan", wall_map, "--start", "0,4", "--goal", "0,5", "--json")
    data = json.loads(out)
    assert code == 0 and data["path"] == [[0, 4], [0, 5]] and data["length"] == 1
    # 4-connected: the same detour with the two diagonals replaced by four straight steps
    code, out, _ = run(capsys, "plan", wall_map, "--connectivity", "4", "--json")
    assert code == 0 and json.loads(out)["length"] == pytest.approx(10)
    # corner cutting lets (4,2)->(5,3) and (5,3)->(4,4) pass the wall's end
    code, out, _ = run(capsys, "plan", wall_map, "--corner-cutting", "--json")
    assert code == 0 and json.loads(out)["length"] < WALL_OPTIMUM


def test_robot_radius_grows_obstacles(capsys, tmp_path):
    # one obstacle in the middle of an open 7x7 map, path along the diagonal
    rows = ["0 0 0 0 0 0 0"] * 7
    rows[3] = "0 0 0 1 0 0 0"
    path = write(tmp_path, "dot.txt", "\n".join(rows) + "\n")
    code, out, _ = run(capsys, "plan", path, "--json")
    free_length = json.loads(out)["length"]
    code, out, _ = run(capsys, "plan", path, "--robot-radius", "1", "--json")
    assert code == 0
    data = json.loads(out)
    assert data["length"] > free_length
    assert all(abs(r - 3) + abs(c - 3) > 1 for r, c in data["path"])


def test_algorithm_all_runs_every_planner(capsys, wall_map):
    code, out, err = run(capsys, "plan", wall_map, "--algorithm", "all", "--json", "--seed", "3")
    assert code == 0, err
    data = json.loads(out)
    assert [r["algorithm"] for r in data["results"]] == algorithm_names()
    assert data["start"] == [0, 0] and data["goal"] == [5, 5]
    for r in data["results"]:
        assert r["found"] and r["optimal_length"] == pytest.approx(WALL_OPTIMUM)
    code, out, _ = run(capsys, "plan", wall_map, "--algorithm", "all", "--seed", "3")
    rows = out.strip().splitlines()[1:]
    assert [row.split()[2] for row in rows] == algorithm_names()


def test_plot_writes_a_png(capsys, tmp_path, wall_map):
    from PIL import Image

    one = tmp_path / "one.png"
    code, out, err = run(capsys, "plan", wall_map, "--plot", one)
    assert code == 0 and err == ""
    assert one.read_bytes().startswith(PNG_SIGNATURE)
    two = tmp_path / "all.png"
    code, _, _ = run(capsys, "plan", wall_map, "--algorithm", "all", "--plot", two, "--seed", "1")
    assert code == 0
    # one panel per algorithm, side by side
    with Image.open(one) as a, Image.open(two) as b:
        assert b.width > a.width * (min(len(algorithm_names()), 4) - 0.5)


def test_plot_with_json_keeps_stdout_to_one_object(capsys, tmp_path, wall_map):
    code, out, _ = run(capsys, "plan", wall_map, "--json", "--plot", tmp_path / "p.png")
    assert code == 0 and json.loads(out)["found"] is True
    assert (tmp_path / "p.png").stat().st_size > 0


def test_bundled_map_name(capsys):
    code, out, err = run(capsys, "plan", "demo20", "--algorithm", "dijkstra", "--json")
    assert code == 0, err
    data = json.loads(out)
    assert data["found"] and data["goal"] == [19, 19] and data["map"] == "demo20"


# -- no path --------------------------------------------------------------------------
def test_unreachable_goal_exits_1_with_found_false(capsys, tmp_path):
    split = write(tmp_path, "split.txt", SPLIT_MAP)
    code, out, err = run(capsys, "plan", split, "--json")
    assert code == 1
    data = json.loads(out)
    assert data["found"] is False and data["path"] == [] and data["length"] is None
    assert data["optimal_length"] is None
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "no path" in lines[0] and "Traceback" not in err
    code, out, err = run(capsys, "plan", split)
    assert code == 1 and " no " in out and len(err.strip().splitlines()) == 1


# -- bad input: exit 2 and one line ---------------------------------------------------
GARBAGE_PNG = PNG_SIGNATURE + b"this is not an image at all" * 10

BAD_FILES = {
    # id: (file name, content or None for "do not create", extra args, words the message names)
    "file-not-found": ("missing.txt", None, [], ["missing.txt", "not found"]),
    "unknown-format": ("grid.xyz", "0 0\n0 0\n", [], ["grid.xyz"]),
    "ragged-rows": ("ragged.txt", "0 0 0\n0 0\n0 0 0\n", [], ["ragged.txt"]),
    "values-not-0-1": ("values.txt", "0 0 2\n0 0 0\n", [], ["values.txt"]),
    "start-outside": ("ok.txt", WALL_MAP, ["--start", "6,0"], ["start", "outside"]),
    "goal-outside": ("ok.txt", WALL_MAP, ["--goal", "0,-1"], ["goal", "outside"]),
    "start-in-obstacle": ("ok.txt", WALL_MAP, ["--start", "0,3"], ["start", "obstacle"]),
    "goal-in-obstacle": ("ok.txt", WALL_MAP, ["--goal", "4,3"], ["goal", "obstacle"]),
    "malformed-ros-yaml": ("room.yaml", "image: room.pgm\nresolution: [0.05\norigin: {", [], ["room.yaml"]),
    "malformed-map-header": ("bad.map", "type octile\nheight two\nwidth 2\nmap\n..\n..\n", [], ["bad.map"]),
    "unreadable-image": ("garbage.png", GARBAGE_PNG, [], ["garbage.png"]),
    "bad-start-syntax": ("ok.txt", WALL_MAP, ["--start", "3"], ["--start must be ROW,COL (two integers), got '3'"]),
    "bad-goal-syntax": ("ok.txt", WALL_MAP, ["--goal", "a,b"], ["--goal", "ROW,COL"]),
    "negative-robot-radius": ("ok.txt", WALL_MAP, ["--robot-radius", "-1"], ["radius", "-1"]),
    "unknown-algorithm": ("ok.txt", WALL_MAP, ["--algorithm", "nope"], ["--algorithm", "nope"]),
    "unwritable-plot": ("ok.txt", WALL_MAP, ["--plot", "{tmp}/no/such/dir/p.png"], ["cannot write plot"]),
    "plot-format": ("ok.txt", WALL_MAP, ["--plot", "{tmp}/p.xyz"], ["--plot", ".png"]),
}


@pytest.mark.parametrize("case", list(BAD_FILES), ids=list(BAD_FILES))
def test_bad_input_exits_2_with_one_line(capsys, tmp_path, case):
    name, content, extra, words = BAD_FILES[case]
    path = tmp_path / name
    if content is not None:
        write(tmp_path, name, content)
    extra = [a.replace("{tmp}", str(tmp_path)) for a in extra]
    code, out, err = run(capsys, "plan", path, *extra)
    assert code == 2
    assert out == ""
    assert "Traceback" not in err
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("antpath: error: ")
    for word in words:
        assert word.lower() in lines[0].lower(), lines[0]


def test_missing_map_argument_is_one_line(capsys):
    code, out, err = run(capsys, "plan")
    assert code == 2 and out == ""
    assert len(err.splitlines()) == 1 and err.startswith("antpath: error: ")


def test_help_explains_options_exit_codes_and_example(capsys):
    with pytest.raises(SystemExit) as stop:
        cli.main(["plan", "--help"])
    assert stop.value.code == 0
    out = capsys.readouterr().out
    for text in ("--start", "--goal", "--algorithm", "--seed", "--robot-radius-m", "--corner-cutting",
                 "--connectivity", "--json", "--plot", "exit codes", "example"):
        assert text in out
    for name in algorithm_names():
        assert name in out


def test_keyboard_interrupt_exits_130(capsys, monkeypatch, wall_map):
    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(cli, "plan", interrupted)
    code, out, err = run(capsys, "plan", wall_map)
    assert code == 130 and len(err.splitlines()) == 1 and "Traceback" not in err


def test_unexpected_bugs_are_not_swallowed(monkeypatch, wall_map):
    def broken(*args, **kwargs):
        raise RuntimeError("a bug")

    monkeypatch.setattr(cli, "plan", broken)
    with pytest.raises(RuntimeError, match="a bug"):
        cli.main(["plan", str(wall_map)])


def test_colony_options_reach_plan(capsys, wall_map):
    """Colony flags reach plan() as keywords: an exact planner refuses them by name."""
    code, out, err = run(capsys, "plan", wall_map, "--algorithm", "astar")
    assert code == 0
    code, out, err = run(capsys, "plan", wall_map, "--algorithm", "astar", "--ants", "5")
    assert code == 2 and "colony parameters" in err and "ants" in err and len(err.splitlines()) == 1


def test_colony_options_reach_the_colony(capsys, wall_map):
    code, out, err = run(capsys, "plan", wall_map, "--algorithm", "tiaco", "--ants", "3", "--iterations", "2",
                         "--seed", "1", "--json")
    assert code == 0
    payload = json.loads(out)
    assert payload["parameters"]["ants"] == 3 and len(payload["history"]["best"]) == 2


# -- the real entry point -------------------------------------------------------------
def test_python_dash_m_antpath(tmp_path, wall_map):
    ok = subprocess.run(
        [sys.executable, "-m", "antpath", "plan", str(wall_map), "--json"],
        capture_output=True, text=True, timeout=600,
    )
    assert ok.returncode == 0, ok.stderr
    assert json.loads(ok.stdout)["length"] == pytest.approx(WALL_OPTIMUM)
    assert ok.stderr == ""
    bad = subprocess.run(
        [sys.executable, "-m", "antpath", "plan", str(tmp_path / "missing.txt")],
        capture_output=True, text=True, timeout=600,
    )
    assert bad.returncode == 2 and bad.stdout == ""
    assert bad.stderr.startswith("antpath: error: ") and len(bad.stderr.splitlines()) == 1


def test_colony_run_reports_a_seed_that_reproduces_it(capsys, wall_map):
    from antpath.planner import colony_presets

    presets = list(colony_presets())
    if not presets:
        pytest.skip("no colony presets installed")
    name = "tiaco" if "tiaco" in presets else presets[0]
    code, out, _ = run(capsys, "plan", wall_map, "--algorithm", name, "--json")
    first = json.loads(out)
    assert code in (0, 1) and isinstance(first["seed"], int)
    code, out, _ = run(capsys, "plan", wall_map, "--algorithm", name, "--json", "--seed", first["seed"])
    again = json.loads(out)
    assert again["seed"] == first["seed"]
    assert again["path"] == first["path"] and again["length"] == first["length"]
