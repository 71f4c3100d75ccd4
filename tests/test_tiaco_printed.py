"""The tiaco-printed preset (the paper's d_ij as printed) and its rows in reproduce, bench, quality.py."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import antpath
from antpath.aco.presets import PRESETS
from antpath.cli.bench import DEFAULT_ALGORITHMS
from antpath.experiments.paper.numbers import label, paper_row
from antpath.experiments.paper.reproduce import ALGORITHMS, DEFAULT_MAPS, QUICK_MAPS, YONLUX_MAPS

ROOT = Path(__file__).resolve().parents[1]


def test_printed_is_tiaco_with_the_step_length_and_nothing_else():
    printed, tiaco = PRESETS["tiaco-printed"], PRESETS["tiaco"]
    assert printed.distance == "step" and tiaco.distance == "goal"
    assert dataclasses.replace(tiaco, label="tiaco-printed", distance="step") == printed
    # Table 1 and formula 6 as printed: rho0 = 0.6 adaptive, not tiaco-step's fixed 0.1
    assert (printed.rho, printed.evaporation, PRESETS["tiaco-step"].evaporation) == (0.6, "adaptive", "fixed")


def test_printed_runs_and_differs_from_tiaco():
    grid = antpath.load_map("demo30")
    a = antpath.plan(grid, algorithm="tiaco-printed", seed=3, iterations=10)
    b = antpath.plan(grid, algorithm="tiaco", seed=3, iterations=10)
    assert a.parameters["distance"] == "step" and a.found
    assert a.history["best_so_far"] != b.history["best_so_far"]


def test_it_has_a_row_everywhere(benchmarks_dir):
    assert "tiaco-printed" in ALGORITHMS and "tiaco-printed" in DEFAULT_ALGORITHMS.split(",")
    assert "tiaco-printed" in (ROOT / "benchmarks" / "quality.py").read_text()
    assert "as printed" in label("tiaco-printed")
    assert paper_row("30x30", "tiaco-printed") == paper_row("30x30", "tiaco")
    # the YonLux grids join the default maps when the benchmarks are there; --quick keeps demo20, demo30
    assert DEFAULT_MAPS == QUICK_MAPS + YONLUX_MAPS and all(Path(m).is_file() for m in YONLUX_MAPS)
    assert QUICK_MAPS == ("demo20", "demo30")
