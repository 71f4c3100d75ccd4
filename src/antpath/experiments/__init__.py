"""The paper's experiments, reproduced over many seeds: specs, statistics, report.

- :mod:`.reproduce`: which runs (maps x algorithms x seeds, the ablation) and running them.
- :mod:`.paper`: the paper's own numbers (Tables 2 and 3), to print beside ours.
- :mod:`.stats`: one-sided Mann-Whitney tests with effect sizes and a plain verdict.
- :mod:`.report`: tables, figures and ``report.md``, read from the campaign CSVs only.
"""
