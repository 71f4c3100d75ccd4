"""optuna is the ``tune`` extra: without it ``antpath tune`` stops with one line naming the extra."""

from __future__ import annotations

import sys

import pytest

from antpath.cli import main
from antpath.errors import EXIT_BAD_INPUT, MissingExtra
from antpath.experiments.tune import import_optuna, tune


@pytest.fixture
def no_optuna(monkeypatch):
    """As if optuna were not installed: ``import optuna`` raises ImportError."""
    for name in [m for m in sys.modules if m == "optuna" or m.startswith("optuna.")]:
        monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, "optuna", None)


def test_the_command_names_the_extra_in_one_line(no_optuna, tmp_path, capsys):
    out = tmp_path / "tune"
    code = main(["tune", "--trials", "2", "--train", "random:1:12:0.2", "--test", "random:2:12:0.2",
                 "--budget", "40", "--out", str(out), "--no-progress"])
    err = capsys.readouterr().err
    assert code == EXIT_BAD_INPUT
    assert err.count("\n") == 1 and err.startswith("antpath: error: ")
    assert "optuna" in err and "pip install 'antpath[tune]'" in err
    assert not out.exists(), "nothing is written before the missing extra is reported"


def test_the_library_raises_the_typed_error(no_optuna, tmp_path):
    with pytest.raises(MissingExtra, match=r"antpath\[tune\]"):
        import_optuna()
    with pytest.raises(ImportError):  # MissingExtra is an ImportError too, for callers that catch that
        tune(["random:1:12:0.2"], ["random:2:12:0.2"], trials=1, budget=40, out=tmp_path / "t", progress=False)


def test_with_optuna_installed_the_module_is_returned():
    optuna = pytest.importorskip("optuna")
    assert import_optuna() is optuna
