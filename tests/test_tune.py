"""antpath tune: test problems never enter a trial, the TOML reads back, seeds repeat, resume."""

from __future__ import annotations

import pytest

import antpath
from antpath.cli import build_parser, main
from antpath.cli.colony_options import colony_parameters, read_config
from antpath.errors import CampaignError, InvalidParameter, OutputExists
from antpath.experiments.campaign import read_rows
from antpath.experiments.tune import (
    NO_PATH_GAP,
    PENALTY,
    objective_term,
    parse_problem,
    split,
    tune,
    with_budget,
)

TRAIN = ["random:1:12:0.2", "random:2:14:0.2"]
TEST = ["random:3:12:0.2", "demo20"]
TINY = dict(trials=3, train_seeds=2, test_seeds=2, budget=40, presets=["tiaco", "aco"], progress=False)


@pytest.fixture(scope="module")
def tuned(tmp_path_factory):
    out = tmp_path_factory.mktemp("tune")
    seen: list[tuple[int, str]] = []
    done = tune(TRAIN, TEST, out=out, record=lambda n, rows: seen.extend((n, r["map"]) for r in rows), **TINY)
    return done, seen


def _maps(entries, tmp_path):
    train, test = split(entries[0], entries[1], tmp_path)
    return {p.map for p in train}, {p.map for p in test}


def test_test_problems_never_enter_a_trial(tuned, tmp_path):
    done, seen = tuned
    train_maps, test_maps = _maps((TRAIN, TEST), done.out / "maps")
    trial_rows = read_rows(done.trials_csv)
    assert {int(r["trial"]) for r in trial_rows} == {0, 1, 2}
    assert len(trial_rows) == 3 * len(TRAIN) * 2
    # every map a trial evaluated, seen by the objective itself and recorded in trials.csv
    assert {m for _, m in seen} == train_maps == {r["map"] for r in trial_rows}
    assert not ({m for _, m in seen} & test_maps)
    # and the test maps are what the evaluation ran, every one of them
    assert {r["map"] for r in read_rows(done.evaluation_csv)} == test_maps


def test_a_problem_in_both_sets_is_refused(tmp_path):
    with pytest.raises(InvalidParameter, match="both a training and a test problem"):
        split(["random:1:12:0.2", "demo20"], ["demo20"], tmp_path)
    with pytest.raises(InvalidParameter, match="both a training and a test problem"):
        split(["random:5:12:0.2"], ["random:5:12:0.2"], tmp_path)


def test_the_toml_reads_back_as_the_same_parameters(tuned):
    done, _ = tuned
    assert read_config(done.toml) == done.params
    args = build_parser().parse_args(["plan", "demo20", "--algorithm", "tiaco", "--config", str(done.toml)])
    assert colony_parameters(args) == done.params
    assert done.params["ants"] * done.params["iterations"] <= 40
    by_python = antpath.plan(antpath.load_map("demo20"), algorithm="tiaco", seed=4, **done.params)
    assert by_python.parameters["beta"] == done.params["beta"]


def test_plan_config_runs_the_tuned_configuration(tuned, capsys):
    import json

    done, _ = tuned
    code = main(["plan", "demo20", "--algorithm", "tiaco", "--config", str(done.toml), "--seed", "4", "--json"])
    result = json.loads(capsys.readouterr().out)
    expected = antpath.plan(antpath.load_map("demo20"), algorithm="tiaco", seed=4, **done.params)
    assert code in (0, 1)
    assert result["found"] == expected.found and result.get("length") == (expected.length if expected.found else None)


def test_report_compares_tuned_with_table1(tuned):
    done, _ = tuned
    text = done.report.read_text()
    assert "tiaco (Table 1)" in text and "tuned (tiaco + tuned.toml)" in text
    assert "Holm" in text and "On the held-out problems the tuned configuration" in text
    assert {(t.comparator, t.problem) for t in done.verdicts} >= {("tiaco", "pooled"), ("aco", "pooled")}


def test_same_seed_same_study_other_seed_other_study(tuned, tmp_path):
    done, _ = tuned
    again = tune(TRAIN, TEST, out=tmp_path / "a", evaluate=False, **TINY)
    assert again.params == done.params and again.train_objective == done.train_objective
    def runs(path):  # the map files live in each output folder: compare what ran, not where
        return sorted((r["trial"], r["problem"], r["seed"], r["length"], r["term"]) for r in read_rows(path))

    assert runs(again.trials_csv) == runs(done.trials_csv)
    other = tune(TRAIN, TEST, out=tmp_path / "b", evaluate=False, seed=7, **TINY)
    assert other.params != done.params


def test_resume_continues_the_study(tmp_path):
    first = tune(TRAIN, TEST, out=tmp_path, evaluate=False, **{**TINY, "trials": 2})
    assert (first.trials_run, first.trials_done) == (2, 2)
    with pytest.raises(CampaignError, match="--resume"):
        tune(TRAIN, TEST, out=tmp_path, evaluate=False, **TINY)
    more = tune(TRAIN, TEST, out=tmp_path, evaluate=False, resume=True, **TINY)
    assert (more.trials_run, more.trials_done) == (1, 3)
    assert sorted({int(r["trial"]) for r in read_rows(tmp_path / "trials.csv")}) == [0, 1, 2]
    # the resumed sampler does not redraw the study's first configuration
    from antpath.experiments.tune import open_study

    trials = open_study(tmp_path / "study.journal", 0, resume=True).trials
    assert trials[2].params != trials[0].params


def test_objective_terms():
    at = {"found": "True", "length": "10", "optimal_length": "10", "gap": "0"}
    off = {"found": "True", "length": "11", "optimal_length": "10", "gap": "0.1"}
    none = {"found": "False", "length": "", "optimal_length": "10", "gap": ""}
    assert objective_term(at) == 0.0
    assert objective_term(off) == pytest.approx(0.1 + PENALTY)
    assert objective_term(none) == pytest.approx(NO_PATH_GAP + PENALTY)
    assert with_budget({"ants": 25}, 4000)["iterations"] == 160


def test_cli_errors_are_one_line(tmp_path, capsys):
    (tmp_path / "f").write_text("x")
    assert main(["tune", "--out", str(tmp_path / "f"), "--train", "demo20", "--test", "demo30"]) == 2
    assert main(["tune", "--preset", "nope", "--out", str(tmp_path / "o")]) == 2
    assert main(["tune", "--budget", "5", "--out", str(tmp_path / "o")]) == 2
    assert main(["tune", "--train", "random:x", "--test", "demo30", "--out", str(tmp_path / "o")]) == 2
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == 4 and all(line.startswith("antpath: error: ") for line in lines)
    assert "is a file" in lines[0] and "not a colony preset" in lines[1] and "--budget 5" in lines[2]
    assert "random:SEED:SIZE:DENSITY" in lines[3]


def test_a_foreign_file_under_a_generated_map_s_name_is_never_used(tmp_path):
    first = parse_problem("random:9:12:0.2", tmp_path)
    assert parse_problem("random:9:12:0.2", tmp_path) == first  # the same map, reused
    (tmp_path / "random-8-12-0.2.txt").write_text("0 0\n0 0\n")
    with pytest.raises(OutputExists, match="is not the map random:8:12:0.2 generates"):
        parse_problem("random:8:12:0.2", tmp_path)
    assert (tmp_path / "random-8-12-0.2.txt").read_text() == "0 0\n0 0\n"
