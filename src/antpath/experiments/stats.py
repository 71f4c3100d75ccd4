"""One-sided comparisons of two algorithms over seeds, with an effect size and a verdict.

A claim of the paper such as "T-IACO converges in fewer iterations than basic ACO" is
tested with the one-sided Mann-Whitney U test (scipy.stats.mannwhitneyu, ties handled
by its normal approximation with tie correction) on the per-seed values. The effect
size is the common-language effect size P(X < Y) + P(X = Y) / 2 (0.5 = no difference,
1 = X always lower) and the rank-biserial correlation 2 * CLES - 1. Identical samples
(every value equal) have no difference to test: p = 1, "not supported: no difference".

Examples
--------
>>> from antpath.experiments.stats import compare
>>> c = compare([5, 6, 7, 5, 6], [20, 25, 22, 30, 21])
>>> c.supported, round(c.cles, 2)
(True, 1.0)
>>> compare([3, 3, 3], [3, 3, 3]).verdict
'not supported: no difference'
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import InvalidParameter

ALPHA = 0.05


@dataclass
class Comparison:
    """X lower than Y? (one-sided) for two samples of per-seed values."""

    n_x: int
    n_y: int
    median_x: float
    median_y: float
    p_value: float  # H1: X tends to be lower than Y
    p_opposite: float  # H1: X tends to be higher
    cles: float  # P(X < Y) + P(X = Y) / 2
    alpha: float = ALPHA

    @property
    def rank_biserial(self) -> float:
        return 2.0 * self.cles - 1.0

    @property
    def identical(self) -> bool:
        return self.cles == 0.5 and self.p_value == 1.0 and self.p_opposite == 1.0

    @property
    def supported(self) -> bool:
        return self.p_value < self.alpha

    @property
    def verdict(self) -> str:
        if self.supported:
            return "supported"
        if self.identical:
            return "not supported: no difference"
        if self.p_opposite < self.alpha:
            return "not supported: the opposite holds"
        return "not supported: no significant difference"


def common_language(x: Sequence[float], y: Sequence[float]) -> float:
    """P(X < Y) + P(X = Y) / 2 over all pairs (exact, no approximation)."""
    a = np.asarray(x, dtype=float)[:, None]
    b = np.asarray(y, dtype=float)[None, :]
    return float(((a < b).sum() + 0.5 * (a == b).sum()) / (a.size * b.size))


def compare(x: Sequence[float], y: Sequence[float], alpha: float = ALPHA) -> Comparison:
    """Test "X is lower than Y" one-sided; see the module docstring."""
    from scipy.stats import mannwhitneyu

    x = [float(v) for v in x if v is not None and math.isfinite(float(v))]
    y = [float(v) for v in y if v is not None and math.isfinite(float(v))]
    if not x or not y:
        raise InvalidParameter("compare needs at least one finite value in each sample")
    cles = common_language(x, y)
    if len(set(x) | set(y)) == 1:
        # all values equal: U's variance is 0 and the test is undefined; nothing differs
        p_less = p_greater = 1.0
    else:
        p_less = float(mannwhitneyu(x, y, alternative="less").pvalue)
        p_greater = float(mannwhitneyu(x, y, alternative="greater").pvalue)
        p_less = 1.0 if math.isnan(p_less) else p_less
        p_greater = 1.0 if math.isnan(p_greater) else p_greater
    return Comparison(len(x), len(y), float(np.median(x)), float(np.median(y)), p_less, p_greater,
                      cles, alpha)


def holm(p_values: Sequence[float]) -> list[float]:
    """Holm-Bonferroni adjusted p-values (same order as given), for many claims at once.

    >>> [round(p, 3) for p in holm([0.01, 0.04, 0.03])]
    [0.03, 0.06, 0.06]
    """
    m = len(p_values)
    order = sorted(range(m), key=lambda i: p_values[i])
    adjusted = [0.0] * m
    running = 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (m - rank) * p_values[i]))
        adjusted[i] = running
    return adjusted
