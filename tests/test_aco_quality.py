"""Quality measured over seeds (never timing): tiaco on the bundled 20x20 room."""

from __future__ import annotations

import antpath

SEEDS = range(20)


def test_tiaco_finds_the_exact_optimum_on_demo20_in_at_least_18_of_20_seeds():
    grid = antpath.load_map("demo20")
    results = [antpath.plan(grid, algorithm="tiaco", seed=s) for s in SEEDS]
    optimum = results[0].optimal_length
    hits = sum(abs(r.length - optimum) < 1e-9 for r in results)
    assert all(r.found and r.length >= optimum - 1e-9 for r in results)
    assert hits >= 18, f"tiaco reached the optimum in {hits}/20 seeds"
