"""Colony parameters reach the colony from the CLI, a TOML config and Python alike."""

from __future__ import annotations

import json

import pytest

import antpath
from antpath.cli import main


def run_json(capsys, *argv):
    code = main(["plan", "demo20", "--json", *argv])
    out = capsys.readouterr()
    return code, json.loads(out.out), out.err


def test_json_carries_history_parameters_and_timings(capsys):
    code, doc, _ = run_json(capsys, "--algorithm", "tiaco", "--seed", "3", "--ants", "12", "--iterations", "7")
    assert code == 0
    assert doc["seed"] == 3 and doc["optimal_length"] == pytest.approx(16 + 11 * 2**0.5)
    assert doc["parameters"]["ants"] == 12 and doc["parameters"]["iterations"] == 7
    for key in ("best", "best_so_far", "mean", "arrived", "deadlocked", "rho", "steps"):
        assert len(doc["history"][key]) == 7, key
    assert 1 <= doc["first_best_iteration"] <= 7
    assert doc["compile_seconds"] >= 0 and doc["seconds"] > 0
    again = antpath.plan(antpath.load_map("demo20"), algorithm="tiaco", seed=3, ants=12, iterations=7)
    assert doc["path"] == [list(c) for c in again.path] and doc["length"] == again.length


def test_ablation_switches_turn_off_each_improvement(capsys):
    _, doc, _ = run_json(capsys, "--algorithm", "tiaco", "--seed", "1", "--iterations", "3",
                         "--no-directional", "--no-adaptive-rho", "--no-high-quality")
    p = doc["parameters"]
    assert (p["directional"], p["evaporation"], p["deposit"]) == (False, "fixed", "all")


def test_config_file_sets_parameters_and_flags_win(capsys, tmp_path):
    config = tmp_path / "colony.toml"
    config.write_text('[colony]\nants = 9\niterations = 4\nstage2 = "ntb_over_n"\n')
    _, doc, _ = run_json(capsys, "--algorithm", "tiaco", "--seed", "1", "--config", str(config), "--ants", "11")
    assert doc["parameters"]["ants"] == 11  # the flag wins
    assert doc["parameters"]["iterations"] == 4 and doc["parameters"]["stage2"] == "ntb_over_n"


@pytest.mark.parametrize(
    "text, needle",
    [("ants = 5\ncolour = 'red'\n", "unknown key colour"), ("ants = \n", "not valid TOML"),
     ("ants = -3\n", "ants must be")],
)
def test_bad_config_is_one_line_exit_2(capsys, tmp_path, text, needle):
    config = tmp_path / "bad.toml"
    config.write_text(text)
    code = main(["plan", "demo20", "--algorithm", "tiaco", "--config", str(config)])
    err = capsys.readouterr().err
    assert code == 2 and needle in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_missing_config_file_is_one_line(capsys, tmp_path):
    code = main(["plan", "demo20", "--algorithm", "tiaco", "--config", str(tmp_path / "nope.toml")])
    err = capsys.readouterr().err
    assert code == 2 and "not found" in err


@pytest.mark.parametrize("flag, value", [("--ants", "-1"), ("--rho", "1.5"), ("--q", "0"), ("--iterations", "0")])
def test_bad_colony_flags_exit_2(capsys, flag, value):
    code = main(["plan", "demo20", "--algorithm", "tiaco", flag, value])
    err = capsys.readouterr().err
    assert code == 2 and err.startswith("antpath: error:") and "Traceback" not in err
