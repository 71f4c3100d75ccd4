"""``antpath bench``: sampling, map lookup, the published-optimum check, the time budget, the report.

The ``.scen`` parser itself is tested in test_movingai_io.py. Here tiny maps and
scenario files are written to tmp_path; one end-to-end run reads a real MovingAI file
from ../shared/benchmarks (skipped when it is absent).
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from antpath.errors import InvalidParameter, MapNotFound
from antpath.experiments.bench import (
    bench_specs,
    budget_iterations,
    collect,
    format_report,
    published_agrees,
    sample_per_bucket,
    summarize,
    variants,
)
from antpath.experiments.bench.report import disagreements, length_quarter
from antpath.experiments.bench.runs import PROBE_ITERATIONS
from antpath.experiments.bench.scenarios import parse_buckets, spread
from antpath.experiments.campaign import read_rows
from antpath.io.movingai import Scenario
from conftest import run

SQRT2 = math.sqrt(2.0)

# 4 rows x 5 columns, a wall in row 1 from column 1 to 3
TINY_MAP = "type octile\nheight 4\nwidth 5\nmap\n.....\n.@@@.\n.....\n.....\n"
# by hand (x = column, y = row): (0,0) -> (3,4) goes down the left side to (2,0), then
# 3 straight + 1 diagonal: 5 + sqrt 2; along the top it would be 7
TINY_OPTIMUM_A = 5 + SQRT2
# (0,0) -> (2,4): no diagonal can pass the wall's ends without cutting a corner: 6 straight
TINY_OPTIMUM_B = 6.0


def scen_line(bucket: int, map_name: str, start: tuple[int, int], goal: tuple[int, int], optimal: str) -> str:
    (sr, sc), (gr, gc) = start, goal
    return f"{bucket}\t{map_name}\t5\t4\t{sc}\t{sr}\t{gc}\t{gr}\t{optimal}"


def write_tiny(folder: Path, published_b: str = "6.00000000", map_field: str = "tiny.map") -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "tiny.map").write_text(TINY_MAP)
    scen = folder / "tiny.map.scen"
    scen.write_text("version 1\n" + "\n".join([
        scen_line(0, map_field, (0, 0), (3, 4), f"{TINY_OPTIMUM_A:.8f}"),
        scen_line(1, map_field, (0, 0), (2, 4), published_b),
    ]) + "\n")
    return scen


def fake_scenarios(bucket_sizes: dict[int, int]) -> list[Scenario]:
    return [Scenario(b, "m.map", 8, 8, (0, 0), (1, i % 8), 1.0 + i, 8)
            for b, n in bucket_sizes.items() for i in range(n)]


# -- sampling -------------------------------------------------------------------------
def test_k_per_bucket_spread_over_the_bucket_and_deterministic():
    scenarios = fake_scenarios({0: 10, 1: 10, 2: 3})
    picked = sample_per_bucket(scenarios, 2)
    per_bucket = {b: [i for i in picked if scenarios[i].bucket == b] for b in (0, 1, 2)}
    assert {b: len(v) for b, v in per_bucket.items()} == {0: 2, 1: 2, 2: 2}
    # centres of two halves of each bucket of 10, not its first two
    assert per_bucket[0] == [2, 7] and per_bucket[1] == [12, 17]
    assert sample_per_bucket(scenarios, 2) == picked
    assert sample_per_bucket(scenarios, 5)[:5] == [1, 3, 5, 7, 9]
    assert len(sample_per_bucket(scenarios, 50)) == len(scenarios)  # small buckets give all


def test_sampling_refuses_k_below_one():
    with pytest.raises(InvalidParameter, match="per-bucket"):
        sample_per_bucket(fake_scenarios({0: 3}), 0)


def test_spread_keeps_both_ends_and_one_means_the_hardest():
    assert spread(list(range(20)), 4) == [0, 6, 13, 19]
    assert spread(list(range(20)), 1) == [19]
    assert spread([1, 2], 5) == [1, 2]


def test_parse_buckets_ranges_and_errors():
    assert parse_buckets("0-2, 5") == {0, 1, 2, 5}
    assert parse_buckets(None) is None
    for bad in ("a", "3-1", "-2", ""):
        with pytest.raises(InvalidParameter, match="--buckets"):
            parse_buckets(bad)


def test_collect_filters_buckets_and_caps_per_file(tmp_path):
    scen = write_tiny(tmp_path)
    problems, notes = collect([scen], per_bucket=1, buckets=parse_buckets("1"))
    assert [(p.index, p.scenario.bucket) for p in problems] == [(1, 1)] and notes == []
    problems, _ = collect([scen], per_bucket=1, max_scenarios=1)
    assert [p.scenario.bucket for p in problems] == [1]  # the longest bucket is kept
    problems, notes = collect([scen], max_cells=10)
    assert problems == [] and "more than 10 cells" in notes[0]


# -- map lookup -----------------------------------------------------------------------
def test_map_is_resolved_beside_the_scen_file_even_with_a_folder_in_its_name(tmp_path):
    # HOG2's 2011 files name the map by the folder it was built in: maps/dao/tiny.map
    scen = write_tiny(tmp_path / "bench" / "dao", map_field="maps/dao/tiny.map")
    problems, _ = collect([tmp_path / "bench"])  # a folder: every .scen under it
    assert {p.map_path for p in problems} == {(tmp_path / "bench" / "dao" / "tiny.map").resolve()}
    assert {p.scen for p in problems} == {scen.resolve()}
    assert problems[0].map_label == "dao/tiny"


def test_missing_map_or_path_is_a_one_line_error(tmp_path, capsys):
    scen = write_tiny(tmp_path)
    (tmp_path / "tiny.map").unlink()
    code, _, err = run(capsys, "bench", scen, "--algorithms", "astar", "--out", tmp_path / "out")
    assert code == 2 and "tiny.map" in err and "not found" in err and len(err.strip().splitlines()) == 1
    with pytest.raises(MapNotFound):
        collect([tmp_path / "nowhere.scen"])
    code, _, err = run(capsys, "bench", tmp_path / "nowhere", "--out", tmp_path / "out")
    assert code == 2 and "nowhere" in err


# -- published vs exact ---------------------------------------------------------------
def test_tolerance_follows_the_printed_precision():
    # 8 decimals: anything past 1e-4 is a real difference
    assert published_agrees(6.0, 6.00005, 8) and not published_agrees(6.0, 6.0002, 8)
    # 6 significant digits (HOG2 2011): 123.457 printed for 123.4567 is a match ...
    assert published_agrees(123.457, 123.4567, 3)
    # ... but not with 8 decimals printed, and not a whole unit off in either case
    assert not published_agrees(123.457, 123.4567, 8)
    assert not published_agrees(124.457, 123.4567, 3)
    assert not published_agrees(6.0, None, 8)  # no path at all


def test_wrong_published_optimum_warns_on_stderr_and_tops_the_report(tmp_path, capsys):
    scen = write_tiny(tmp_path / "maps", published_b="6.50000000")
    out = tmp_path / "out"
    code, stdout, err = run(capsys, "bench", scen, "--algorithms", "astar", "--seeds", "2", "--out", out)
    assert code == 0
    warnings = [line for line in err.splitlines() if "warning" in line]
    # one line per disagreeing scenario (not per seed); the correct scenario is silent
    assert len(warnings) == 1
    assert "scenario 1" in warnings[0] and "6.5" in warnings[0] and "exact optimum is 6" in warnings[0]
    report = (out / "bench.md").read_text()
    warning_at = report.index("WARNING: 1 of 2 published optima disagree")
    assert warning_at < report.index("## All maps")
    rows = read_rows(out / "bench.csv")
    by_index = {r["scen_index"]: r for r in rows}
    assert by_index["1"]["published_agrees"] == "False" and by_index["0"]["published_agrees"] == "True"
    # the gap is to our exact optimum, not the published one
    assert float(by_index["1"]["optimal_length"]) == pytest.approx(TINY_OPTIMUM_B)
    assert float(by_index["0"]["optimal_length"]) == pytest.approx(TINY_OPTIMUM_A)
    assert all(float(r["gap"]) == 0.0 for r in rows)


def test_agreeing_optima_give_no_warning(tmp_path, capsys):
    scen = write_tiny(tmp_path)
    code, _, err = run(capsys, "bench", scen, "--algorithms", "astar", "--seeds", "1", "--out", tmp_path / "o")
    assert code == 0 and "warning" not in err
    assert "All 2 published optima agree" in (tmp_path / "o" / "bench.md").read_text()


# -- the time budget ------------------------------------------------------------------
def test_budget_iterations_fit_the_budget_within_the_cap():
    assert budget_iterations(0.01, 0.5, 80) == 50
    assert budget_iterations(0.01, 5.0, 80) == 80  # never more than asked for
    assert budget_iterations(1.0, 0.5, 80) == 1  # at least one iteration
    assert budget_iterations(0.0, 0.5, 80) == 80  # an unmeasurably fast probe
    with pytest.raises(InvalidParameter, match="budget"):
        budget_iterations(0.01, 0.0, 80)


def test_budgeted_specs_run_a_probe_and_carry_the_cap(tmp_path):
    problems, _ = collect([write_tiny(tmp_path)])
    specs = bench_specs(problems, variants(["astar", "tiaco"], colony_params={"iterations": 7}), [0],
                        budget_seconds=0.5)
    colony = [s for s in specs if s.algorithm == "tiaco"]
    exact = [s for s in specs if s.algorithm == "astar"]
    assert all(s.parameters["iterations"] == PROBE_ITERATIONS for s in colony)
    assert all(s.tag_dict["max_iterations"] == 7 and s.tag_dict["budget_seconds"] == 0.5 for s in colony)
    # the same tag names on every spec, empty where they do not apply: one CSV header
    assert all(s.tag_dict["budget_seconds"] == "" and s.parameters == {} for s in exact)
    assert {tuple(sorted(s.tag_dict)) for s in specs} == {tuple(sorted(colony[0].tag_dict))}


@pytest.mark.parametrize("budget, iterations", [("1e-9", 1), ("1000", 7)])
def test_budget_caps_the_iterations_recorded_in_the_row(tmp_path, capsys, budget, iterations):
    scen = write_tiny(tmp_path)
    out = tmp_path / "out"
    code, _, err = run(capsys, "bench", scen, "--algorithms", "tiaco", "--seeds", "1", "--ants", "5",
                       "--iterations", "7", "--budget-seconds", budget, "--out", out)
    assert code == 0, err
    rows = read_rows(out / "bench.csv")
    assert len(rows) == 2
    for r in rows:
        assert int(r["iterations"]) == iterations and int(r["iterations_run"]) == iterations
        assert r["max_iterations"] == "7" and float(r["probe_seconds"]) > 0
        assert len(r["best_so_far"].split(",")) == iterations
    # the probe is part of the spec, so a resumed campaign finds every run done
    code, stdout, _ = run(capsys, "bench", scen, "--algorithms", "tiaco", "--seeds", "1", "--ants", "5",
                          "--iterations", "7", "--budget-seconds", budget, "--out", out, "--resume")
    assert code == 0 and "0 run, 2 already" in stdout


# -- variants and the report ----------------------------------------------------------
def test_variants_plain_and_remedy_side_by_side():
    both = variants(["astar", "tiaco", "mmas"], remedy="both", colony_params={"ants": 9})
    assert [v.label for v in both] == ["astar", "tiaco", "tiaco+backtrack", "mmas", "mmas+backtrack"]
    assert both[0].params == {}  # exact planners take no colony parameters
    assert both[1].params == {"ants": 9, "backtrack": False}
    assert both[2].params == {"ants": 9, "backtrack": True}
    assert [v.label for v in variants(["aco"], colony_params={"backtrack": True})] == ["aco+backtrack"]
    assert [v.label for v in variants(["aco"])] == ["aco"]
    with pytest.raises(InvalidParameter, match="either --remedy"):
        variants(["aco"], remedy="both", colony_params={"backtrack": True})
    with pytest.raises(InvalidParameter, match="unknown algorithm"):
        variants(["astar", "antz"])


def _row(label, found, gap, bucket="0", index="0", deadlock=""):
    return {"map": "/x/mapf/m.map", "label": label, "algorithm": label.split("+")[0], "found": found,
            "gap": gap, "seconds": "0.002", "deadlock_share": deadlock, "scen": "/x/mapf/m.scen",
            "scen_index": index, "bucket": bucket, "seed": "0", "start": "0,0", "goal": "1,1",
            "published_optimum": "1.0", "optimal_length": "1.0", "published_agrees": "True"}


def test_summary_counts_success_and_gap_over_found_runs_only():
    rows = [_row("tiaco", "True", str(g), index=str(i), deadlock="0.5") for i, g in enumerate((0.0, 0.1, 0.2, 0.3))]
    rows += [_row("tiaco", "False", "", index="9", deadlock="1.0")]
    s = summarize(rows)[0]
    assert (s.map, s.scenarios, s.runs, s.found) == ("mapf/m", 5, 5, 4)
    assert s.gap_median == pytest.approx(0.15) and s.gap_p90 == pytest.approx(0.27)
    assert s.deadlock_median == 0.5
    assert disagreements(rows) == []


def test_length_quarters_follow_each_files_bucket_range():
    rows = [_row("astar", "True", "0", bucket=str(b), index=str(b)) for b in range(8)]
    quarter = length_quarter(rows)
    assert [quarter[("/x/mapf/m.scen", str(b))] for b in range(8)] == [0, 0, 1, 1, 2, 2, 3, 3]
    report = format_report(rows + [_row("astar+backtrack", "False", "", bucket="7", index="7")])
    assert "| astar+backtrack | - | - | - | 0/1 (0.0%) |" in report


# -- end to end on a real MovingAI file -----------------------------------------------
def test_bench_end_to_end_on_a_mapf_file(benchmarks_dir, tmp_path, capsys):
    scen = benchmarks_dir / "movingai" / "mapf" / "random-32-32-10-even-1.scen"
    if not scen.is_file():
        pytest.skip(f"{scen} not found")
    out = tmp_path / "bench"
    argv = ["bench", scen, "--algorithms", "astar,tiaco", "--remedy", "both", "--per-bucket", "1",
            "--seeds", "2", "--ants", "10", "--iterations", "5", "--out", out]
    code, stdout, err = run(capsys, *argv)
    assert code == 0, err
    rows = read_rows(out / "bench.csv")
    buckets = {line.split("\t")[0] for line in scen.read_text().splitlines()[1:] if line.strip()}
    assert len(rows) == len(buckets) * 3 * 2
    assert {(r["bucket"], r["label"], r["seed"]) for r in rows} == {
        (b, label, s) for b in buckets for label in ("astar", "tiaco", "tiaco+backtrack") for s in ("0", "1")}
    for r in rows:
        assert r["published_agrees"] == "True"
        if r["label"] == "astar":
            assert r["found"] == "True" and float(r["gap"]) == 0.0 and r["deadlock_share"] == ""
        else:
            assert 0.0 <= float(r["deadlock_share"]) <= 1.0 and r["iterations_run"] == "5"
            assert r["backtrack"] == str(r["label"].endswith("+backtrack"))
    # start and goal are (row, col): the file's columns 5-8 are x, y (column, row)
    line = scen.read_text().splitlines()[1 + int(rows[0]["scen_index"])].split("\t")
    assert rows[0]["start"] == f"{line[5]},{line[4]}" and rows[0]["goal"] == f"{line[7]},{line[6]}"
    report = (out / "bench.md").read_text()
    assert "| map | algorithm | scenarios | runs | success |" in report
    assert "| mapf/random-32-32-10 | astar |" in report
    assert "antpath bench" in report and "--remedy both" in report
    # an existing CSV is never silently replaced
    code, _, err = run(capsys, *argv)
    assert code == 2 and "--resume" in err
