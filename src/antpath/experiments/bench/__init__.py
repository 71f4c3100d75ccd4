"""Benchmarks on real maps: colony planners over MovingAI scenarios, gap to the exact optimum.

- :mod:`.scenarios`: which problems to run (``.scen`` files, their maps, a deterministic
  sample of K scenarios per bucket).
- :mod:`.runs`: the campaign's specs (algorithms, the backtracking remedy side by side,
  seeds), the row each run adds to ``bench.csv``, the per-run time budget, and the check of
  a published optimum against ours.
- :mod:`.report`: ``bench.md``, read from the CSV rows only.

``antpath bench`` (:mod:`antpath.cli.bench`) is a thin layer over these; the runs go
through the shared campaign runner (:mod:`antpath.experiments.campaign`), so they are parallel,
resumable and can run on dask.
"""

from .report import disagreements, format_report, summarize
from .runs import BenchVariant, bench_row, bench_specs, budget_iterations, published_agrees, variants
from .scenarios import BenchScenario, collect, sample_per_bucket, scen_files

__all__ = [
    "BenchScenario", "BenchVariant", "bench_row", "bench_specs", "budget_iterations", "collect",
    "disagreements", "format_report", "published_agrees", "sample_per_bucket", "scen_files",
    "summarize", "variants",
]
