"""The campaign runner: same rows whatever the executor, resumable, kill-safe."""

from __future__ import annotations

import io
import subprocess
import sys
import time

import pytest

from antpath.experiments.campaign import (
    DASK_MISSING,
    CampaignError,
    Progress,
    RunSpec,
    comparable,
    read_rows,
    run_campaign,
    trim_partial_line,
)
from conftest import kill_group

SMALL = {"ants": 10, "iterations": 10}


def small_specs(n_seeds: int = 3) -> list[RunSpec]:
    return [
        RunSpec(m, a, seed=s, params=SMALL, tags={"scenario": "t"})
        for m in ("demo20", "demo30")
        for a in ("aco", "tiaco")
        for s in range(n_seeds)
    ]


def test_key_is_stable_and_order_free():
    a = RunSpec("demo20", "aco", seed=1, params={"rho": 0.5, "ants": 10}, tags={"x": "1"})
    b = RunSpec("demo20", "aco", seed=1, params={"ants": 10, "rho": 0.5}, tags={"x": "1"})
    assert a.key == b.key and a == b and hash(a) == hash(b)
    assert a.key == "demo20|corner|corner|aco|1|ants=10;rho=0.5|x=1"
    assert RunSpec("demo20", "aco", seed=2).key != RunSpec("demo20", "aco", seed=1).key
    assert RunSpec("demo20", "aco", seed=1, start=(0, 1)).key.split("|")[1] == "0,1"


def test_serial_rows_are_complete(tmp_path):
    specs = small_specs(2)
    summary = run_campaign(specs, tmp_path / "runs.csv", progress=False)
    rows = read_rows(tmp_path / "runs.csv")
    assert summary.ran == len(specs) == len(rows)
    assert [r["key"] for r in rows] == [s.key for s in specs]
    for row in rows:
        assert row["found"] == "True"
        assert float(row["length"]) >= float(row["optimal_length"]) - 1e-9
        assert row["ants"] == "10" and row["scenario"] == "t"
        assert row["best_so_far"].startswith("[") and row["path"].startswith("[[")


def test_parallel_rows_equal_serial_rows(tmp_path):
    specs = small_specs(3)
    run_campaign(specs, tmp_path / "serial.csv", progress=False)
    summary = run_campaign(specs, tmp_path / "parallel.csv", jobs=2, progress=False)
    assert summary.ran == len(specs)
    serial = comparable(read_rows(tmp_path / "serial.csv"))
    parallel = comparable(read_rows(tmp_path / "parallel.csv"))
    assert serial == parallel
    assert "seconds" not in serial[0] and "length" in serial[0]


def test_duplicate_specs_run_once(tmp_path):
    spec = RunSpec("demo20", "aco", seed=1, params=SMALL)
    summary = run_campaign([spec, spec, spec], tmp_path / "runs.csv", progress=False)
    assert summary.ran == 1 and len(read_rows(tmp_path / "runs.csv")) == 1


def test_existing_csv_is_never_silently_replaced(tmp_path):
    out = tmp_path / "runs.csv"
    specs = small_specs(1)
    run_campaign(specs, out, progress=False)
    before = out.read_bytes()
    with pytest.raises(CampaignError, match="already exists"):
        run_campaign(specs, out, progress=False)
    assert out.read_bytes() == before
    run_campaign(specs[:1], out, overwrite=True, progress=False)
    assert len(read_rows(out)) == 1


def test_resume_runs_only_what_is_missing(tmp_path):
    out = tmp_path / "runs.csv"
    specs = small_specs(3)
    run_campaign(specs[:5], out, progress=False)
    summary = run_campaign(specs, out, resume=True, progress=False)
    assert (summary.skipped, summary.ran) == (5, len(specs) - 5)
    keys = [r["key"] for r in read_rows(out)]
    assert sorted(keys) == sorted(s.key for s in specs)
    run_campaign(specs, tmp_path / "whole.csv", progress=False)
    assert comparable(read_rows(out)) == comparable(read_rows(tmp_path / "whole.csv"))


def test_resume_drops_a_half_written_row(tmp_path):
    out = tmp_path / "runs.csv"
    specs = small_specs(2)
    run_campaign(specs[:3], out, progress=False)
    data = out.read_bytes()
    last = data.rstrip(b"\n").rfind(b"\n") + 1
    out.write_bytes(data[: last + (len(data) - last) // 2])  # the third row cut in half
    assert len(read_rows(out)) == 2
    summary = run_campaign(specs, out, resume=True, progress=False)
    assert summary.trimmed_bytes > 0 and summary.skipped == 2
    rows = read_rows(out)
    assert sorted(r["key"] for r in rows) == sorted(s.key for s in specs)
    assert all(len(r) == len(rows[0]) and None not in r.values() for r in rows)


def test_trim_of_a_half_header(tmp_path):
    out = tmp_path / "runs.csv"
    out.write_bytes(b"key,map,alg")
    assert trim_partial_line(out) == 11 and out.read_bytes() == b""
    run_campaign(small_specs(1)[:2], out, resume=True, progress=False)
    assert len(read_rows(out)) == 2


KILL_SCRIPT = """
import sys
from antpath.experiments.campaign import RunSpec, run_campaign
specs = [RunSpec("demo30", "aco", seed=s, params={"ants": 20, "iterations": 30}) for s in range(400)]
run_campaign(specs, sys.argv[1], jobs=int(sys.argv[2]), resume=True, progress=False)
"""


@pytest.mark.parametrize("jobs", [1, 2])
def test_sigkill_then_resume_loses_and_duplicates_nothing(tmp_path, jobs):
    out = tmp_path / "runs.csv"
    proc = subprocess.Popen([sys.executable, "-c", KILL_SCRIPT, str(out), str(jobs)],
                            stderr=subprocess.PIPE, start_new_session=True)
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and proc.poll() is None:
            if out.exists() and out.read_bytes().count(b"\n") > 20:
                break
            time.sleep(0.01)
        assert proc.poll() is None, proc.stderr.read().decode()
    finally:
        kill_group(proc)  # the campaign and its workers, mid-run
        proc.stderr.close()
    written = len(read_rows(out))
    assert 20 <= written < 400
    specs = [RunSpec("demo30", "aco", seed=s, params={"ants": 20, "iterations": 30}) for s in range(400)]
    summary = run_campaign(specs, out, resume=True, progress=False, jobs=2)
    assert summary.skipped == written and summary.ran == 400 - written
    rows = read_rows(out)
    keys = [r["key"] for r in rows]
    assert len(keys) == len(set(keys)) == 400
    assert out.read_bytes().endswith(b"\n")
    assert all(r["found"] == "True" and r["best_so_far"].endswith("]") for r in rows)


class Clock:
    """A clock the test moves by hand (seconds)."""

    def __init__(self) -> None:
        self.now = 0.0

    def __call__(self) -> float:
        return self.now


def test_progress_off_a_terminal_writes_a_line_every_interval():
    stream, clock = io.StringIO(), Clock()
    bar = Progress(10, stream=stream, label="bench", interval=5.0, clock=clock)  # enabled by default
    for _ in range(10):
        clock.now += 2.0  # one run every 2 s: a line at 6 s (3 runs), 12 s, 18 s
        bar.advance()
    bar.close()
    lines = stream.getvalue().splitlines()
    assert lines == [
        "bench: 3/10 runs, 0.50 runs/s, 0:06 elapsed, 0:14 left",
        "bench: 6/10 runs, 0.50 runs/s, 0:12 elapsed, 0:08 left",
        "bench: 9/10 runs, 0.50 runs/s, 0:18 elapsed, 0:02 left",
        "bench: 10/10 runs done in 0:20",
    ]


def test_progress_is_quiet_when_short_or_disabled():
    short, clock = io.StringIO(), Clock()
    bar = Progress(4, stream=short, clock=clock)
    for _ in range(4):
        clock.now += 1.0  # 4 s in all: under the 5 s interval
        bar.advance()
    bar.close()
    assert short.getvalue() == ""
    off = io.StringIO()
    bar = Progress(4, stream=off, enabled=False, interval=0.0)
    bar.advance()
    bar.close()
    assert off.getvalue() == ""


class Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_on_a_terminal_is_a_labelled_bar():
    stream = Terminal()
    bar = Progress(4, stream=stream, label="reproduce: ablation", unit="runs")
    for _ in range(4):
        bar.advance()
    bar.close()
    last = stream.getvalue().replace("\r", "\n").strip().splitlines()[-1]
    assert last.startswith("reproduce: ablation:") and "4/4" in last and "runs/s" in last


def test_campaign_progress_carries_its_label(tmp_path, monkeypatch):
    terminal = Terminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    specs = small_specs(2)
    run_campaign(specs, tmp_path / "runs.csv", label="demo campaign")
    last = terminal.getvalue().replace("\r", "\n").strip().splitlines()[-1]
    assert last.startswith("demo campaign:") and f"{len(specs)}/{len(specs)}" in last


def test_missing_dask_is_one_clear_error(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "dask", None)
    monkeypatch.setitem(sys.modules, "dask.distributed", None)
    with pytest.raises(CampaignError) as err:
        run_campaign(small_specs(1), tmp_path / "runs.csv", scheduler="tcp://127.0.0.1:1", progress=False)
    assert str(err.value) == DASK_MISSING
    assert not (tmp_path / "runs.csv").exists()


def test_dask_rows_equal_local_rows(tmp_path, dask_client):
    specs = small_specs(2)
    run_campaign(specs, tmp_path / "local.csv", progress=False)
    summary = run_campaign(specs, tmp_path / "dask.csv", scheduler=dask_client, progress=False)
    assert summary.ran == len(specs)
    assert comparable(read_rows(tmp_path / "dask.csv")) == comparable(read_rows(tmp_path / "local.csv"))
