"""antpath reproduce: the quick run end to end, its tables and statistics, dask == local."""

from __future__ import annotations

import sys

import pytest

import antpath
from antpath.cli import main
from antpath.experiments.campaign import DASK_MISSING, comparable, read_rows
from antpath.experiments.paper.numbers import paper_row
from antpath.experiments.paper.report import SeedSummary, median_seed_row
from antpath.experiments.paper.reproduce import ALGORITHMS, ablation_variants, reproduce
from antpath.experiments.stats import compare, holm


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce")
    code = main(["reproduce", "--quick", "--out", str(out), "--no-progress"])
    return code, out


def test_quick_writes_every_file(quick):
    code, out = quick
    assert code == 0
    for name in ("report.md", "runs.csv", "ablation.csv"):
        assert (out / name).stat().st_size > 0
    for kind in ("paths", "convergence", "pheromone"):
        for m in ("demo20", "demo30"):
            assert (out / f"{kind}_{m}.png").read_bytes()[:4] == b"\x89PNG"


def test_quick_csv_has_one_row_per_run_at_the_exact_optimum(quick):
    _, out = quick
    rows = read_rows(out / "runs.csv")
    assert len(rows) == 2 * len(ALGORITHMS) * 5
    assert {(r["map"], r["algorithm"], r["seed"]) for r in rows} == {
        (m, a, str(s)) for m in ("demo20", "demo30") for a in ALGORITHMS for s in range(5)}
    optimum = {m: antpath.plan(antpath.load_map(m), algorithm="dijkstra").length for m in ("demo20", "demo30")}
    for r in rows:
        assert float(r["optimal_length"]) == pytest.approx(optimum[r["map"]], abs=1e-9)
        assert float(r["length"]) >= float(r["optimal_length"]) - 1e-9
        assert len(r["best_so_far"].split(",")) == int(r["iterations"]) == 80
    ablation = read_rows(out / "ablation.csv")
    assert {r["variant"] for r in ablation} == set(ablation_variants(quick=True))
    assert len(ablation) == 2 * 4 * 5


def test_quick_report_has_tables_paper_numbers_and_verdicts(quick):
    _, out = quick
    text = (out / "report.md").read_text()
    for heading in ("## demo20 (20x20)", "## demo30 (30x30)", "## Ablation of T-IACO", "## The paper's claims, tested"):
        assert heading in text
    assert "| algorithm | exact optimum | best min |" in text
    assert "ACS (acs), standing in for L[9]-IACO" in text and "L[9]-IACO (paper)" in text
    demo20, demo30 = text.split("## demo20 (20x20)")[1].split("## demo30 (30x30)")
    assert "7.135" in demo20 and "46.283" not in demo20  # 20x20 paper numbers beside the 20x20 map
    assert "46.283" in demo30 and "33.509" in demo30
    assert "no_directional" in text and "no_adaptive_rho" in text and "no_high_quality" in text
    # 2 maps x 2 comparators x 3 readings of T-IACO (tiaco, tiaco-printed, tiaco-step)
    assert text.count('"T-IACO converges in fewer iterations"') == 4 * 3
    assert text.count('"T-IACO finds shorter paths on the complex (30x30) map"') == 2 * 3  # demo30 only
    assert "On demo30 (5 seeds), tiaco-printed: " in text
    assert "one-sided Mann-Whitney p =" in text and "rank-biserial" in text
    assert "**supported" in text or "**not supported" in text
    assert "![convergence on demo30](convergence_demo30.png)" in text


def test_existing_results_are_kept_unless_resumed(quick, capsys):
    _, out = quick
    before = (out / "runs.csv").read_bytes()
    assert main(["reproduce", "--quick", "--out", str(out), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("antpath: error: ") and "--resume" in err and err.count("\n") == 1
    assert (out / "runs.csv").read_bytes() == before
    assert main(["reproduce", "--quick", "--out", str(out), "--no-progress", "--resume"]) == 0
    kept = 2 * len(ALGORITHMS) * 5 + 2 * 4 * 5  # main runs + quick ablation
    assert f"0 runs, {kept} kept from before" in capsys.readouterr().out
    assert (out / "runs.csv").read_bytes() == before


def test_bad_inputs_are_one_line_errors(tmp_path, capsys, monkeypatch):
    assert main(["reproduce", "--algorithms", "astar", "--out", str(tmp_path), "--seeds", "1"]) == 2
    assert "not a colony preset" in capsys.readouterr().err
    assert main(["reproduce", "--maps", "no_such_map", "--out", str(tmp_path)]) == 2
    assert capsys.readouterr().err.count("\n") == 1
    monkeypatch.setitem(sys.modules, "dask", None)
    monkeypatch.setitem(sys.modules, "dask.distributed", None)
    assert main(["reproduce", "--quick", "--out", str(tmp_path / "d"), "--scheduler", "tcp://127.0.0.1:1"]) == 2
    assert capsys.readouterr().err == f"antpath: error: {DASK_MISSING}\n"


def test_benchmark_grids_get_the_papers_numbers(benchmarks_dir, tmp_path):
    classic = benchmarks_dir / "classic"
    maps = [str(classic / "yonlux_MAP3_20.txt"), str(classic / "yonlux_30x30.txt")]
    done = reproduce(maps, ["aco", "tiaco"], seeds=2, out=tmp_path, quick=True, figures=False, progress=False)
    rows = read_rows(done.runs_csv)
    optima = {r["map_name"]: round(float(r["optimal_length"]), 4) for r in rows}
    assert optima == {"yonlux_MAP3_20.txt": 31.5563, "yonlux_30x30.txt": 45.6985}
    text = done.report.read_text()
    small, large = text.split("## classic/yonlux_MAP3_20 (20x20)")[1].split("## classic/yonlux_30x30 (30x30)")
    assert "6.875" in small and "33.509" in large.split("## Ablation")[0]


def test_reproduction_on_dask_equals_local(tmp_path, dask_client):
    args = dict(maps=["demo20"], algorithms=["aco", "tiaco"], seeds=3, quick=True, figures=False, progress=False)
    local = reproduce(out=tmp_path / "local", **args)
    remote = reproduce(out=tmp_path / "dask", scheduler=dask_client, **args)
    for csv in ("runs.csv", "ablation.csv"):
        assert comparable(read_rows(tmp_path / "dask" / csv)) == comparable(read_rows(tmp_path / "local" / csv))
    assert len(read_rows(remote.runs_csv)) == 6 and local.campaigns[1].ran == 12


# -- statistics -----------------------------------------------------------------------
def test_identical_samples_have_no_difference():
    c = compare([7, 7, 7, 7], [7, 7, 7])
    assert (c.p_value, c.cles, c.rank_biserial) == (1.0, 0.5, 0.0)
    assert c.verdict == "not supported: no difference" and not c.supported


def test_clear_difference_is_supported_and_reversed_is_the_opposite():
    low, high = [3, 4, 5, 4, 3, 5, 4, 3], [9, 10, 12, 9, 11, 10, 9, 12]
    c = compare(low, high)
    assert c.supported and c.p_value < 0.01 and c.cles == 1.0 and c.rank_biserial == 1.0
    assert compare(high, low).verdict == "not supported: the opposite holds"
    mixed = compare([1, 5, 3, 7], [2, 4, 6, 3])
    assert mixed.verdict == "not supported: no significant difference"
    assert 0.0 < mixed.cles < 1.0


def test_ties_count_half_in_the_effect_size():
    c = compare([1, 2], [2, 2])
    assert c.cles == pytest.approx((2 * 1 + 2 * 0.5) / 4)


def test_holm_is_monotone_and_capped():
    adjusted = holm([0.001, 0.2, 0.04, 0.5])
    assert adjusted == pytest.approx([0.004, 0.4, 0.12, 0.5])
    assert holm([0.9, 0.8]) == [1.0, 1.0]


def test_summary_and_median_seed():
    rows = [{"length": str(x), "optimal_length": "10.0", "first_best_iteration": str(i), "turns": "2",
             "seconds": "0.01", "found": "True", "seed": str(s)}
            for s, (x, i) in enumerate([(10.0, 5), (11.0, 3), (10.0, 9), (12.0, 1), (10.0, 2)], 1)]
    s = SeedSummary.of(rows)
    assert s.hits == 3 and s.first_best_median == 3.0
    # ordered by (length, first-best): seeds 5, 1, 3, 2, 4 -> the middle is seed 3
    assert median_seed_row(rows)["seed"] == "3"
    assert paper_row("20x20", "acs").row == "L[9]-IACO" and paper_row("25x25", "aco") is None
