"""What the paper reports (its Tables 2 and 3; NOTES.md section 6), and how to label it.

These are single MATLAB runs on maps we do not have (the figures are lost); they are
printed beside our distributions, labelled as the paper's, never mixed into them.

Examples
--------
>>> from antpath.experiments.paper.numbers import paper_row
>>> paper_row("30x30", "tiaco")
PaperRow(row='T-IACO', best_length=45.698, first_iteration=11, matlab_seconds=33.509)
>>> paper_row("30x30", "mmas") is None
True
"""

from __future__ import annotations

from typing import NamedTuple


class PaperRow(NamedTuple):
    row: str  # the paper's name for the algorithm
    best_length: float
    first_iteration: int  # first iteration that found the best
    matlab_seconds: float


#: map size -> our algorithm -> the paper's row that it is compared with
PAPER: dict[str, dict[str, PaperRow]] = {
    "20x20": {
        "aco": PaperRow("basic ACO", 31.5563, 25, 7.135),
        "acs": PaperRow("L[9]-IACO", 31.5563, 18, 7.086),
        "tiaco": PaperRow("T-IACO", 31.5563, 7, 6.875),
    },
    "30x30": {
        "aco": PaperRow("basic ACO", 46.283, 23, 33.972),
        "acs": PaperRow("L[9]-IACO", 45.698, 25, 34.002),
        "tiaco": PaperRow("T-IACO", 45.698, 11, 33.509),
    },
}

#: how each of our algorithms is named in the report
LABELS = {
    "aco": "basic ACO (aco)",
    "acs": "ACS (acs), standing in for L[9]-IACO",
    "tiaco": "T-IACO (tiaco)",
    "tiaco-printed": "T-IACO as printed (tiaco-printed: step-length d_ij, Table 1, formula 6)",
    "tiaco-step": "T-IACO variant (tiaco-step: step-length d, fixed rho 0.1)",
    "mmas": "MMAS (mmas), no paper row",
}


#: the other readings of T-IACO are compared with the paper's T-IACO row
TIACO_READINGS = ("tiaco-printed", "tiaco-step")


def paper_row(size: str, algorithm: str) -> PaperRow | None:
    """The paper's numbers for ``algorithm`` on a map of ``size`` ("20x20"), if any."""
    return PAPER.get(size, {}).get("tiaco" if algorithm in TIACO_READINGS else algorithm)


def label(algorithm: str) -> str:
    return LABELS.get(algorithm, algorithm)
