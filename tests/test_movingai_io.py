"""MovingAI .map / .scen: the scenario parser, x = column, and (when present) real benchmark files."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from antpath.errors import InvalidMap, MapNotFound
from antpath.exact import dijkstra
from antpath.io import load_map
from antpath.io.movingai import Scenario, load_movingai_map, read_scen, scen_map_path

#: the shared benchmark folder beside the checkout (never copied into the project)
BENCHMARKS = Path(__file__).resolve().parents[1].parent / "shared" / "benchmarks"
MOVINGAI = BENCHMARKS / "movingai"

SMALL_MAP = "type octile\nheight 3\nwidth 4\nmap\n....\n.@@.\n.T.G\n"


def write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


def test_scen_with_tabs_and_version_line(tmp_path):
    path = write(
        tmp_path / "a.map.scen",
        "version 1\n0\ta.map\t4\t3\t0\t0\t3\t2\t3.82842712\n1\ta.map\t4\t3\t3\t0\t0\t2\t3.82842712\n",
    )
    scenarios = read_scen(path)
    assert scenarios[0] == Scenario(0, "a.map", 4, 3, (0, 0), (2, 3), 3.82842712, 8)
    # x is the column, y the row: start (x=3, y=0) is row 0, col 3
    assert scenarios[1].start == (0, 3) and scenarios[1].goal == (2, 0)
    assert scenarios[1].bucket == 1 and scenarios[1].width == 4 and scenarios[1].height == 3


def test_scen_with_spaces_blank_lines_and_version_1_0(tmp_path):
    path = write(
        tmp_path / "b.scen",
        "version 1.0\n\n0   b.map  10 20   1 2  3 4   5.5\n\n2 b.map 10 20 9 19 0 0 12\n\n",
    )
    first, second = read_scen(path)
    assert first.start == (2, 1) and first.goal == (4, 3)
    assert first.optimal == 5.5 and first.decimals == 1
    assert second.goal == (0, 0) and second.optimal == 12.0 and second.decimals == 0


def test_scen_without_version_line(tmp_path):
    path = write(tmp_path / "c.scen", "0\tc.map\t5\t5\t0\t1\t2\t3\t2.41421\n")
    (scenario,) = read_scen(path)
    assert scenario.start == (1, 0)


def test_older_six_significant_digit_files_report_their_decimals(tmp_path):
    path = write(
        tmp_path / "old.scen",
        "version 1\n0\tmaps/dao/old.map\t50\t34\t10\t10\t11\t13\t3.41421\n"
        "5\tmaps/dao/old.map\t50\t34\t1\t2\t30\t20\t41.2132\n",
    )
    small, large = read_scen(path)
    assert small.decimals == 5 and large.decimals == 4
    assert abs(small.optimal - (2 + math.sqrt(2))) < 10.0 ** -small.decimals
    assert large.optimal == 41.2132


def test_scenario_is_immutable(tmp_path):
    (scenario,) = read_scen(write(tmp_path / "d.scen", "0 d.map 2 2 0 0 1 1 1.41421356\n"))
    with pytest.raises(AttributeError):
        scenario.bucket = 3  # type: ignore[misc]


@pytest.mark.parametrize(
    "line, words",
    [
        ("0\ta.map\t4\t3\t0\t0\t3\t2\n", "8 fields, expected 9"),
        ("0\ta.map\t4\t3\tx\t0\t3\t2\t1.0\n", "integers"),
        ("0\ta.map\t4\t3\t0\t0\t3\t2\tfar\n", "integers"),
    ],
)
def test_bad_scen_lines_name_file_and_line(tmp_path, line, words):
    path = write(tmp_path / "bad.scen", "version 1\n\n" + line)
    with pytest.raises(InvalidMap, match=words) as exc:
        read_scen(path)
    assert "bad.scen line 3" in str(exc.value) and "\n" not in str(exc.value)


def test_scen_binary_or_missing(tmp_path):
    (tmp_path / "bin.scen").write_bytes(b"\xff\xfe\x00\x01")
    with pytest.raises(InvalidMap, match="bin.scen"):
        read_scen(tmp_path / "bin.scen")
    with pytest.raises(MapNotFound, match="gone.scen"):
        read_scen(tmp_path / "gone.scen")


def test_load_movingai_map_shape_and_terrain(tmp_path):
    path = write(tmp_path / "small.map", SMALL_MAP)
    grid = load_movingai_map(path)
    assert grid.shape == (3, 4) and grid.name == "small.map"
    assert grid.blocked.astype(int).tolist() == [[0, 0, 0, 0], [0, 1, 1, 0], [0, 1, 0, 0]]
    np.testing.assert_array_equal(load_map(path).blocked, grid.blocked)


def test_scen_map_path_same_folder_and_basename(tmp_path):
    write(tmp_path / "small.map", SMALL_MAP)
    scen = write(
        tmp_path / "small.map.scen",
        "version 1\n0\tsmall.map\t4\t3\t0\t0\t3\t2\t3.82842712\n0\tmaps/dao/small.map\t4\t3\t0\t0\t3\t2\t3.82842712\n",
    )
    direct, nested = read_scen(scen)
    assert scen_map_path(scen, direct) == tmp_path / "small.map"
    assert scen_map_path(scen, nested) == tmp_path / "small.map"


def test_scen_map_path_missing_map(tmp_path):
    scen = write(tmp_path / "x.scen", "0\tnowhere.map\t4\t3\t0\t0\t3\t2\t3.8\n")
    (scenario,) = read_scen(scen)
    with pytest.raises(MapNotFound, match="nowhere.map") as exc:
        scen_map_path(scen, scenario)
    assert "\n" not in str(exc.value)


def test_scenario_optimum_matches_dijkstra_on_a_tiny_map(tmp_path):
    write(tmp_path / "small.map", SMALL_MAP)
    scen = write(tmp_path / "small.map.scen", "version 1\n0\tsmall.map\t4\t3\t0\t0\t3\t2\t5.00000000\n")
    (scenario,) = read_scen(scen)
    grid = load_movingai_map(scen_map_path(scen, scenario))
    # (0,0) -> (2,3): the wall at (1,1)-(1,2) forbids cutting its corner, so it is
    # three steps east along row 0 and two south: 5, not 3 + sqrt(2)
    result = dijkstra(grid, scenario.start, scenario.goal)
    assert abs(result.length - scenario.optimal) < 10.0 ** -scenario.decimals


# -- real benchmark files, read in place from ../shared/benchmarks ---------------------
def require_benchmarks() -> Path:
    if not MOVINGAI.is_dir():
        pytest.skip("../shared/benchmarks not found beside the checkout")
    return MOVINGAI


@pytest.mark.parametrize(
    "relative, shape",
    [("dao/arena.map", (49, 49)), ("mapf/empty-32-32.map", (32, 32)), ("dao/den009d.map", (34, 50))],
)
def test_real_maps_have_their_header_shape(relative, shape):
    path = require_benchmarks() / relative
    grid = load_map(path)
    assert grid.shape == shape
    assert grid.name == path.name


def test_empty_32_32_is_all_free():
    grid = load_map(require_benchmarks() / "mapf" / "empty-32-32.map")
    assert not grid.blocked.any()


@pytest.mark.parametrize(
    "scen",
    ["dao/arena.map.scen", "dao/den009d.map.scen", "mapf/empty-32-32-even-1.scen", "mapf/room-32-32-4-random-1.scen"],
)
def test_real_scenarios_start_and_goal_are_free_and_optima_match(scen):
    path = require_benchmarks() / scen
    scenarios = read_scen(path)
    assert len(scenarios) > 10
    grid = load_movingai_map(scen_map_path(path, scenarios[0]))
    for s in scenarios:
        assert (s.height, s.width) == grid.shape
        assert grid.is_free(s.start), f"{scen}: start {s.start} of bucket {s.bucket} is blocked"
        assert grid.is_free(s.goal), f"{scen}: goal {s.goal} of bucket {s.bucket} is blocked"
    # a few optima under the benchmark's rule (8-connected, no corner cutting)
    for s in scenarios[:: max(1, len(scenarios) // 5)]:
        result = dijkstra(grid, s.start, s.goal)
        assert abs(result.length - s.optimal) <= 1.5 * 10.0 ** -s.decimals, (scen, s)
