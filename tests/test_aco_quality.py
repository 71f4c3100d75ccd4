"""Quality measured over seeds (never timing): tiaco on the bundled 20x20 room."""

from __future__ import annotations

import pytest

import antpath

SEEDS = range(20)


def test_tiaco_finds_the_exact_optimum_on_demo20_in_at_least_18_of_20_seeds():
    grid = antpath.load_map("demo20")
    results = [antpath.plan(grid, algorithm="tiaco", seed=s) for s in SEEDS]
    optimum = results[0].optimal_length
    hits = sum(abs(r.length - optimum) < 1e-9 for r in results)
    assert all(r.found and r.length >= optimum - 1e-9 for r in results)
    assert hits >= 18, f"tiaco reached the optimum in {hits}/20 seeds"


def _hits(grid, algorithm):
    results = [antpath.plan(grid, algorithm=algorithm, seed=s) for s in SEEDS]
    optimum = results[0].optimal_length
    assert all(r.found and r.length >= optimum - 1e-9 for r in results)
    return sum(abs(r.length - optimum) < 1e-9 for r in results)


def test_tiaco_step_reaches_the_optimum_on_the_paper_sized_classic_grids(benchmarks_dir):
    """The target of >= 90% of seeds on both grids whose optima equal the paper's.

    The faithful ``tiaco`` falls short on yonlux_30x30 (docs/tiaco-yonlux.md says why);
    ``tiaco-step`` is the named variant that meets it.
    """
    for name, optimum in (("yonlux_MAP3_20.txt", 16 + 11 * 2**0.5), ("yonlux_30x30.txt", 16 + 21 * 2**0.5)):
        grid = antpath.load_map(benchmarks_dir / "classic" / name)
        assert antpath.plan(grid).length == pytest.approx(optimum)
        hits = _hits(grid, "tiaco-step")
        assert hits >= 18, f"tiaco-step reached the optimum of {name} in {hits}/20 seeds"
