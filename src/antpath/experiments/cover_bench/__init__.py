"""Coverage campaigns: cleaning planners over collections of floor plans, per map and per room.

- :mod:`.maps`: which plans (map files, folders, N generated from a seed) and their room labels.
- :mod:`.runs`: the campaign's specs (map or room, radius, ordering, seed) and the row each
  run adds to ``runs.csv``.
- :mod:`.runner`: the shared campaign runner's CSV, lock, resume, progress, pool and dask
  client, driven with cover runs.
- :mod:`.report`: ``report.md``, read from the CSV rows only.
- :mod:`.bench`: all of it, end to end (:func:`cover_bench`).

``antpath cover-bench`` (:mod:`antpath.cli.cover_bench`) is a thin layer over these; see
docs/bench.md ("Cover campaigns").
"""

from .bench import CoverBenchDone, cover_bench
from .maps import CoverMap, collect_maps, generate_maps
from .report import format_report
from .runner import check_scheduler, run_cover_campaign
from .runs import comparable, cover_row, cover_specs

__all__ = [
    "CoverBenchDone", "CoverMap", "check_scheduler", "collect_maps", "comparable", "cover_bench", "cover_row",
    "cover_specs", "format_report", "generate_maps", "run_cover_campaign",
]
