"""``report.md`` of a cover campaign, read from the CSV rows only.

Sections: the summary per ordering and radius (medians over the whole-map runs), the
orderings head to head on the same (map, radius, seed), the per-room evaluation (mean over
rooms beside the area-weighted figure, when the maps have room labels), the worst runs and
rooms each with the command that reproduces it, the failed runs, and the per-map table.

Examples
--------
>>> rows = [{"map_label": "m", "room": "", "method": "aco", "radius_m": "0.15", "seed": "0", "status": "ok",
...          "coverage": "0.98", "overlap": "1.2", "length_ratio": "1.3", "execution_s": "600", "seconds": "0.5",
...          "sweepable_m2": "40", "map": "m.yaml", "labels": "", "yardstick_cost": "", "resolution": "0.05"}]
>>> print(summary_table(rows).splitlines()[2])
| aco | 0.15 | 1 | 0 | 98.0 | 98.0 | 1.20 | 1.30 | 10.0 | 0.50 | 0.50 |
"""

from __future__ import annotations

import json
import math
import os
import shlex
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from ..rows import floats, group, median

Rows = Sequence[Mapping[str, str]]
#: how many worst runs and rooms the report names
WORST = 5


def _map_rows(rows: Rows) -> list[Mapping[str, str]]:
    return [r for r in rows if r.get("room", "") == ""]


def _room_rows(rows: Rows) -> list[Mapping[str, str]]:
    return [r for r in rows if r.get("room", "") != ""]


def _ok(rows: Rows) -> list[Mapping[str, str]]:
    return [r for r in rows if r.get("status") == "ok"]


def _quantile(values: Sequence[float], q: float) -> float:
    return float(np.quantile(values, q)) if values else math.nan


def _f(x: float, form: str = "{:.2f}") -> str:
    return "-" if x is None or (isinstance(x, float) and math.isnan(x)) else form.format(x)


def _groups(rows: Rows) -> dict:
    """Rows by (method, radius), methods in first-seen order, radii ascending."""
    by = group(rows, "method", "radius_m")
    methods = list(dict.fromkeys(k[0] for k in by))
    return {k: by[k] for k in sorted(by, key=lambda k: (methods.index(k[0]), float(k[1])))}


# -- tables ------------------------------------------------------------------------------
def summary_table(rows: Rows) -> str:
    """Per ordering and radius, over the whole-map runs: medians of every figure (markdown).

    Raises
    ------
    KeyError
        When a row lacks ``method`` or ``radius_m``.
    """
    lines = ["| ordering | radius m | runs | failed | coverage % median | coverage % p10 | overlap | length ratio "
             "| execution min | plan s median | plan s p90 |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for (method, radius), runs in _groups(_map_rows(rows)).items():
        ok = _ok(runs)
        cov = [100 * v for v in floats(ok, "coverage")]
        secs = floats(ok, "seconds")
        lines.append(
            f"| {method} | {float(radius):g} | {len(runs)} | {len(runs) - len(ok)} | {_f(median(cov), '{:.1f}')} "
            f"| {_f(_quantile(cov, 0.1), '{:.1f}')} | {_f(median(floats(ok, 'overlap')))} "
            f"| {_f(median(floats(ok, 'length_ratio')))} | {_f(median(floats(ok, 'execution_s')) / 60, '{:.1f}')} "
            f"| {_f(median(secs))} | {_f(_quantile(secs, 0.9))} |")
    return "\n".join(lines)


def head_to_head(rows: Rows) -> str:
    """The first ordering against each other one on the same (map, radius, seed): who drives less.

    >>> rows = [{"map_label": "m", "room": "", "radius_m": "1", "seed": "0", "status": "ok", "method": m,
    ...          "length_m": l, "coverage": "1"} for m, l in (("aco", "90"), ("nn2opt", "100"))]
    >>> print(head_to_head(rows).splitlines()[-1])
    | aco vs nn2opt | 1 | 1 | 0 | -10.0 | 0.00 |

    Raises
    ------
    KeyError
        When a row lacks the run's naming columns.
    """
    ok = _ok(_map_rows(rows))
    methods = list(dict.fromkeys(r["method"] for r in ok))
    if len(methods) < 2:
        return ""
    by_run = group(ok, "map_label", "radius_m", "seed")
    lines = ["| pair | runs | first shorter | second shorter | median length difference % | median coverage "
             "difference (points) |", "|---|---|---|---|---|---|"]
    first = methods[0]
    for other in methods[1:]:
        diffs, cov = [], []
        for runs in by_run.values():
            a = next((r for r in runs if r["method"] == first), None)
            b = next((r for r in runs if r["method"] == other), None)
            if a is not None and b is not None:
                diffs.append(100 * (float(a["length_m"]) / float(b["length_m"]) - 1))
                cov.append(100 * (float(a["coverage"]) - float(b["coverage"])))
        shorter = sum(d < 0 for d in diffs)
        longer = sum(d > 0 for d in diffs)
        lines.append(f"| {first} vs {other} | {len(diffs)} | {shorter} | {longer} | {_f(median(diffs), '{:.1f}')} "
                     f"| {_f(median(cov))} |")
    return "\n".join(lines)


def room_table(rows: Rows) -> str:
    """Per ordering and radius: mean over rooms and area-weighted, beside the whole-map runs ("" without rooms).

    Raises
    ------
    KeyError
        When a room row lacks ``area_m2``.
    """
    from ...coverage.per_room import summarize_rooms

    rooms = _room_rows(rows)
    if not rooms:
        return ""
    labelled = {r["map_label"] for r in rooms}
    whole = _groups([r for r in _ok(_map_rows(rows)) if r["map_label"] in labelled])
    lines = ["| ordering | radius m | rooms | robot fits | coverage % mean over rooms | area-weighted | whole-map runs "
             "| free-floor coverage % mean | area-weighted | whole-map runs | length ratio mean | area-weighted "
             "| execution min mean | plan s mean |", "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    pct = lambda x: _f(100 * x, "{:.1f}")  # noqa: E731
    for (method, radius), runs in _groups(rooms).items():
        mean, weighted = summarize_rooms(runs)
        maps = whole.get((method, radius), [])
        on_maps = {c: np.mean(floats(maps, c)) if maps else math.nan for c in ("coverage", "coverage_free")}
        fits = sum(r["status"] == "ok" for r in runs)
        lines.append(
            f"| {method} | {float(radius):g} | {len(runs)} | {fits} | {pct(mean['coverage'])} | {pct(weighted['coverage'])} "
            f"| {pct(on_maps['coverage'])} | {pct(mean['coverage_free'])} | {pct(weighted['coverage_free'])} "
            f"| {pct(on_maps['coverage_free'])} | {_f(mean['length_ratio'])} | {_f(weighted['length_ratio'])} "
            f"| {_f(mean['execution_s'] / 60, '{:.1f}')} | {_f(mean['seconds'])} |")
    return "\n".join(lines)


def warnings_section(rows: Rows, n: int = 2 * WORST) -> str:
    """How many runs the planner warned about, and the first ``n`` of them ("" when none).

    >>> rows = [{"map_label": "m", "room": "", "method": "aco", "radius_m": "0.3", "warnings": "a | b"},
    ...         {"map_label": "m", "room": "2", "method": "aco", "radius_m": "0.3", "warnings": ""}]
    >>> print(warnings_section(rows))
    1 of 2 runs carry warnings (column `warnings` of runs.csv):
    <BLANKLINE>
    | map | room | ordering | radius m | warnings |
    |---|---|---|---|---|
    | m | - | aco | 0.3 | a; b |

    Raises
    ------
    KeyError
        When a row with warnings lacks the run's naming columns.
    """
    said = [r for r in rows if r.get("warnings", "")]
    if not said:
        return ""
    lines = [f"{len(said)} of {len(rows)} runs carry warnings (column `warnings` of runs.csv)"
             + (f"; the first {n}:" if len(said) > n else ":"), "",
             "| map | room | ordering | radius m | warnings |", "|---|---|---|---|---|"]
    lines += [f"| {r['map_label']} | {r.get('room', '') or '-'} | {r['method']} | {r['radius_m']} "
              f"| {r['warnings'].replace(' | ', '; ')} |" for r in said[:n]]
    return "\n".join(lines)


def per_map_table(rows: Rows) -> str:
    """One line per map and radius: its floor, then per ordering coverage % / length ratio / plan s (medians).

    Raises
    ------
    KeyError
        When a row lacks the run's naming columns.
    """
    runs = _map_rows(rows)
    methods = list(dict.fromkeys(r["method"] for r in runs))
    lines = ["| map | radius m | sweepable m^2 | " + " | ".join(f"{m}: coverage % / ratio / s" for m in methods) + " |",
             "|---|---|---|" + "---|" * len(methods)]
    for (label, radius), cell in sorted(group(runs, "map_label", "radius_m").items(), key=lambda kv: (kv[0][0], float(kv[0][1]))):
        ok = _ok(cell)
        parts = []
        for m in methods:
            mine = [r for r in ok if r["method"] == m]
            if not mine:
                parts.append("failed" if any(r["method"] == m for r in cell) else "-")
                continue
            parts.append(f"{100 * median(floats(mine, 'coverage')):.1f} / {median(floats(mine, 'length_ratio')):.2f} "
                         f"/ {median(floats(mine, 'seconds')):.2f}")
        sweep = median(floats(ok, "sweepable_m2"))
        lines.append(f"| {label} | {float(radius):g} | {_f(sweep, '{:.1f}')} | " + " | ".join(parts) + " |")
    return "\n".join(lines)


# -- the worst runs and how to see them again -------------------------------------------
def _shown(path: str) -> str:
    """A path as the report prints it: relative to the working folder when under it."""
    try:
        rel = os.path.relpath(path)
    except ValueError:
        return path
    return path if rel.startswith("..") else rel


def reproduce_command(row: Mapping[str, str]) -> str:
    """The command that plans this row's run again (``antpath cover`` for a map, Python for a room).

    >>> reproduce_command({"map": "/x/a.png", "method": "aco", "radius_m": "0.3", "seed": "2", "room": "",
    ...                    "resolution": "0.05", "yardstick_cost": ""})
    'antpath cover /x/a.png --robot-radius-m 0.3 --order aco --seed 2 --no-yardstick --resolution 0.05'

    Raises
    ------
    KeyError
        When the row lacks ``map``, ``method``, ``radius_m`` or ``seed``.
    """
    path = _shown(row["map"])
    ros = Path(path).suffix.lower() in (".yaml", ".yml")
    yardstick = row.get("yardstick_cost", "") != ""
    if row.get("room", "") == "":
        words = ["antpath", "cover", path, "--robot-radius-m", row["radius_m"], "--order", row["method"],
                 "--seed", row["seed"]]
        words += [] if yardstick else ["--no-yardstick"]
        words += [] if ros else ["--resolution", row["resolution"]]
        return shlex.join(words)
    text = json.dumps  # double quotes inside, so the shell's single quotes stay plain
    load = f"load_map({text(path)})" if ros else f"load_map({text(path)}, resolution={row['resolution']})"
    code = (f"from antpath import load_map; from antpath.coverage.per_room import score_room; "
            f"print(score_room({load}, {text(_shown(row['labels']))}, {row['room']}, robot_radius_m={row['radius_m']}, "
            f"order={text(row['method'])}, seed={row['seed']}, yardstick={yardstick}))")
    return shlex.join(["python", "-c", code])


def worst_table(rows: Rows, n: int = WORST) -> str:
    """The ``n`` lowest-coverage runs (longest length ratio first among equals), maps then rooms.

    Raises
    ------
    KeyError
        When a row lacks a metric column.
    """
    lines = ["| map | room | ordering | radius m | seed | coverage % | overlap | length ratio | reproduce |",
             "|---|---|---|---|---|---|---|---|---|"]
    for part in (_map_rows(rows), _room_rows(rows)):
        ok = [r for r in _ok(part) if r.get("length_ratio", "") != ""]
        ok.sort(key=lambda r: (float(r["coverage"]), -float(r["length_ratio"])))
        for r in ok[:n]:
            lines.append(f"| {r['map_label']} | {r.get('room', '') or '-'} | {r['method']} | {r['radius_m']} "
                         f"| {r['seed']} | {100 * float(r['coverage']):.2f} | {float(r['overlap']):.2f} "
                         f"| {float(r['length_ratio']):.2f} | `{reproduce_command(r)}` |")
    return "\n".join(lines)


def failed_table(rows: Rows) -> str:
    """Every run that could not be planned, with its reason ("" when none failed).

    Raises
    ------
    KeyError
        When a row lacks ``status``.
    """
    failed = [r for r in rows if r["status"] != "ok"]
    if not failed:
        return ""
    lines = ["| map | room | ordering | radius m | seed | status | error |", "|---|---|---|---|---|---|---|"]
    for r in failed:
        lines.append(f"| {r['map_label']} | {r.get('room', '') or '-'} | {r['method']} | {r['radius_m']} | {r['seed']} "
                     f"| {r['status']} | {r.get('error', '')} |")
    return "\n".join(lines)


def format_report(rows: Rows, command: str | None = None, figure: str | None = None) -> str:
    """The whole ``report.md``.

    Raises
    ------
    KeyError
        When the rows are not a cover campaign's.

    Examples
    --------
    >>> format_report([], "antpath cover-bench x").splitlines()[0]
    '# antpath cover-bench: coverage planners over floor plans'
    """
    whole = _map_rows(rows)
    maps = len({r["map_label"] for r in whole})
    seeds = len({r["seed"] for r in whole})
    parts = ["# antpath cover-bench: coverage planners over floor plans", ""]
    if command:
        parts += ["Regenerate with:", "", "```", command, "```", ""]
    parts += [f"{len(whole)} whole-map runs ({maps} maps x orderings x radii x {seeds} seeds) and "
              f"{len(rows) - len(whole)} per-room runs. Coverage: covered sweepable / sweepable floor; overlap: "
              "mean passes over covered cells; length ratio: path length / (sweepable area / tool width), 1 being "
              "one pass of the tool with no transit; execution: length / speed + rotation / turn speed; plan s: "
              "planning time without compilation (docs/coverage.md). Medians over the runs that were planned.", "",
              "## Summary", "", summary_table(rows), ""]
    if figure:
        parts += [f"![per-ordering distributions]({figure})", ""]
    duel = head_to_head(rows)
    if duel:
        parts += ["## Orderings head to head", "",
                  "The same map, radius and seed; length difference = first / second - 1.", "", duel, ""]
    rooms = room_table(rows)
    if rooms:
        parts += ["## Per-room evaluation", "",
                  "Each room of the labels planned alone (the room is the map, outside it is obstacle, the dock "
                  "nearest its centre; docs/coverage.md). Mean over rooms: every room counts once; area-weighted: "
                  "each by its floor area; whole-map runs: the mean of the whole-map runs on the same maps. Coverage "
                  "is of the sweepable floor, free-floor coverage of all the room's free floor (what the robot cannot "
                  "reach lowers it). A room the robot does not fit in scores 0.", "", rooms, ""]
    parts += ["## Worst runs", "", "Lowest coverage first; each line's command plans it again.", "", worst_table(rows), ""]
    failed = failed_table(rows)
    if failed:
        parts += ["## Runs that could not be planned", "", failed, ""]
    said = warnings_section(rows)
    if said:
        parts += ["## Warnings", "", said, ""]
    parts += ["## Per map", "", "Medians over seeds.", "", per_map_table(rows), "",
              "<!-- antpath bench: cover campaign report (antpath cover-bench) -->", ""]
    return "\n".join(parts)
