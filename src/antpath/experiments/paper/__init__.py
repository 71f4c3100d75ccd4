"""The paper's experiments, reproduced over many seeds: specs, statistics, report.

- :mod:`.reproduce`: which runs (maps x algorithms x seeds, the ablation) and running them.
- :mod:`.numbers`: the paper's own numbers (Tables 2 and 3), to print beside ours.
- :mod:`.report`: tables, figures and ``report.md``, read from the campaign CSVs only.
"""
