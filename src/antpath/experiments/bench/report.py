"""``bench.md``: success, gap, time and deadlocks per map and variant, from the CSV rows only.

Rows are the strings :func:`antpath.experiments.campaign.read_rows` returns. A run *succeeds* when it
found a path; the gap statistics are over the successful runs (a run without a path has
no length to compare), so read them beside the success rate. The deadlock share of a
colony run is the fraction of its ant walks that ended stuck (every neighbour already
visited) rather than at the goal.

Examples
--------
>>> rows = [{"map": "/b/mapf/maze.map", "label": "tiaco", "algorithm": "tiaco", "found": f,
...          "gap": g, "seconds": "0.01", "deadlock_share": d, "scen": "s", "scen_index": "0"}
...         for f, g, d in (("True", "0.1", "0.5"), ("False", "", "1.0"))]
>>> s = summarize(rows)[0]
>>> s.map, s.label, s.found, s.runs, s.gap_median, s.deadlock_median
('mapf/maze', 'tiaco', 1, 2, 0.1, 0.75)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ...planner import algorithm_names
from ..rows import Rows, group, map_label
from ..rows import floats as _floats
from ..rows import median as _median
from .runs import ABSOLUTE_TOLERANCE, BACKTRACK_SUFFIX, RELATIVE_TOLERANCE

#: the group of every row in the overall table
ALL_MAPS = "all maps"


def label_order(label: str) -> tuple:
    """Exact planners first, then the colony presets in their order, plain before remedy."""
    base = label.removesuffix(BACKTRACK_SUFFIX)
    names = algorithm_names()
    return (names.index(base) if base in names else len(names), base, label.endswith(BACKTRACK_SUFFIX))


@dataclass
class BenchSummary:
    """One map (or all maps) and one variant: how often a path, how good, how fast."""

    map: str
    label: str
    scenarios: int
    runs: int
    found: int
    gap_median: float  # over the runs that found a path
    gap_p90: float
    seconds_median: float  # over every run
    deadlock_median: float  # colony variants only (nan for exact planners)

    @property
    def success(self) -> float:
        return self.found / self.runs if self.runs else math.nan

    @classmethod
    def of(cls, map_name: str, label: str, rows: Rows) -> BenchSummary:
        gaps = [float(r["gap"]) for r in rows if r["found"] == "True" and r.get("gap", "") != ""]
        return cls(
            map=map_name,
            label=label,
            scenarios=len({(r["scen"], r["scen_index"]) for r in rows}),
            runs=len(rows),
            found=sum(r["found"] == "True" for r in rows),
            gap_median=_median(gaps),
            gap_p90=float(np.percentile(gaps, 90)) if gaps else math.nan,
            seconds_median=_median(_floats(rows, "seconds")),
            deadlock_median=_median(_floats(rows, "deadlock_share")),
        )


def summarize(rows: Rows, *, per_map: bool = True) -> list[BenchSummary]:
    """One :class:`BenchSummary` per map and variant (or per variant over all maps)."""
    key = (lambda r: (map_label(r["map"]), r["label"])) if per_map else (lambda r: (ALL_MAPS, r["label"]))
    groups = group(rows, key=key)
    order = sorted(groups, key=lambda k: (k[0], label_order(k[1])))
    return [BenchSummary.of(m, label, groups[(m, label)]) for m, label in order]


@dataclass(frozen=True)
class Disagreement:
    """A scenario whose published optimum differs from the exact one computed here."""

    scen: str
    index: int
    bucket: str
    start: str
    goal: str
    published: float
    exact: float | None  # None: no path at all on the map as read

    def line(self) -> str:
        where = f"{self.scen} scenario {self.index} (bucket {self.bucket}, start {self.start}, goal {self.goal})"
        if self.exact is None:
            return f"{where}: published optimum {self.published:.8g} but no path exists"
        return (f"{where}: published optimum {self.published:.8g} but the exact optimum is "
                f"{self.exact:.8g} (difference {self.published - self.exact:+.3g})")


def disagreements(rows: Rows) -> list[Disagreement]:
    """Each scenario (once, whatever its runs) whose published optimum is not ours."""
    seen: dict[tuple[str, int], Disagreement] = {}
    for r in rows:
        if r.get("published_agrees") != "False":
            continue
        index = int(r["scen_index"])
        exact = float(r["optimal_length"]) if r.get("optimal_length", "") != "" else None
        seen.setdefault((r["scen"], index), Disagreement(
            r["scen"], index, r["bucket"], r["start"], r["goal"], float(r["published_optimum"]), exact))
    return sorted(seen.values(), key=lambda d: (d.scen, d.index))


# -- markdown -------------------------------------------------------------------------
def _pct(x: float) -> str:
    return "-" if math.isnan(x) else f"{100 * x:.1f}%"


def _gap(x: float) -> str:
    return "-" if math.isnan(x) else f"{100 * x:.2f}%"


def _ms(x: float) -> str:
    return "-" if math.isnan(x) else f"{1e3 * x:.1f}"


def _share(x: float) -> str:
    return "-" if math.isnan(x) else f"{x:.3f}"


def summary_table(summaries: Sequence[BenchSummary]) -> str:
    """The per-map-and-variant table (markdown)."""
    lines = ["| map | algorithm | scenarios | runs | success | median gap | p90 gap | median ms "
             "| median deadlock share |",
             "|---|---|---|---|---|---|---|---|---|"]
    for s in summaries:
        lines.append(f"| {s.map} | {s.label} | {s.scenarios} | {s.runs} | {s.found}/{s.runs} ({_pct(s.success)}) "
                     f"| {_gap(s.gap_median)} | {_gap(s.gap_p90)} | {_ms(s.seconds_median)} "
                     f"| {_share(s.deadlock_median)} |")
    return "\n".join(lines)


def matrix_table(summaries: Sequence[BenchSummary]) -> str:
    """Maps down, variants across, each cell ``success % / median gap``: plain vs remedy at a glance."""
    labels = sorted({s.label for s in summaries}, key=label_order)
    maps = sorted({s.map for s in summaries})
    cell = {(s.map, s.label): s for s in summaries}
    lines = ["| map | " + " | ".join(labels) + " |", "|---|" + "---|" * len(labels)]
    for m in maps:
        cells = []
        for label in labels:
            s = cell.get((m, label))
            cells.append("" if s is None else f"{_pct(s.success)} / {_gap(s.gap_median)}")
        lines.append(f"| {m} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def length_quarter(rows: Rows) -> dict[tuple[str, str], int]:
    """Each scenario's quarter (0-3) of its file's bucket range: 3 holds the longest problems.

    Buckets grow with the optimal length, so the quarter says how long a problem is
    relative to the others on its map, whatever the map's size.
    """
    top: dict[str, int] = {}
    for r in rows:
        top[r["scen"]] = max(top.get(r["scen"], 0), int(r["bucket"]))
    return {(r["scen"], r["scen_index"]): min(3, 4 * int(r["bucket"]) // (top[r["scen"]] + 1)) for r in rows}


def quarter_table(rows: Rows) -> str:
    """Success per variant in each quarter of the bucket range: where the plain rule breaks."""
    quarter = length_quarter(rows)
    groups = group(rows, key=lambda r: (r["label"], quarter[(r["scen"], r["scen_index"])]))
    labels = sorted({label for label, _ in groups}, key=label_order)
    lines = ["| algorithm | shortest quarter | second | third | longest quarter |", "|---|---|---|---|---|"]
    for label in labels:
        cells = []
        for q in range(4):
            members = groups.get((label, q), [])
            found = sum(r["found"] == "True" for r in members)
            cells.append(f"{found}/{len(members)} ({_pct(found / len(members))})" if members else "-")
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def disagreement_section(found: Sequence[Disagreement], scenarios: int) -> str:
    rule = (f"|published - exact| <= {ABSOLUTE_TOLERANCE:g}, or <= {RELATIVE_TOLERANCE:g} x exact "
            "for files printing fewer than 8 decimals")
    if not found:
        return (f"All {scenarios} published optima agree with the exact optimum computed here ({rule}).")
    lines = [f"## WARNING: {len(found)} of {scenarios} published optima disagree with the exact optimum",
             "",
             f"Tolerance: {rule}. The gaps below are to the exact optimum, not the published one.",
             "",
             "| scen | scenario | bucket | start | goal | published | exact | published - exact |",
             "|---|---|---|---|---|---|---|---|"]
    for d in found:
        exact = "no path" if d.exact is None else f"{d.exact:.8g}"
        diff = "-" if d.exact is None else f"{d.published - d.exact:+.3g}"
        lines.append(f"| {d.scen} | {d.index} | {d.bucket} | {d.start} | {d.goal} | {d.published:.8g} "
                     f"| {exact} | {diff} |")
    return "\n".join(lines)


def format_report(rows: Rows, command: str | None = None) -> str:
    """The whole ``bench.md``: disagreements first, then all maps, then per map."""
    scenarios = len({(r["scen"], r["scen_index"]) for r in rows})
    seeds = sorted({r["seed"] for r in rows}, key=lambda s: (len(s), s))
    parts = ["# antpath bench", ""]
    if command:
        parts += ["Regenerate with:", "", "```", command, "```", ""]
    parts += [disagreement_section(disagreements(rows), scenarios), "",
              f"{len(rows)} runs: {scenarios} scenarios x variants x {len(seeds)} seeds. Success: runs that "
              "found a path. Gap: length / exact optimum - 1, over the runs that found one. Deadlock "
              "share: deadlocked walks / (ants x iterations), colonies only.", "",
              "## All maps", "", summary_table(summarize(rows, per_map=False)), "",
              "## Success by problem length", "",
              "Each file's bucket range cut in four quarters (buckets grow with the optimal length).", "",
              quarter_table(rows), "",
              "## Success / median gap by map", "", matrix_table(summarize(rows)), "",
              "## Per map and algorithm", "", summary_table(summarize(rows)), ""]
    return "\n".join(parts)
