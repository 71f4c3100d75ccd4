"""The reproduction report: tables, statistics and figures, read from the campaign rows.

Everything here reads results (CSV rows as strings, and a few replayed
:class:`PlanResult` objects for the figures that need a path or pheromone); nothing
here plans.

Examples
--------
>>> from antpath.experiments.paper.report import SeedSummary
>>> s = SeedSummary.of([{"length": "31.5", "optimal_length": "31.5", "first_best_iteration": "7",
...                  "turns": "4", "seconds": "0.006", "found": "True"}])
>>> s.hits, s.first_best_median, s.ms_median
(1, 7.0, 6.0)
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ...errors import CampaignError
from ...grid import GridMap
from ...result import PlanResult
from ..rows import Rows, file_label, group, map_label
from ..rows import floats as _floats
from ..stats import Comparison, compare, holm
from .numbers import label, paper_row

#: a length within this relative distance of the optimum counts as optimal
OPTIMUM_TOLERANCE = 1e-9

def _fmt(x: float | None, digits: int = 4) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    return f"{x:.{digits}f}"


def _num(x: float) -> str:
    """Iterations and turns: whole numbers without '.0', halves kept."""
    return "-" if math.isnan(x) else (f"{x:.0f}" if float(x).is_integer() else f"{x:.1f}")


@dataclass
class SeedSummary:
    """The distribution over seeds of one algorithm (or ablation variant) on one map."""

    n: int
    found: int
    optimum: float
    lengths: list[float]
    first_best: list[float]
    turns: list[float]
    seconds: list[float]

    @classmethod
    def of(cls, rows: Rows) -> SeedSummary:
        optima = set(_floats(rows, "optimal_length"))
        if len(optima) != 1:
            raise CampaignError(f"rows of one map disagree on the optimum: {sorted(optima)}")
        found = [r for r in rows if r.get("found") == "True"]
        return cls(len(rows), len(found), optima.pop(), _floats(found, "length"),
                   _floats(found, "first_best_iteration"), _floats(found, "turns"), _floats(rows, "seconds"))

    @property
    def hits(self) -> int:
        return sum(1 for x in self.lengths if x <= self.optimum * (1 + OPTIMUM_TOLERANCE))

    def _stat(self, values: list[float], fn) -> float:
        return float(fn(values)) if values else math.nan

    @property
    def first_best_median(self) -> float:
        return self._stat(self.first_best, np.median)

    @property
    def first_best_iqr(self) -> tuple[float, float]:
        if not self.first_best:
            return math.nan, math.nan
        q1, q3 = np.percentile(self.first_best, [25, 75])
        return float(q1), float(q3)

    @property
    def ms_median(self) -> float:
        return 1000 * self._stat(self.seconds, np.median)

    def length_cells(self) -> list[str]:
        if not self.lengths:
            return ["-"] * 3
        std = float(np.std(self.lengths, ddof=1)) if len(self.lengths) > 1 else 0.0
        return [_fmt(min(self.lengths)), _fmt(float(np.median(self.lengths))),
                f"{np.mean(self.lengths):.4f} ± {std:.4f}"]

    def first_best_cell(self) -> str:
        q1, q3 = self.first_best_iqr
        return f"{_num(self.first_best_median)} ({_num(q1)}-{_num(q3)})"

    def reached_cell(self) -> str:
        missing = f", {self.n - self.found} found none" if self.found < self.n else ""
        return f"{self.hits}/{self.n}{missing}"


# -- the Table 2/3 analogue -----------------------------------------------------------
MAIN_HEADER = ("algorithm", "exact optimum", "best min", "best median", "best mean ± std",
               "reached optimum", "first-best iteration median (IQR)", "turns median",
               "time median (ms)", "paper's row", "paper's best", "paper's first-best iteration",
               "paper's MATLAB s")


def _table(header: Sequence[str], body: Sequence[Sequence[str]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(row) + " |" for row in body]
    return lines


def main_table(rows: Rows, size: str, algorithms: Sequence[str]) -> list[str]:
    """One map's table: our distribution over seeds beside the paper's single run."""
    by_algorithm = group(rows, "algorithm")
    body = []
    for algorithm in algorithms:
        if (algorithm,) not in by_algorithm:
            continue
        s = SeedSummary.of(by_algorithm[(algorithm,)])
        paper = paper_row(size, algorithm)
        theirs = ["-"] * 4 if paper is None else [
            f"{paper.row} (paper)", f"{paper.best_length:g}", str(paper.first_iteration), f"{paper.matlab_seconds:g}"]
        body.append([label(algorithm), _fmt(s.optimum), *s.length_cells(), s.reached_cell(),
                     s.first_best_cell(), _num(float(np.median(s.turns))) if s.turns else "-",
                     f"{s.ms_median:.1f}", *theirs])
    return _table(MAIN_HEADER, body)


# -- the ablation ---------------------------------------------------------------------
VARIANT_TEXT = {
    "full": "T-IACO as published (all three improvements, stage 2 printed rho0^n)",
    "no_directional": "without the directional factor (formulas 4-5)",
    "no_adaptive_rho": "without adaptive rho (formula 6): fixed rho = rho0",
    "no_high_quality": "without the high-quality ant update (7-9): every ant deposits Q/L",
    "stage2_n_over_ntb": "stage 2 of formula 6 read as rho0^(n/nTb)",
    "stage2_ntb_over_n": "stage 2 of formula 6 read as rho0^(nTb/n)",
}
ABLATION_HEADER = ("variant", "what changes", "best median", "best mean ± std", "reached optimum",
                   "first-best iteration median (IQR)", "turns median",
                   "longer than full T-IACO? p (one-sided)")


def ablation_table(rows: Rows) -> list[str]:
    by_variant = group(rows, "variant")
    full = by_variant.get(("full",))
    body = []
    for (variant,), variant_rows in by_variant.items():
        s = SeedSummary.of(variant_rows)
        cells = s.length_cells()
        p = "-"
        if full is not None and variant != "full" and s.lengths:
            # does switching this off make paths longer? (variant higher than full)
            c = compare(SeedSummary.of(full).lengths, s.lengths)
            p = f"{c.p_value:.3g}"
        body.append([variant, VARIANT_TEXT.get(variant, variant), cells[1], cells[2], s.reached_cell(),
                     s.first_best_cell(), _num(float(np.median(s.turns))) if s.turns else "-", p])
    return _table(ABLATION_HEADER, body)


# -- the paper's claims ---------------------------------------------------------------
@dataclass
class Claim:
    text: str  # the paper's claim, in its words
    column: str  # the per-seed value compared
    what: str  # how the value reads in a sentence
    complex_only: bool = False  # the paper makes it for the 30x30 map only


CLAIMS = (
    Claim("T-IACO converges in fewer iterations", "first_best_iteration", "first-best iteration"),
    Claim("T-IACO finds shorter paths on the complex (30x30) map", "length", "best length", True),
    Claim("T-IACO yields fewer turns", "turns", "number of turns"),
)
COMPARATORS = ("aco", "acs")
#: the readings of T-IACO whose claims are tested, each its own family for the Holm correction
READINGS = ("tiaco", "tiaco-printed", "tiaco-step")


@dataclass
class Test:
    claim: Claim
    map: str
    comparator: str
    result: Comparison
    holm_p: float = math.nan
    reading: str = "tiaco"

    @property
    def verdict(self) -> str:
        r = self.result
        if r.supported and self.holm_p >= r.alpha:
            return "not supported after the Holm correction (uncorrected p < 0.05)"
        return r.verdict

    def sentence(self) -> str:
        r = self.result
        verdict = self.verdict
        return (
            f"On {self.map} ({r.n_x} seeds), {self.reading}: \"{self.claim.text}\" than {label(self.comparator)} "
            f"({self.claim.what}): **{verdict}**: one-sided Mann-Whitney p = {r.p_value:.3g} "
            f"(Holm-adjusted {self.holm_p:.3g}); medians {_num(r.median_x) if self.claim.column != 'length' else _fmt(r.median_x)}"
            f" vs {_num(r.median_y) if self.claim.column != 'length' else _fmt(r.median_y)}; "
            f"P(T-IACO lower) = {r.cles:.2f}, rank-biserial r = {r.rank_biserial:+.2f}."
        )


def claim_tests(rows: Rows, sizes: Mapping[str, str]) -> list[Test]:
    """Every reading x claim x map x comparator the rows allow; Holm-adjusted per reading."""
    tests = []
    by = group(rows, "map", "algorithm")
    maps = list(dict.fromkeys(r["map"] for r in rows))
    for reading in READINGS:
        family = []
        for claim in CLAIMS:
            for m in maps:
                if claim.complex_only and sizes[m] != "30x30":
                    continue
                ours = by.get((m, reading))
                for comparator in COMPARATORS:
                    theirs = by.get((m, comparator))
                    if not ours or not theirs:
                        continue
                    x = [float(r[claim.column]) for r in ours if r["found"] == "True"]
                    y = [float(r[claim.column]) for r in theirs if r["found"] == "True"]
                    if x and y:
                        family.append(Test(claim, map_label(m), comparator, compare(x, y), reading=reading))
        # each reading is its own reproduction of the paper: one family of tests each
        for test, adjusted in zip(family, holm([t.result.p_value for t in family])):
            test.holm_p = adjusted
        tests += family
    return tests


def statistics_section(tests: Sequence[Test]) -> list[str]:
    lines = [
        "Each claim of the paper is tested per map against each comparator with the one-sided "
        "Mann-Whitney U test (H1: T-IACO's values are lower), alpha = 0.05, for each reading of "
        "T-IACO (tiaco, tiaco-printed, tiaco-step), Holm-adjusted over the tests of that reading. "
        "Effect sizes: P(T-IACO lower) is the common-language effect size "
        "(ties count half; 0.5 = no difference) and r = 2P - 1 the rank-biserial correlation. "
        "\"Supported\" means supported on these maps and seeds, nothing more.",
        "",
    ]
    header = ("reading", "claim", "map", "vs", "p (one-sided)", "Holm p", "P(T-IACO lower)", "r", "verdict")
    body = [[t.reading, t.claim.text, t.map, t.comparator, f"{t.result.p_value:.3g}", f"{t.holm_p:.3g}",
             f"{t.result.cles:.2f}", f"{t.result.rank_biserial:+.2f}", t.verdict] for t in tests]
    lines += _table(header, body)
    lines.append("")
    lines += [f"- {t.sentence()}" for t in tests]
    return lines


# -- figures --------------------------------------------------------------------------
def curves(rows: Rows, algorithms: Sequence[str]) -> dict[str, np.ndarray]:
    """Per algorithm, the seeds x iterations best-so-far array from the CSV's JSON column."""
    by = group(rows, "algorithm")
    out = {}
    for algorithm in algorithms:
        if (algorithm,) in by:
            histories = [json.loads(r["best_so_far"]) for r in by[(algorithm,)]]
            out[algorithm] = np.array([[math.nan if v is None else v for v in h] for h in histories], float)
    return out


def median_seed_row(rows: Rows) -> Mapping[str, str]:
    """The run of median quality: rows sorted by (length, first-best iteration, seed), the middle one."""
    def quality(r):
        length = float(r["length"]) if r["found"] == "True" else math.inf
        first = float(r["first_best_iteration"] or math.inf)
        return length, first, int(r["seed"])

    ordered = sorted(rows, key=quality)
    return ordered[(len(ordered) - 1) // 2]


def write_figures(out: Path, map_ref: str, grid: GridMap, rows: Rows, algorithms: Sequence[str],
                  replays: Mapping[str, PlanResult]) -> dict[str, str]:
    """The map's three figures; returns kind -> file name (relative to ``out``)."""
    from ...viz.figures import convergence_figure, path_figure, pheromone_figure

    name, stem = map_label(map_ref), file_label(map_ref)
    optimum = float(rows[0]["optimal_length"])
    files = {"paths": f"paths_{stem}.png", "convergence": f"convergence_{stem}.png",
             "pheromone": f"pheromone_{stem}.png"}
    results = [replays[a] for a in algorithms if a in replays]
    titles = [f"{r.algorithm}, median seed {r.seed}\nlength {r.length:.4f}, {r.turns} turns" if r.found
              else f"{r.algorithm}, median seed {r.seed}\nno path" for r in results]
    size = f"{grid.height}x{grid.width}"
    path_figure(grid, results, out / files["paths"], titles=titles,
                suptitle=f"{name} ({size}): best path of the median-quality seed per algorithm")
    convergence_figure(curves(rows, algorithms), optimum, out / files["convergence"],
                       title=f"{name} ({size}): median best-so-far length over seeds (band: IQR)")
    pheromone_figure(grid, results, out / files["pheromone"],
                     titles=[f"{r.algorithm}, seed {r.seed}" for r in results],
                     suptitle=f"{name}: final pheromone per cell (log scale), median seed")
    return files


# -- the report -----------------------------------------------------------------------
TABLE1_FIELDS = ("ants", "iterations", "alpha", "beta", "q", "initial_pheromone", "rho", "lam", "n_ta", "n_tb",
                 "stage2", "stagnation_a", "stagnation_b")


def settings_lines(rows: Rows, algorithms: Sequence[str]) -> list[str]:
    by = group(rows, "algorithm")
    header = ("algorithm",) + TABLE1_FIELDS
    body = [[a] + [by[(a,)][0].get(f, "") for f in TABLE1_FIELDS] for a in algorithms if (a,) in by]
    return _table(header, body)


def render(
    *,
    command: str,
    main_rows: Rows,
    ablation_rows: Rows,
    maps: Sequence[str],
    sizes: Mapping[str, str],
    algorithms: Sequence[str],
    seeds: Sequence[int],
    figures: Mapping[str, Mapping[str, str]],
) -> str:
    """The text of report.md."""
    lines = [
        "# Reproducing the paper's experiments",
        "",
        f"Generated by `{command}`. Seeds {seeds[0]}-{seeds[-1]} ({len(seeds)} per algorithm and map); "
        "every run also appears in `runs.csv` (main tables) or `ablation.csv`, one row per run, "
        "so every number below can be recomputed from them.",
        "",
        "The paper reports one MATLAB run per algorithm on maps we do not have; its numbers are "
        "printed beside ours and labelled as the paper's. Our `acs` (Ant Colony System) stands in "
        "for its L[9]-IACO row, whose reference is not given; `mmas` has no paper row. Lengths are "
        "in cells (1 straight, sqrt 2 diagonal), under the no-corner-cutting move rule; the exact "
        "optimum is A*'s under the same rule. The first-best iteration is the first "
        "iteration that found the run's own final best: a colony that settles early on a poor "
        "path also scores low, so read it beside the best length.",
        "",
        "## Parameters",
        "",
        *settings_lines(main_rows, algorithms),
        "",
    ]
    by_map = group(main_rows, "map")
    for m in maps:
        rows = by_map.get((m,), [])
        if not rows:
            continue
        name, size = map_label(m), sizes[m]
        paper_size = "its 20x20 map (Table 2)" if size == "20x20" else "its 30x30 map (Table 3)" \
            if size == "30x30" else None
        lines += [f"## {name} ({size})", ""]
        if paper_size:
            lines += [f"The paper's columns are its single runs on {paper_size}.", ""]
        lines += main_table(rows, size, algorithms)
        lines.append("")
        files = figures.get(m, {})
        if files:
            lines += [
                f"![best paths on {name}]({files['paths']})",
                "",
                "Best path of the median-quality seed of each algorithm (seeds ranked by length, "
                "then first-best iteration).",
                "",
                f"![convergence on {name}]({files['convergence']})",
                "",
                f"![pheromone on {name}]({files['pheromone']})",
                "",
            ]
    if ablation_rows:
        lines += ["## Ablation of T-IACO", "",
                  "tiaco with each improvement switched off in turn, and the readings of stage 2 of "
                  "formula 6, on the same seeds. The last column tests whether the variant's best "
                  "lengths are longer than full T-IACO's (one-sided Mann-Whitney).", ""]
        for (m,), rows in group(ablation_rows, "map").items():
            lines += [f"### {map_label(m)} ({sizes[m]})", "", *ablation_table(rows), ""]
    tests = claim_tests(main_rows, sizes)
    lines += ["## The paper's claims, tested", ""]
    lines += statistics_section(tests) if tests else ["(needs tiaco and aco or acs runs)"]
    lines.append("")
    return "\n".join(lines)
