"""Outputs, campaigns and the command itself (issue 9): what a new user's trial found.

- ``CAMPAIGN_CASES``: one case per row of docs/errors.md, "Campaigns and the command";
- one campaign per output folder (an OS lock), duplicate rows dropped on resume;
- ``--jobs`` bounded by the cores and the runs, said on stderr;
- a closed stdout and a full disk;
- outputs never over an input or a file antpath did not write;
- ``plan()`` on array-likes, its yardstick, ``--resolution``, ROS numbers, TOML.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
import time
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest

import antpath
from antpath import exact
from antpath.errors import AntpathWarning, CampaignLocked, InvalidParameter, OutputExists
from antpath.experiments.campaign import (
    LOCK_NAME,
    RunSpec,
    available_cores,
    clamp_jobs,
    hold_folder,
    read_rows,
    run_campaign,
)
from antpath.grid import GridMap
from antpath.outputs import check_output, written_by_antpath
from conftest import assert_one_line_error, kill_group, run

DOCS = Path(__file__).resolve().parents[1] / "docs" / "errors.md"
SPECS = [RunSpec("demo20", "aco", seed=s, params={"ants": 5, "iterations": 3}) for s in range(4)]

#: a process that holds a folder's lock until killed (prints READY once it does)
HOLDER = textwrap.dedent("""
    import sys, time
    from antpath.experiments.campaign import hold_folder
    with hold_folder(sys.argv[1]):
        print("READY", flush=True)
        time.sleep(120)
""")


@pytest.fixture
def holder():
    """Start a process holding a folder; yields (folder, pid); killed at the end."""
    procs = []

    def start(folder: Path) -> int:
        proc = subprocess.Popen([sys.executable, "-c", HOLDER, str(folder)], stdout=subprocess.PIPE,
                                start_new_session=True, text=True)
        procs.append(proc)
        assert proc.stdout.readline().strip() == "READY"
        return proc.pid

    yield start
    for proc in procs:
        kill_group(proc)
        proc.stdout.close()


@dataclass
class CommandCase:
    """A bad campaign input: the command line ({tmp} is the test's folder) and what it names."""

    argv: list[str]
    words: list[str]
    files: dict[str, str] = field(default_factory=dict)
    held: str | None = None  # a folder another process holds


CAMPAIGN_CASES: dict[str, CommandCase] = {
    "campaign-out-is-a-file": CommandCase(["reproduce", "--quick", "--out", "{tmp}/notes.txt"],
                                          ["notes.txt is a file", "name a folder"], {"notes.txt": "mine"}),
    "campaign-out-under-a-file": CommandCase(["bench", "{tmp}/x.scen", "--out", "{tmp}/notes.txt/sub"],
                                             ["lies under", "notes.txt, which is a file"], {"notes.txt": "mine"}),
    "campaign-out-not-writable": CommandCase(["reproduce", "--quick", "--out", "/proc/antpath-test"],
                                             ["/proc/antpath-test cannot be written"]),
    "sweep-out-not-writable": CommandCase(["sweep", "--maps", "demo20", "--param", "beta=1", "--seeds", "1",
                                           "--out", "/proc/antpath-test"], ["/proc/antpath-test cannot be written"]),
    "tune-out-not-writable": CommandCase(["tune", "--trials", "1", "--out", "/sys/kernel"],
                                         ["/sys/kernel cannot be written"]),
    "campaign-folder-in-use": CommandCase(["reproduce", "--quick", "--maps", "demo20", "--out", "{tmp}/o"],
                                          ["o is in use by another antpath campaign", "PID {pid}"], held="o"),
    "campaign-report-not-antpaths": CommandCase(["reproduce", "--quick", "--out", "{tmp}/o"],
                                                ["report.md exists and antpath did not write it", "--force"],
                                                {"o/report.md": "my notes"}),
    "campaign-overwrite-not-a-campaign-csv": CommandCase(
        ["reproduce", "--quick", "--maps", "demo20", "--out", "{tmp}/o", "--overwrite"],
        ["o/runs.csv is not a campaign CSV antpath wrote", "move it"], {"o/runs.csv": "a,b\n1,2\n"}),
    "bench-budget-nan": CommandCase(["bench", "{tmp}/x.scen", "--budget-seconds", "nan"],
                                    ["--budget-seconds must be a positive number", "nan"]),
    "bench-budget-inf": CommandCase(["bench", "{tmp}/x.scen", "--budget-seconds", "inf"],
                                    ["--budget-seconds must be a positive number", "inf"]),
    "bench-budget-negative": CommandCase(["bench", "{tmp}/x.scen", "--budget-seconds", "-1"],
                                         ["--budget-seconds must be a positive number", "-1"]),
    "bench-jobs-negative": CommandCase(["bench", "{tmp}/x.scen", "--jobs", "-1"], ["--jobs must be >= 0"]),
    "bench-max-cells-negative": CommandCase(["bench", "{tmp}/x.scen", "--max-cells", "-5"],
                                            ["--max-cells must be >= 1", "-5"]),
    "campaign-seeds-too-many": CommandCase(["reproduce", "--quick", "--seeds", "100000000000", "--out", "{tmp}/o"],
                                           ["--seeds must be a whole number from 1 to 100,000"]),
    "sweep-seeds-too-many": CommandCase(["sweep", "--maps", "demo20", "--param", "beta=1", "--seeds", "1000000000",
                                         "--out", "{tmp}/o"], ["--seeds must be a whole number from 1 to 100,000"]),
    "cover-start-unicode-digits": CommandCase(["cover", "demo20", "--start", "\u0663,\u0664"],
                                              ["--start must be ROW,COL (two integers)"]),
    "cover-start-m-underscore": CommandCase(["cover", "demo20", "--start-m", "1_0,2"],
                                            ["--start-m must be X,Y (two numbers, metres)"]),
    "cover-radius-m-without-resolution": CommandCase(["cover", "{tmp}/t.txt", "--robot-radius-m", "0.3"],
                                                     ["a robot radius in metres needs the map's resolution",
                                                      "--resolution"], {"t.txt": "0 0\n0 0\n"}),
    "generate-rooms-unicode-digits": CommandCase(["generate", "floorplan", "--seed", "1", "--rooms", "\u0663",
                                                  "--out", "{tmp}/fp.yaml"], ["--rooms must be MIN,MAX"]),
}


@pytest.mark.parametrize("name", list(CAMPAIGN_CASES))
def test_bad_campaign_input_is_one_line_exit_2(capsys, tmp_path, holder, name):
    case = CAMPAIGN_CASES[name]
    for rel, text in case.files.items():
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / rel).write_text(text)
    pid = holder(tmp_path / case.held) if case.held else None
    argv = [a.replace("{tmp}", str(tmp_path)) for a in case.argv]
    code, out, err = run(capsys, *argv)
    assert_one_line_error(code, out, err, [w.replace("{pid}", str(pid)) for w in case.words])
    runs = tmp_path / "o" / "runs.csv"  # refused before any run, nothing replaced
    assert runs.read_text() == case.files["o/runs.csv"] if "o/runs.csv" in case.files else not runs.exists()


def test_every_campaign_case_is_a_row_of_docs_errors_md():
    text = DOCS.read_text()
    missing = [name for name in [*CAMPAIGN_CASES, "stdout-full", "campaign-disk-full"] if f"`{name}`" not in text]
    assert not missing, f"add these rows to docs/errors.md: {missing}"


# -- one campaign per folder ---------------------------------------------------------
def test_a_second_campaign_on_a_held_folder_is_refused_naming_the_pid(tmp_path, holder):
    pid = holder(tmp_path)
    with pytest.raises(CampaignLocked, match=f"PID {pid}"):
        run_campaign(SPECS, tmp_path / "runs.csv", progress=False)
    assert not (tmp_path / "runs.csv").exists()


def test_the_lock_is_reentrant_in_one_process_and_released_after(tmp_path):
    with hold_folder(tmp_path):
        summary = run_campaign(SPECS, tmp_path / "runs.csv", progress=False)  # same process: allowed
        assert summary.ran == 4
    assert "antpath" in (tmp_path / LOCK_NAME).read_text()
    assert written_by_antpath(tmp_path / LOCK_NAME)
    assert run_campaign(SPECS, tmp_path / "runs.csv", resume=True, progress=False).ran == 0


def test_two_reproduce_commands_on_one_folder_run_everything_once(tmp_path):
    out = tmp_path / "o"
    argv = [sys.executable, "-m", "antpath", "reproduce", "--quick", "--maps", "demo20", "--algorithms", "aco",
            "--seeds", "2", "--out", str(out), "--resume", "--no-progress"]
    first = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        deadline = time.monotonic() + 60
        while not (out / LOCK_NAME).exists() or not (out / LOCK_NAME).read_text().strip():
            assert time.monotonic() < deadline and first.poll() is None, first.communicate()
            time.sleep(0.02)
        second = subprocess.run(argv, capture_output=True, text=True, timeout=120)
        first_out, first_err = first.communicate(timeout=300)
    finally:
        kill_group(first)
    if first.returncode == 0 and second.returncode == 0:
        pytest.skip("the first campaign finished before the second started")  # pragma: no cover
    assert first.returncode == 0, first_err
    assert second.returncode == 2 and second.stdout == ""
    assert second.stderr.count("\n") == 1 and "in use by another antpath campaign" in second.stderr
    assert f"PID {first.pid}" in second.stderr and str(out) in second.stderr
    keys = [r["key"] for r in read_rows(out / "runs.csv")]
    assert len(keys) == len(set(keys)) == 2
    assert (out / "runs.csv").read_text().count("key,") == 1


def test_resume_drops_duplicate_rows_and_says_so(tmp_path):
    path = tmp_path / "runs.csv"
    run_campaign(SPECS[:2], path, progress=False)
    lines = path.read_text().splitlines(keepends=True)
    path.write_text("".join(lines + lines))  # what two campaigns writing at once left: two headers, rows twice
    with pytest.warns(AntpathWarning, match="dropped 3 duplicate lines"):
        summary = run_campaign(SPECS, path, resume=True, progress=False)
    assert summary.skipped == 2 and summary.ran == 2
    keys = [r["key"] for r in read_rows(path)]
    assert sorted(keys) == sorted(s.key for s in SPECS)
    assert path.read_text().count("key,") == 1


def test_resume_with_duplicates_is_one_warning_line_on_the_command(capsys, tmp_path):
    out = tmp_path / "o"
    argv = ["reproduce", "--quick", "--maps", "demo20", "--algorithms", "aco", "--seeds", "1", "--out", out,
            "--no-progress"]
    assert run(capsys, *argv)[0] == 0
    csv = out / "runs.csv"
    csv.write_text(csv.read_text() + csv.read_text().splitlines(keepends=True)[1])
    code, _, err = run(capsys, *argv, "--resume")
    assert code == 0
    assert [line for line in err.splitlines() if "duplicate" in line] == [
        f"antpath: warning: {csv}: dropped 1 duplicate line (a run key or the header written twice, by two "
        "campaigns on one folder); kept the first of each"]


# -- --jobs ----------------------------------------------------------------------------
def test_jobs_are_bounded_by_the_cores_and_the_runs():
    cores = available_cores()
    with pytest.warns(AntpathWarning, match=f"--jobs 100000: using {min(cores, 50)} worker process"):
        assert clamp_jobs(100000, 50) == min(cores, 50)
    with pytest.warns(AntpathWarning, match=r"using 1 worker process \(1 run to do\)"):
        assert clamp_jobs(4, 1) == 1
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert clamp_jobs(1, 10) == 1 and clamp_jobs(0, 1000) == min(cores, 1000)


def test_jobs_beside_a_scheduler_says_it_has_no_effect(tmp_path, dask_client):
    with pytest.warns(AntpathWarning, match="--jobs 2 has no effect with --scheduler"):
        run_campaign(SPECS[:1], tmp_path / "runs.csv", jobs=2, scheduler=dask_client, progress=False)


def test_jobs_clamp_is_one_line_on_stderr_for_campaign_commands(capsys, tmp_path):
    code, _, err = run(capsys, "reproduce", "--quick", "--maps", "demo20", "--algorithms", "aco", "--seeds", "1",
                       "--jobs", "100000", "--out", tmp_path, "--no-progress")
    assert code == 0
    clamped = [line for line in err.splitlines() if "--jobs" in line]
    assert clamped and all(line.startswith("antpath: warning: --jobs 100000: using ") for line in clamped)
    assert len(set(clamped)) == len(clamped)  # the same line is never said twice


# -- stdout ------------------------------------------------------------------------------
def test_closed_pipe_ends_quietly():
    proc = subprocess.Popen([sys.executable, "-m", "antpath", "plan", "demo30", "--algorithm", "all", "--json",
                             "--seed", "1", "--iterations", "2", "--ants", "5"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    proc.stdout.close()  # the reader is gone before the command writes (as `| head -c 0`)
    err = proc.stderr.read().decode()
    proc.stderr.close()
    assert proc.wait(timeout=120) == 141
    assert err == ""


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="no /dev/full")
def test_full_disk_on_stdout_is_one_line_exit_2():
    with open("/dev/full", "w") as full:
        proc = subprocess.run([sys.executable, "-m", "antpath", "plan", "demo30", "--json"], stdout=full,
                              stderr=subprocess.PIPE, text=True, timeout=120)
    assert proc.returncode == 2
    assert proc.stderr.splitlines() == [
        "antpath: error: cannot write the output: No space left on device; free some space or write elsewhere"]


# -- outputs ------------------------------------------------------------------------------
def test_plot_is_refused_over_the_ros_image_and_the_config(capsys, tmp_path):
    antpath.save_map(GridMap(np.zeros((4, 4), dtype=bool), resolution=0.05), tmp_path / "r.yaml")
    config = tmp_path / "c.svg"  # an odd name, but an input
    config.write_text("ants = 5\n")
    code, out, err = run(capsys, "plan", tmp_path / "r.yaml", "--algorithm", "aco", "--seed", "1",
                         "--config", config, "--plot", config, "--force")
    assert_one_line_error(code, out, err, ["is an input of this run"])
    # the image a YAML names is an input too, even when the figure format would take its extension
    with pytest.raises(OutputExists, match="is an input"):
        check_output(tmp_path / "r.pgm", "--plot", inputs=antpath.io.map_inputs(tmp_path / "r.yaml"), force=True)


@pytest.mark.parametrize("suffix", [".png", ".pdf", ".svg", ".gif", ".jpg", ".tif"])
def test_every_markable_figure_format_is_written_and_rewritten(capsys, tmp_path, suffix):
    figure = tmp_path / f"p{suffix}"
    for _ in range(2):  # a GIF figure was a ValueError traceback (metadata), a rerun was refused
        code, _, err = run(capsys, "plan", "demo20", "--plot", figure)
        assert code == 0 and err == "", err
    assert written_by_antpath(figure)


def test_figures_carry_the_mark_so_a_rerun_replaces_them(capsys, tmp_path):
    figure, gif = tmp_path / "p.png", tmp_path / "a.gif"
    for _ in range(2):
        code, _, err = run(capsys, "plan", "demo20", "--algorithm", "tiaco", "--seed", "1", "--iterations", "3",
                           "--plot", figure, "--animate", gif)
        assert code == 0, err
    assert written_by_antpath(figure) and written_by_antpath(gif)


def test_save_map_replaces_only_what_it_wrote_or_with_force(tmp_path):
    grid = GridMap(np.eye(3, dtype=bool), resolution=0.05)
    for name in ("m.png", "m.pgm", "m.yaml"):
        antpath.save_map(grid, tmp_path / name)
        antpath.save_map(grid, tmp_path / name)  # marked as antpath's map: replaced
    (tmp_path / "photo.png").write_bytes(b"\x89PNG a photo")
    with pytest.raises(OutputExists):
        antpath.save_map(grid, tmp_path / "photo.png")
    antpath.save_map(grid, tmp_path / "photo.png", force=True)
    np.testing.assert_array_equal(antpath.load_map(tmp_path / "photo.png").blocked, grid.blocked)


# -- plan(): array-likes, the yardstick ------------------------------------------------------
def test_plan_and_load_map_take_array_likes():
    rows = [[0, 0, 0], [1, 1, 0], [0, 0, 0]]
    for value in (rows, np.array(rows, dtype=bool), np.array(rows) * 7):  # True / nonzero = obstacle
        r = antpath.plan(value, algorithm="dijkstra")
        assert r.found and r.path[0] == (0, 0) and r.path[-1] == (2, 2)
        np.testing.assert_array_equal(antpath.load_map(value).blocked, np.array(rows, dtype=bool))
    with pytest.raises(InvalidParameter, match="load_map"):
        antpath.plan("demo20")  # a name: read it first


def test_exact_planners_are_their_own_optimum(monkeypatch):
    def no_dijkstra(*args, **kwargs):
        raise AssertionError("a whole-map Dijkstra ran for an A* plan")

    monkeypatch.setattr(exact, "dijkstra", no_dijkstra)
    r = antpath.plan(antpath.load_map("demo30"), algorithm="astar")
    assert r.found and r.optimal_length == r.length and r.optimum_seconds is None


def test_colony_yardstick_is_one_astar_and_optional(monkeypatch, capsys):
    grid = antpath.load_map("demo30")
    truth = antpath.plan(grid, algorithm="dijkstra")
    monkeypatch.setattr(exact, "dijkstra", lambda *a, **k: pytest.fail("Dijkstra ran as the yardstick"))
    r = antpath.plan(grid, algorithm="tiaco", seed=1, iterations=3)
    assert r.optimal_length == truth.length and r.optimum_seconds is not None and r.optimum_seconds >= 0
    quick = antpath.plan(grid, algorithm="tiaco", seed=1, iterations=3, optimum=False)
    assert quick.optimal_length is None and quick.gap is None and quick.optimum_seconds is None
    assert quick.length == r.length
    code, out, _ = run(capsys, "plan", "demo30", "--algorithm", "tiaco", "--seed", "1", "--iterations", "3", "--json")
    assert code == 0 and json.loads(out)["optimum_seconds"] >= 0
    code, out, _ = run(capsys, "plan", "demo30", "--algorithm", "tiaco", "--seed", "1", "--iterations", "3",
                       "--json", "--no-optimum")
    data = json.loads(out)
    assert code == 0 and data["optimal_length"] is None and data["optimum_seconds"] is None


def test_yardstick_of_an_unreachable_goal_does_not_search():
    blocked = np.zeros((50, 50), dtype=bool)
    blocked[:, 25] = True
    r = antpath.plan(blocked, algorithm="aco", seed=1, ants=3, iterations=2)
    assert not r.found and r.optimal_length is None and r.optimum_seconds is not None


def test_exact_memory_guard_uses_the_measured_bytes_per_cell():
    # benchmarks/exact_memory.py on a 2000x2000 map: Dijkstra 456, A* 310 (every cell explored)
    assert exact.BYTES_PER_CELL["dijkstra"] >= 456 and exact.BYTES_PER_CELL["astar"] >= 310


# -- maps: resolution, ROS numbers ----------------------------------------------------------
def test_resolution_makes_a_metric_radius_mean_something(capsys):
    by_cells = antpath.plan(antpath.load_map("demo20"), robot_radius=1.0)
    metric = antpath.plan(antpath.load_map("demo20", resolution=0.25), robot_radius_m=0.25)
    assert metric.length == by_cells.length
    code, out, _ = run(capsys, "plan", "demo20", "--resolution", "0.25", "--robot-radius-m", "0.25", "--json")
    assert code == 0 and json.loads(out)["length"] == by_cells.length


@pytest.mark.parametrize("text, value", [("5e-2", 0.05), ("5E-2", 0.05), (".05", 0.05), ("+0.05", 0.05),
                                         ("1e-1", 0.1), ("1", 1.0), ("0x1", 1.0)])
def test_ros_yaml_numbers_as_yaml_users_write_them(tmp_path, text, value):
    antpath.save_map(GridMap(np.zeros((2, 2), dtype=bool), resolution=1), tmp_path / "r.yaml")
    (tmp_path / "r.yaml").write_text(f"image: r.pgm\nresolution: {text}\norigin: [-1e1, +.5, 0]\n")
    grid = antpath.load_map(tmp_path / "r.yaml")
    assert grid.resolution == value and grid.origin == (-10.0, 0.5)


def test_unknown_as_free_without_unknown_cells_is_one_warning(capsys, tmp_path):
    antpath.save_map(GridMap(np.zeros((3, 3), dtype=bool), resolution=0.05), tmp_path / "r.yaml")
    code, _, err = run(capsys, "plan", tmp_path / "r.yaml", "--unknown-as-free")
    assert code == 0
    assert err.splitlines() == [f"antpath: warning: --unknown-as-free has no effect: {tmp_path / 'r.yaml'} "
                                "has no unknown cells"]


# -- TOML: one rule -----------------------------------------------------------------------------
def test_config_reads_top_level_keys_beside_a_colony_table(capsys, tmp_path):
    config = tmp_path / "c.toml"
    config.write_text("ants = 7\n[colony]\niterations = 4\n")
    code, out, err = run(capsys, "plan", "demo20", "--algorithm", "aco", "--seed", "1", "--config", config, "--json")
    assert code == 0, err
    parameters = json.loads(out)["parameters"]
    assert parameters["ants"] == 7 and parameters["iterations"] == 4  # the top-level key is not dropped


def test_a_robot_radius_under_one_cell_says_it_grows_nothing(capsys):
    code, out, err = run(capsys, "plan", "demo20", "--robot-radius", "0.4")
    assert code == 0 and out
    assert err.splitlines() == ["antpath: warning: a robot radius of 0.4 cells (under one cell) grows no obstacle: "
                                "cells are blocked whole; give at least 1 cell (or a finer --resolution)"]


def test_corner_cutting_under_connectivity_4_is_refused_by_the_command_and_a_warning_in_python():
    grid = GridMap(np.zeros((3, 3), dtype=bool))
    with pytest.warns(AntpathWarning, match="connectivity 4 has none"):
        r = antpath.plan(grid, connectivity=4, corner_cutting=True)
    assert r.length == 4  # straight moves only, as connectivity 4 says


def test_options_that_change_nothing_say_so(capsys, tmp_path):
    code, _, err = run(capsys, "plan", "demo20", "--algorithm", "astar", "--seed", "3")
    assert code == 0 and err.splitlines() == [
        "antpath: warning: --seed has no effect: astar is exact and draws nothing at random"]
    scen = tmp_path / "t.map.scen"
    (tmp_path / "t.map").write_text("type octile\nheight 3\nwidth 3\nmap\n...\n...\n...\n")
    scen.write_text("version 1\n0\tt.map\t3\t3\t0\t0\t2\t2\t2.82842712\n")
    code, _, err = run(capsys, "bench", scen, "--algorithms", "astar", "--budget-seconds", "1", "--seeds", "1",
                       "--out", tmp_path / "b")
    assert code == 0, err
    assert "antpath: warning: --budget-seconds has no effect: it concerns colonies" in err


def test_bench_specs_refuse_a_nan_budget():
    from antpath.experiments.bench.runs import bench_specs

    with pytest.raises(InvalidParameter, match="positive number of seconds, got nan"):
        bench_specs([], [], [0], budget_seconds=float("nan"))


def test_a_full_disk_during_a_campaign_is_one_line_naming_the_csv(capsys, tmp_path, monkeypatch):
    import errno

    import antpath.experiments.campaign as campaign

    def full(fd, data):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(campaign.os, "write", full)
    code, out, err = run(capsys, "reproduce", "--quick", "--maps", "demo20", "--algorithms", "aco", "--seeds", "1",
                         "--out", tmp_path, "--no-progress")
    assert_one_line_error(code, out, err, [f"cannot write {tmp_path / 'runs.csv'}", "No space left", "--resume"])


def test_the_word_antpath_alone_is_no_mark(tmp_path):
    notes = tmp_path / "report.md"
    notes.write_text("my notes: try antpath on the office map")
    assert not written_by_antpath(notes)
    with pytest.raises(OutputExists):
        check_output(notes, "--out")
    notes.write_text("Generated by `antpath reproduce --quick`.")
    assert written_by_antpath(notes)


def test_a_file_system_without_locks_runs_and_says_so(tmp_path, monkeypatch):
    import errno

    import antpath.experiments.campaign as campaign

    def no_locks(fd, operation):
        raise OSError(errno.ENOLCK, "No locks available")

    monkeypatch.setattr(campaign.fcntl, "flock", no_locks)
    with pytest.warns(AntpathWarning, match="cannot be locked .No locks available."):
        assert run_campaign(SPECS[:1], tmp_path / "runs.csv", progress=False).ran == 1
