"""`antpath reproduce` and `antpath bench` killed with SIGKILL mid-run, then resumed.

Each command runs in its own process group; once its CSV holds some rows the whole
group (the command and its workers) gets SIGKILL. Resuming must finish exactly the runs
that are missing: no finished run lost, none duplicated, no half-written row.
"""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

import numpy as np

import antpath
from antpath.cli import main
from antpath.experiments.campaign import read_rows
from antpath.grid import GridMap
from conftest import kill_group


def kill_when_rows(argv: list[str], csv: Path, rows: int) -> None:
    """Start ``python -m antpath ARGV``, SIGKILL its group once ``csv`` has ``rows`` lines."""
    proc = subprocess.Popen([sys.executable, "-m", "antpath", *argv], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, start_new_session=True)
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and proc.poll() is None:
            if csv.exists() and csv.read_bytes().count(b"\n") > rows:
                break
            time.sleep(0.005)
        assert proc.poll() is None, "the command ended before it could be killed: " + proc.stderr.read().decode()
    finally:
        kill_group(proc)
        proc.stderr.close()


def assert_complete(csv: Path, expected: int) -> None:
    rows = read_rows(csv)
    keys = [r["key"] for r in rows]
    assert len(keys) == len(set(keys)) == expected, "a run was lost or duplicated"
    assert csv.read_bytes().endswith(b"\n")
    header = csv.read_text().splitlines()[0].split(",")
    assert all(None not in r and None not in r.values() and len(r) == len(header) for r in rows), \
        "a half-written row survived"


def test_reproduce_survives_sigkill(tmp_path, capsys):
    out = tmp_path / "repro"
    argv = ["reproduce", "--maps", "demo20", "--algorithms", "aco,tiaco", "--seeds", "100",
            "--out", str(out), "--jobs", "2", "--no-progress"]
    kill_when_rows(argv, out / "runs.csv", 30)
    before = len(read_rows(out / "runs.csv"))
    assert 30 <= before < 200
    assert main(argv + ["--resume"]) == 0
    assert "kept from before" in capsys.readouterr().out
    assert_complete(out / "runs.csv", 2 * 100)
    assert_complete(out / "ablation.csv", len(read_rows(out / "ablation.csv")))
    assert (out / "report.md").exists()


def test_bench_survives_sigkill(tmp_path, capsys):
    # a small MovingAI map and scenario file of our own, with the optima Dijkstra gives
    rng = np.random.default_rng(3)
    blocked = rng.random((24, 24)) < 0.15
    free = np.argwhere(~blocked)
    grid = GridMap(blocked)
    lines = ["type octile", "height 24", "width 24", "map"]
    lines += ["".join("@" if b else "." for b in row) for row in blocked]
    (tmp_path / "r24.map").write_text("\n".join(lines) + "\n")
    scen = ["version 1"]
    for bucket in range(6):
        (sr, sc), (gr, gc) = free[rng.integers(len(free))], free[rng.integers(len(free))]
        r = antpath.plan(grid, (int(sr), int(sc)), (int(gr), int(gc)), algorithm="dijkstra")
        if not r.found:
            continue
        scen.append(f"{bucket}\tr24.map\t24\t24\t{sc}\t{sr}\t{gc}\t{gr}\t{r.length:.8f}")
    (tmp_path / "r24.map.scen").write_text("\n".join(scen) + "\n")
    problems = len(scen) - 1
    out = tmp_path / "bench"
    argv = ["bench", str(tmp_path / "r24.map.scen"), "--algorithms", "aco", "--seeds", "60",
            "--out", str(out), "--jobs", "2"]
    kill_when_rows(argv, out / "bench.csv", 30)
    before = len(read_rows(out / "bench.csv"))
    assert 30 <= before < problems * 60
    assert main(argv + ["--resume"]) == 0
    capsys.readouterr()
    assert_complete(out / "bench.csv", problems * 60)
    assert (out / "bench.md").exists()
