"""Experiments: many runs of the planners, kept in resumable CSVs and reported with statistics.

- :mod:`.campaign`: the runner (processes or dask, kill-safe appended CSV, resume, progress).
- :mod:`.rows`: CSV-row helpers shared by every campaign kind.
- :mod:`.stats`: one-sided Mann-Whitney tests with effect sizes, Holm correction, verdicts.
- :mod:`.paper`: the paper's experiments (``antpath reproduce``).
- :mod:`.bench`: MovingAI scenario benchmarks (``antpath bench``).
"""
