"""`antpath cover-bench`: tiny campaigns over generated plans; resume after SIGKILL, the lock, bad input, dask."""

from __future__ import annotations

import json
import shlex
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from antpath.experiments.campaign import read_rows
from antpath.experiments.cover_bench import comparable, cover_bench, run_cover_campaign
from antpath.experiments.cover_bench.maps import CoverMap, generate_maps
from antpath.experiments.cover_bench.report import reproduce_command
from antpath.experiments.cover_bench.runs import cover_specs
from antpath.grid import GridMap
from antpath.io import save_map
from conftest import assert_one_line_error, kill_group, run

#: small plans: 5 x 4 m, one or two rooms (a run takes a fraction of a second)
TINY = ["--plan-size", "5,4", "--plan-rooms", "1,2", "--no-progress"]


@pytest.fixture(scope="module")
def campaign(tmp_path_factory):
    """Two generated plans, two radii, two orderings, their rooms scored too: the finished campaign."""
    out = tmp_path_factory.mktemp("cb") / "out"
    return cover_bench(out=out, generate=2, seed=3, size_m=(5.0, 4.0), plan_rooms=(1, 2), radii_m=[0.2, 0.3],
                       orders=["aco", "nn2opt"], room_labels=["auto"], progress=False)


def test_one_row_per_run_with_every_metric_and_stage(campaign):
    rows = campaign.rows
    whole = [r for r in rows if r["room"] == ""]
    assert len(whole) == 2 * 2 * 2
    assert {(r["map_label"], r["method"], r["radius_m"]) for r in whole} == {
        (f"maps/plan_{s}", m, str(r)) for s in (3, 4) for m in ("aco", "nn2opt") for r in (0.2, 0.3)}
    assert all(r["status"] == "ok" for r in rows)
    for r in rows:
        stages = json.loads(r["stage_seconds"])
        assert stages and all(r[f"stage_{k}"] == repr(v) or float(r[f"stage_{k}"]) == v for k, v in stages.items())
        # length ratio = length / (sweepable area / tool width)
        assert float(r["length_ratio"]) == pytest.approx(
            float(r["length_m"]) * float(r["tool_width_m"]) / float(r["sweepable_m2"]))
        assert 0.9 < float(r["coverage"]) <= 1.0 and r["yardstick_cost"] == ""
    rooms = [r for r in rows if r["room"] != ""]
    assert rooms and {r["labels"] for r in rooms} == {str(campaign.maps[0].labels), str(campaign.maps[1].labels)}


def test_report_and_figure(campaign):
    text = campaign.report.read_text()
    for section in ("## Summary", "## Orderings head to head", "## Per-room evaluation", "## Worst runs", "## Per map"):
        assert section in text
    assert "maps/plan_3 | 0.2 |" in text
    assert campaign.figure.read_bytes()[:4] == b"\x89PNG"


def test_generated_plans_are_reproducible_from_n_and_seed(campaign, tmp_path):
    folder = campaign.csv.parent / "maps"
    again = generate_maps(1, 4, tmp_path, size_m=(5.0, 4.0), rooms=(1, 2))  # plan 4 of (2, 3) is plan 4 of (1, 4)
    for suffix in (".yaml", ".pgm"):
        assert again[0].with_suffix(suffix).read_bytes().replace(str(tmp_path).encode(), b"") == \
            (folder / f"plan_4{suffix}").read_bytes().replace(str(folder).encode(), b"")
    assert (tmp_path / "plan_4_rooms.png").read_bytes() == (folder / "plan_4_rooms.png").read_bytes()


def test_the_worst_runs_command_plans_the_same_run(campaign, capsys):
    row = min((r for r in campaign.rows if r["room"] == ""), key=lambda r: float(r["coverage"]))
    words = shlex.split(reproduce_command(row))
    assert words[:2] == ["antpath", "cover"]
    code, out, _ = run(capsys, *words[1:], "--json")
    assert code == 0
    result = json.loads(out)
    assert result["coverage"] == float(row["coverage"]) and result["length_m"] == float(row["length_m"])


def test_resume_after_sigkill_loses_and_doubles_nothing(tmp_path, capsys):
    out = tmp_path / "out"
    argv = ["cover-bench", "--generate", "3", "--seed", "0", *TINY, "--radius-m", "0.2,0.3", "--order", "aco,nn2opt",
            "--seeds", "2", "--jobs", "2", "--out", str(out)]
    csv = out / "runs.csv"
    proc = subprocess.Popen([sys.executable, "-m", "antpath", *argv], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, start_new_session=True)
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and proc.poll() is None:
            if csv.exists() and csv.read_bytes().count(b"\n") > 4:
                break
            time.sleep(0.005)
        assert proc.poll() is None, "the campaign ended before it was killed: " + proc.stderr.read().decode()
    finally:
        kill_group(proc)
        proc.stderr.close()
    before = len(read_rows(csv))
    assert 4 <= before < 24
    code, stdout, _ = run(capsys, *argv, "--resume")
    assert code == 0 and f"{24 - before} run now in " in stdout and f" s, {before} kept from before" in stdout
    rows = read_rows(csv)
    keys = [r["key"] for r in rows]
    assert len(keys) == len(set(keys)) == 24
    # the same rows as one uninterrupted serial campaign
    fresh = tmp_path / "fresh"
    code, _, _ = run(capsys, *argv[:-4], "--jobs", "1", "--out", str(fresh))
    assert code == 0
    assert comparable(rows) == comparable(read_rows(fresh / "runs.csv"))


def test_a_folder_in_use_is_refused(tmp_path, capsys):
    out = tmp_path / "out"
    holder = subprocess.Popen(
        [sys.executable, "-c", "import sys, time; from antpath.experiments.campaign import hold_folder\n"
         f"with hold_folder({str(out)!r}):\n    print('held', flush=True); time.sleep(60)"],
        stdout=subprocess.PIPE, start_new_session=True)
    try:
        assert holder.stdout.readline().strip() == b"held"
        code, out_text, err = run(capsys, "cover-bench", "--generate", "1", *TINY, "--out", str(out))
        line = assert_one_line_error(code, out_text, err, ["in use by another antpath campaign", "PID"])
        assert str(holder.pid) in line
        assert not (out / "runs.csv").exists() and not (out / "maps").exists()
    finally:
        kill_group(holder)
        holder.stdout.close()


def test_a_failed_run_is_a_row_and_the_campaign_goes_on(tmp_path):
    narrow = np.ones((9, 30), bool)
    narrow[3:6, 1:29] = False  # a 3-cell corridor: no admissible cell for a 0.3 m radius at 0.05 m
    save_map(GridMap(narrow), tmp_path / "narrow.npy")
    plan = generate_maps(1, 0, tmp_path / "maps", size_m=(5.0, 4.0), rooms=(1, 2))[0]
    maps = [CoverMap(str(tmp_path / "narrow.npy"), "narrow", resolution=0.05), CoverMap(str(plan), "plan_0")]
    summary = run_cover_campaign(cover_specs(maps, radii_m=[0.3], orders=["nn2opt"], seeds=[0]),
                                 tmp_path / "o" / "runs.csv", progress=False)
    assert summary.ran == 2
    rows = {r["map_label"]: r for r in read_rows(tmp_path / "o" / "runs.csv")}
    assert rows["narrow"]["status"] == "NothingAdmissible" and "no admissible cell" in rows["narrow"]["error"]
    assert rows["plan_0"]["status"] == "ok" and rows["plan_0"]["stage_space"] != ""  # the header has the stages


def test_the_planners_warnings_go_into_the_row_not_onto_stderr(tmp_path, monkeypatch, capsys):
    import warnings

    import antpath.coverage
    from antpath.errors import AntpathWarning

    real = antpath.coverage.cover

    def warning_cover(grid, **options):
        warnings.warn("the robot cannot enter\n1 area", AntpathWarning, stacklevel=2)
        warnings.warn("the robot cannot enter\n1 area", AntpathWarning, stacklevel=2)  # said once in the row
        return real(grid, **options)

    monkeypatch.setattr(antpath.coverage, "cover", warning_cover)
    plan = generate_maps(1, 0, tmp_path / "maps", size_m=(5.0, 4.0), rooms=(1, 2))[0]
    specs = cover_specs([CoverMap(str(plan), "plan_0")], radii_m=[0.3], orders=["nn2opt"], seeds=[0])
    run_cover_campaign(specs, tmp_path / "o" / "runs.csv", progress=False)
    assert [r["warnings"] for r in read_rows(tmp_path / "o" / "runs.csv")] == ["the robot cannot enter 1 area"]
    assert "warning" not in capsys.readouterr().err


def test_two_workers_after_a_cover_in_this_process(tmp_path):
    # a cover in this process loads GNU OpenMP (its transit kernel runs threads); a worker forked
    # from here would be killed at its first threaded kernel: the pool starts them from a fresh server
    import antpath

    plans = generate_maps(2, 0, tmp_path / "maps", size_m=(5.0, 4.0), rooms=(1, 2))
    antpath.cover(antpath.load_map(plans[0]), robot_radius_m=0.3, order="nn2opt", yardstick=False)
    specs = cover_specs([CoverMap(str(p), p.stem) for p in plans], radii_m=[0.3], orders=["nn2opt"], seeds=[0])
    summary = run_cover_campaign(specs, tmp_path / "o" / "runs.csv", jobs=2, progress=False)
    assert summary.ran == 2
    assert [r["status"] for r in read_rows(tmp_path / "o" / "runs.csv")] == ["ok", "ok"]


def test_dask_rows_equal_local_rows(tmp_path, dask_client):
    maps = [CoverMap(str(p), p.stem) for p in generate_maps(2, 0, tmp_path / "maps", size_m=(5.0, 4.0), rooms=(1, 2))]
    specs = cover_specs(maps, radii_m=[0.3], orders=["aco", "nn2opt"], seeds=[0])
    run_cover_campaign(specs, tmp_path / "local" / "runs.csv", progress=False)
    summary = run_cover_campaign(specs, tmp_path / "dask" / "runs.csv", scheduler=dask_client, progress=False)
    assert summary.ran == 4
    assert comparable(read_rows(tmp_path / "dask" / "runs.csv")) == comparable(read_rows(tmp_path / "local" / "runs.csv"))


# -- bad input: one line, exit 2, nothing written ------------------------------------
def _closed_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]  # closed again when the block ends: nothing listens there


@pytest.fixture
def silent_port():
    """A port on 127.0.0.1 that accepts connections and never says a word (not a dask scheduler)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen(4)
        yield s.getsockname()[1]


def bad_inputs(tmp_path: Path, silent: int = 0) -> dict[str, tuple[list, list[str]]]:
    (tmp_path / "empty").mkdir(exist_ok=True)
    Image.fromarray(np.full((20, 30), 255, np.uint8)).save(tmp_path / "plain.png")
    np.save(tmp_path / "plain_rooms.npy", np.ones((5, 5), np.int64))
    return {
        "cover-bench-empty-folder": ([str(tmp_path / "empty")], ["holds no map", "--generate"]),
        "cover-bench-no-resolution": ([str(tmp_path / "plain.png"), "--radius-m", "0.15"],
                                      ["--radius-m needs the map's resolution", "plain.png", "--resolution"]),
        "cover-bench-labels-shape": ([str(tmp_path / "plain.png"), "--resolution", "0.05", "--room-labels", "auto"],
                                     ["are 5x5 but the map", "20x30"]),
        "cover-bench-scheduler-refused": (["--generate", "1", "--scheduler", f"tcp://127.0.0.1:{_closed_port()}"],
                                          ["cannot reach the dask scheduler", "connection refused", "dask scheduler"]),
        "cover-bench-scheduler-silent": (["--generate", "1", "--scheduler", f"tcp://127.0.0.1:{silent}"],
                                         ["cannot reach the dask scheduler", "no answer within"]),
        "cover-bench-no-maps": ([], ["give the maps", "--generate"]),
        "cover-bench-radius": (["--generate", "1", "--radius-m", "0.15,-1"], ["--radius-m takes positive numbers"]),
        "cover-bench-order": (["--generate", "1", "--order", "greedy"], ["unknown ordering 'greedy'"]),
    }


@pytest.mark.parametrize("case", [
    "cover-bench-empty-folder", "cover-bench-no-resolution", "cover-bench-labels-shape", "cover-bench-scheduler-refused",
    "cover-bench-scheduler-silent", "cover-bench-no-maps", "cover-bench-radius", "cover-bench-order"])
def test_bad_input_is_one_line_exit_2_and_touches_nothing(tmp_path, capsys, silent_port, case):
    argv, words = bad_inputs(tmp_path, silent_port)[case]
    out = tmp_path / "out"
    code, stdout, err = run(capsys, "cover-bench", *argv, *TINY, "--out", str(out))
    assert_one_line_error(code, stdout, err, words)
    assert not out.exists()


def test_every_bad_input_is_a_row_of_docs_errors_md(tmp_path):
    text = (Path(__file__).resolve().parents[1] / "docs" / "errors.md").read_text()
    for case in bad_inputs(tmp_path):
        assert f"| `{case}` |" in text, case
