"""Battery sorties: every sortie within the battery, the plan cut into consecutive pieces, the optimised cut."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from antpath.coverage.planner import cover
from antpath.coverage.sorties import plan_sorties
from antpath.coverage.validate import validate_cover_path
from antpath.errors import InvalidParameter
from antpath.grid import GridMap
from conftest import assert_one_line_error, run


@pytest.fixture(scope="module")
def hall():
    blocked = np.zeros((40, 120), bool)
    blocked[15:25, 40:45] = True
    grid = GridMap(blocked, resolution=0.05, name="hall")
    return grid, cover(grid, (3, 3), robot_radius_m=0.15, order="nn2opt", yardstick=False)


@pytest.mark.parametrize("budget", [dict(budget_m=20.0), dict(budget_s=150.0, charge_s=300.0)])
def test_every_sortie_fits_the_battery_less_the_reserve_and_the_plan_is_cut_in_consecutive_pieces(hall, budget):
    grid, r = hall
    plan = plan_sorties(r, reserve=0.25, **budget)
    cap = (budget.get("budget_m") or budget["budget_s"]) * 0.75
    assert len(plan.sorties) >= 2
    for s in plan.sorties:
        assert (s.length_m if plan.unit == "m" else s.seconds) <= cap + 1e-9
        assert validate_cover_path(s.path, r.reachable, r.start, blocked=~r.free,
                                   radius=r.parameters["robot_radius_cells"]) == []
    assert plan.sorties[0].start == 0 and plan.sorties[-1].end == len(r.path) - 1
    assert all(a.end == b.start for a, b in zip(plan.sorties, plan.sorties[1:]))
    assert sum(s.coverage_gained for s in plan.sorties) == pytest.approx(r.coverage, abs=1e-9)
    assert plan.total_s <= plan.naive_total_s + 1e-6
    assert plan.total_s >= r.execution_s  # the dock trips cost time


def test_a_battery_too_small_names_the_smallest_that_works(hall):
    _, r = hall
    with pytest.raises(InvalidParameter, match="too small") as info:
        plan_sorties(r, budget_m=1.0)
    least = float(re.search(r"at least ([0-9.]+) m", str(info.value)).group(1))
    assert len(plan_sorties(r, budget_m=least + 0.1).sorties) >= 1


@pytest.mark.parametrize("kw, words", [
    (dict(), "one of them"), (dict(budget_m=10.0, budget_s=10.0), "one of them"),
    (dict(budget_m=0.0), "budget_m must be a finite number > 0"), (dict(budget_m=float("nan")), "budget_m"),
    (dict(budget_m=10.0, reserve=1.0), "reserve must be a fraction"), (dict(budget_s=10.0, charge_s=-1.0), "charge_s"),
])
def test_bad_battery_options(hall, kw, words):
    with pytest.raises(InvalidParameter, match=words):
        plan_sorties(hall[1], **kw)


def test_cover_battery_on_the_command_line(capsys, tmp_path):
    blocked = np.zeros((30, 80), bool)
    path = tmp_path / "hall.npy"
    np.save(path, blocked)
    code, out, err = run(capsys, "cover", path, "--resolution", "0.05", "--robot-radius-m", "0.15", "--battery-m", "15",
                         "--order", "nn2opt", "--no-yardstick", "--no-progress", "--json")
    assert code == 0, err
    sorties = json.loads(out)["sorties"]
    assert len(sorties["sorties"]) >= 2 and all(s["length_m"] <= 12.0 + 1e-9 for s in sorties["sorties"])
    code, out, err = run(capsys, "cover", path, "--resolution", "0.05", "--battery-m", "15", "--battery-s", "9",
                         "--no-progress")
    assert_one_line_error(code, out, err, ["--battery-m", "--battery-s", "one of them"])


def test_each_sortie_gets_its_own_pose_file_dock_to_dock(capsys, tmp_path):
    path = tmp_path / "hall.npy"
    np.save(path, np.zeros((30, 80), bool))
    poses = tmp_path / "plan.csv"
    code, out, err = run(capsys, "cover", path, "--resolution", "0.05", "--robot-radius-m", "0.15", "--battery-m", "15",
                         "--order", "nn2opt", "--no-yardstick", "--no-progress", "--poses", poses)
    assert code == 0, err
    files = sorted(tmp_path.glob("plan_sortie*.csv"))
    assert len(files) >= 2
    kinds = set()
    for f in files:
        rows = f.read_text().splitlines()[1:]
        rows = [r for r in rows if r and not r.startswith("#")]
        first, last = rows[0].split(",")[:2], rows[-1].split(",")[:2]
        assert first == last  # each sortie starts and ends at the dock
        kinds |= {r.split(",")[3] for r in rows}
    assert kinds == {"transit", "lane", "edge"}


def test_a_sortie_as_a_result_keeps_the_segment_kinds(hall):
    _, r = hall
    plan = plan_sorties(r, budget_m=20.0)
    for s in plan.sorties:
        view = s.as_result(r)
        assert view.segments[0].start == 0 and view.segments[-1].end == len(s.path) - 1
        assert all(a.end == b.start for a, b in zip(view.segments, view.segments[1:]))
