"""antpath sweep: the grid of cells, parameters reaching the runs, errors, resume, the summary, figures."""

from __future__ import annotations

import csv
import itertools

import pytest

from antpath.cli import main
from antpath.errors import InvalidParameter, OutputExists
from antpath.experiments.campaign import read_rows
from antpath.experiments.sweep import (
    CellSummary,
    grid_cells,
    heat_array,
    parse_axis,
    summarize,
    sweep,
    sweep_specs,
)

SMALL = {"ants": 4, "iterations": 4}


def test_cells_are_the_cartesian_product_of_the_values():
    axes = [parse_axis("beta=1,3,5"), parse_axis("rho0=0.1,0.6"), parse_axis("ants=5,10")]
    cells = grid_cells(axes)
    assert len(cells) == 12
    assert {tuple(c.values()) for c in cells} == set(itertools.product((1.0, 3.0, 5.0), (0.1, 0.6), (5, 10)))
    assert list(cells[0]) == ["beta", "rho", "ants"]  # rho0 is the paper's name of rho


def test_specs_cover_every_map_preset_cell_and_seed_once():
    axes = [parse_axis("beta=1,7"), parse_axis("q0=0,0.5")]
    specs = sweep_specs(["demo20", "demo30"], ["tiaco", "aco"], axes, range(3), base={"iterations": 5})
    assert len(specs) == 2 * 2 * 4 * 3
    assert len({s.key for s in specs}) == len(specs)
    assert {s.seed for s in specs} == {0, 1, 2}
    assert all(s.parameters["iterations"] == 5 for s in specs)
    assert {(s.map, s.algorithm, s.parameters["beta"], s.parameters["q0"]) for s in specs} == set(
        itertools.product(("demo20", "demo30"), ("tiaco", "aco"), (1.0, 7.0), (0.0, 0.5)))


@pytest.mark.parametrize("text, words", [
    ("gamma=1,2", "gamma is not a colony parameter"),
    ("beta=-1", "beta must be >= 0"),
    ("beta=abc", "beta takes numbers"),
    ("rho0=0.5,1.5", "rho must lie strictly between 0 and 1"),
    ("ants=2.5", "ants takes whole numbers"),
    ("beta", "NAME=V1,V2"),
    ("beta=1,1", "given twice"),
    ("distance=goal,nowhere", "distance must be one of goal, step"),
])
def test_bad_axis_is_a_typed_error(text, words):
    with pytest.raises(InvalidParameter, match=words):
        parse_axis(text)


@pytest.mark.parametrize("param", ["gamma=1", "beta=x"])
def test_bad_param_is_one_line_on_the_cli(param, tmp_path, capsys):
    code = main(["sweep", "--maps", "demo20", "--param", param, "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert code == 2
    assert err.startswith("antpath: error: --param ") and err.count("\n") == 1
    assert not (tmp_path / "o" / "sweep.csv").exists()  # refused before any run


def test_swept_and_fixed_at_once_is_an_error():
    with pytest.raises(InvalidParameter, match="both swept"):
        sweep_specs(["demo20"], ["tiaco"], [parse_axis("beta=1,2")], [0], base={"beta": 3.0})


@pytest.fixture(scope="module")
def small_sweep(tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep")
    axes = [parse_axis("beta=1,7"), parse_axis("rho0=0.2,0.6")]
    return sweep(["demo20"], ["tiaco"], axes, seeds=2, out=out, base=SMALL, progress=False), axes


def test_each_cell_s_parameters_reach_its_runs(small_sweep):
    done, _ = small_sweep
    rows = read_rows(done.csv)
    assert len(rows) == 4 * 2
    for row in rows:
        # the row's colony columns are what the run used (result.parameters), not the spec's
        assert row["cell"] == f"beta={float(row['beta'])};rho={float(row['rho'])}"
        assert (row["ants"], row["iterations"]) == ("4", "4")
    assert {(r["beta"], r["rho"]) for r in rows} == {("1.0", "0.2"), ("1.0", "0.6"), ("7.0", "0.2"), ("7.0", "0.6")}
    assert {r["seed"] for r in rows} == {"0", "1"}


def test_summaries_figures_and_report(small_sweep):
    done, axes = small_sweep
    assert [(s.cell["beta"], s.cell["rho"]) for s in done.summaries] == [(1.0, 0.2), (1.0, 0.6), (7.0, 0.2), (7.0, 0.6)]
    assert all(s.n == 2 for s in done.summaries)
    assert [p.name for p in done.figures] == ["sweep_share.png", "sweep_gap.png", "sweep_first_optimum.png",
                                              "sweep_ms.png"]
    assert all(p.read_bytes()[:4] == b"\x89PNG" for p in done.figures)
    text = done.report.read_text()
    assert "| demo20 | tiaco | 7 | 0.6 |" in text and "![sweep_share](sweep_share.png)" in text


def test_resume_runs_only_what_is_missing(tmp_path):
    axes = [parse_axis("beta=1,7")]
    first = sweep(["demo20"], ["tiaco"], axes, seeds=2, out=tmp_path, base=SMALL, progress=False, figures=False)
    assert first.campaign.ran == 4
    again = sweep(["demo20"], ["tiaco"], axes, seeds=2, out=tmp_path, base=SMALL, resume=True, progress=False,
                  figures=False)
    assert (again.campaign.ran, again.campaign.skipped) == (0, 4)
    wider = sweep(["demo20"], ["tiaco"], [parse_axis("beta=1,3,7")], seeds=2, out=tmp_path, base=SMALL,
                  resume=True, progress=False, figures=False)
    assert (wider.campaign.ran, wider.campaign.skipped) == (2, 4)
    assert len(read_rows(tmp_path / "sweep.csv")) == 6
    with pytest.raises(Exception, match="already exists"):
        sweep(["demo20"], ["tiaco"], axes, seeds=2, out=tmp_path, base=SMALL, progress=False, figures=False)


def _write(path, rows):
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def test_summary_metrics_on_a_hand_made_csv(tmp_path):
    def row(beta, length, first, seconds, found="True"):
        gap = "" if found != "True" else str(length / 10 - 1)
        return {"map": "m", "algorithm": "tiaco", "beta": beta, "found": found,
                "length": "" if found != "True" else str(length), "optimal_length": "10",
                "gap": gap, "first_best_iteration": str(first), "seconds": str(seconds)}

    rows = [row("1.0", 10, 5, 0.010), row("1.0", 10, 9, 0.020), row("1.0", 12, 2, 0.030),
            row("1.0", 0, 1, 0.040, found="False"),
            row("7.0", 11, 3, 0.001), row("7.0", 13, 4, 0.003)]
    _write(tmp_path / "hand.csv", rows)
    by = {s.cell["beta"]: s for s in summarize(read_rows(tmp_path / "hand.csv"), ["beta"])}
    low, high = by[1.0], by[7.0]
    assert (low.n, low.found, low.hits, low.share) == (4, 3, 2, 0.5)
    assert low.gap == pytest.approx(0.0)  # median of 0, 0, 20 percent: the no-path run has no gap
    assert low.first_optimum == 7.0  # median of 5 and 9; the run at 12 never reached the optimum
    assert low.ms == pytest.approx(25.0)
    assert (high.hits, high.share) == (0, 0.0)
    assert high.gap == pytest.approx(20.0)
    assert high.first_optimum != high.first_optimum  # NaN: no seed reached the optimum


def test_heat_array_puts_the_first_axis_across():
    axes = [parse_axis("beta=1,3,5"), parse_axis("rho0=0.1,0.6")]
    summaries = [CellSummary("m", "tiaco", {"beta": b, "rho": r}, 1, 1, 1, 0.0, 10 * b + r, 1.0)
                 for b in (1.0, 3.0, 5.0) for r in (0.1, 0.6)]
    values = heat_array(summaries, axes, "first_optimum")
    assert values.shape == (2, 3)
    assert values[1, 2] == pytest.approx(50.6) and values[0, 1] == pytest.approx(30.1)


def test_out_is_never_a_file_nor_someone_else_s_report(tmp_path, capsys):
    target = tmp_path / "notes.txt"
    target.write_text("mine")
    code = main(["sweep", "--maps", "demo20", "--param", "beta=1", "--out", str(target)])
    err = capsys.readouterr().err
    assert code == 2 and "is a file, not a folder" in err and err.count("\n") == 1
    (tmp_path / "o").mkdir()
    (tmp_path / "o" / "sweep.md").write_text("my own notes\n")
    with pytest.raises(OutputExists):
        sweep(["demo20"], ["tiaco"], [parse_axis("beta=1")], seeds=1, out=tmp_path / "o", base=SMALL,
              progress=False)
    assert (tmp_path / "o" / "sweep.md").read_text() == "my own notes\n"
    assert not (tmp_path / "o" / "sweep.csv").exists()


def test_cli_sweep_end_to_end(tmp_path, capsys):
    code = main(["sweep", "--maps", "demo20", "--algorithms", "tiaco,tiaco-printed", "--param", "beta=1,7",
                 "--seeds", "2", "--ants", "4", "--iterations", "4", "--out", str(tmp_path), "--no-progress"])
    out = capsys.readouterr().out
    assert code == 0
    assert "| demo20 | tiaco-printed | 7 |" in out
    rows = read_rows(tmp_path / "sweep.csv")
    assert len(rows) == 2 * 2 * 2 and {r["distance"] for r in rows} == {"goal", "step"}
    assert "--ants 4 --iterations 4" in (tmp_path / "sweep.md").read_text()
