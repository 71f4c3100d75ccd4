"""A cover campaign's runs: one :class:`~antpath.experiments.campaign.RunSpec` per map (or room), radius, ordering and seed.

A spec's ``map`` is the map file, its ``algorithm`` the ordering (``aco``, ``nn2opt``, ...),
its ``seed`` the planner's seed; its parameters say the robot radius in metres, the
``--resolution`` the map is loaded with, whether to run the yardstick, and, for a per-room
run, the room labels file and the room's label. :func:`cover_row` runs one spec with
:func:`antpath.cover` (or :func:`antpath.coverage.per_room.score_room`) and turns the
result into one CSV row: every metric by name, the length ratio, every stage's seconds as
its own column (the keys of ``stage_seconds`` as the planner reports them) and all of them
again as JSON.

A map the robot cannot be planned on at a radius (no admissible cell, or a dock it cannot
leave) is a row too, with ``status`` naming the failure and ``error`` its message, so one
map does not stop a campaign over a hundred. What the planner warns about (floor the robot
cannot enter, ...) goes into the row's ``warnings`` column, each message once, not onto a
worker's stderr.

Examples
--------
>>> from antpath.experiments.cover_bench.maps import CoverMap
>>> specs = cover_specs([CoverMap("plans/a.yaml", "plans/a")], radii_m=[0.15, 0.3], orders=["aco"], seeds=[0])
>>> [(s.algorithm, s.parameters["radius_m"]) for s in specs]
[('aco', 0.15), ('aco', 0.3)]
>>> specs[0].key
'plans/a.yaml|corner|corner|aco|0|radius_m=0.15;yardstick=False|map_label=plans/a'
"""

from __future__ import annotations

import json
import math
import warnings
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

from ...coverage.per_room import cover_metrics, read_room_labels, room_areas, score_room
from ...errors import (
    AntpathWarning,
    InstanceTooLarge,
    InvalidParameter,
    MapTooLarge,
    NothingAdmissible,
    StartNotReachable,
)
from ...grid import GridMap
from ..campaign import TIMING_COLUMNS, RunSpec
from .maps import CoverMap

#: orderings a campaign may name (those of antpath.cover)
ORDERS = ("aco", "nn2opt", "yardstick", "best")
#: failures that belong to one map and radius: recorded as a row, the campaign goes on
PER_MAP_FAILURES = (NothingAdmissible, StartNotReachable, InstanceTooLarge, MapTooLarge)
#: the columns runs.csv leads with; stage_* and count_* columns follow the metrics
METRIC_COLUMNS = ("coverage", "coverage_free", "overlap", "length_m", "length_ratio", "execution_s", "rotations_30",
                  "transit_m", "order_cost", "yardstick_cost", "seconds", "compile_seconds")
LEADING_COLUMNS = ("key", "map_label", "room", "method", "radius_m", "seed", "status", *METRIC_COLUMNS)
TRAILING_COLUMNS = ("area_m2", "sweepable_m2", "tool_width_m", "dock", "size", "resolution", "map", "labels",
                    "stage_seconds", "counts", "error", "warnings")
#: what differs between equal runs (the machine's time), and what names a run's files
COVER_TIMING = (*TIMING_COLUMNS, "stage_seconds")
PATH_COLUMNS = ("key", "map", "labels")


def parse_list(text: str, option: str, kind=float) -> list:
    """``"0.15,0.3"`` -> ``[0.15, 0.3]`` (``kind`` float: positive finite numbers; str: names).

    >>> parse_list("0.3, 0.15,0.3", "--radius-m"), parse_list("aco,nn2opt", "--order", str)
    ([0.3, 0.15], ['aco', 'nn2opt'])

    Raises
    ------
    InvalidParameter
        An empty list, a value that is not a positive number, an unknown ordering.
    """
    from ...cli.numbers import ascii_float

    words = [w.strip() for w in str(text).split(",") if w.strip()]
    if not words:
        raise InvalidParameter(f"{option} needs at least one value, got {text!r}")
    if kind is str:
        bad = [w for w in words if w not in ORDERS]
        if bad:
            raise InvalidParameter(f"{option}: unknown ordering {bad[0]!r}; choose from {', '.join(ORDERS)}")
        return list(dict.fromkeys(words))
    values = []
    for w in words:
        try:
            v = ascii_float(w)
            if not (math.isfinite(v) and v > 0):
                raise ValueError
        except ValueError:
            raise InvalidParameter(f"{option} takes positive numbers (metres) separated by commas, got {w!r}") from None
        values.append(v)
    return list(dict.fromkeys(values))


def cover_specs(maps: Sequence[CoverMap], *, radii_m: Sequence[float], orders: Sequence[str], seeds: Iterable[int],
                yardstick: bool = False, per_room: bool = False, min_room_m2: float = 0.5) -> list[RunSpec]:
    """Every (map, radius, ordering, seed) and, with ``per_room``, every room of every labelled map.

    Raises
    ------
    InvalidParameter
        An unknown ordering, or a labelled map without a room of ``min_room_m2``.
    """
    seeds = list(seeds)
    for order in orders:
        if order not in ORDERS:
            raise InvalidParameter(f"--order: unknown ordering {order!r}; choose from {', '.join(ORDERS)}")
    specs = []
    for m in maps:
        rooms: list[Any] = [""]
        if per_room and m.labels is not None:
            rooms += list(_rooms_of(m, min_room_m2))
        for room in rooms:
            for radius in radii_m:
                params: dict[str, Any] = {"radius_m": float(radius), "yardstick": bool(yardstick)}
                if m.resolution is not None:
                    params["resolution"] = float(m.resolution)
                if room != "":
                    params.update(room=int(room), labels=m.labels, min_room_m2=min_room_m2)
                for order in orders:
                    specs += [RunSpec(m.path, order, seed=s, params=params, tags={"map_label": m.label})
                              for s in seeds]
    return specs


def _rooms_of(m: CoverMap, min_room_m2: float) -> list[int]:
    grid = _grid(m.path, m.resolution)
    areas, _ = room_areas(grid, read_room_labels(m.labels, grid), min_room_m2)
    if not areas:
        raise InvalidParameter(f"room labels {m.labels} hold no room of at least {min_room_m2:g} m^2 of free floor")
    return sorted(areas)


# -- one run -----------------------------------------------------------------------------
#: maps and labels this process has read: (path, resolution) -> GridMap, path -> labels
_GRIDS: dict[tuple[str, Any], GridMap] = {}
_LABELS: dict[tuple[str, str], Any] = {}


def _grid(path: str, resolution: float | None) -> GridMap:
    grid = _GRIDS.get((path, resolution))
    if grid is None:
        from ...io import load_map

        grid = _GRIDS[(path, resolution)] = load_map(path, resolution=resolution)
    return grid


def _labels(path: str, grid: GridMap, map_path: str):
    labels = _LABELS.get((path, map_path))
    if labels is None:
        labels = _LABELS[(path, map_path)] = read_room_labels(path, grid)
    return labels


def _flat(metrics: Mapping[str, Any]) -> dict[str, Any]:
    """Metrics as CSV values: stage_* and count_* columns, JSON copies, the dock as ``row,col``."""
    out = {k: ("" if v is None else v) for k, v in metrics.items() if k not in ("stage_seconds", "counts", "dock")}
    stages = metrics.get("stage_seconds") or {}
    counts = metrics.get("counts") or {}
    out.update({f"stage_{k}": v for k, v in stages.items()})
    out.update({f"count_{k}": v for k, v in counts.items()})
    out["stage_seconds"] = json.dumps(stages, separators=(",", ":")) if stages else ""
    out["counts"] = json.dumps(counts, separators=(",", ":")) if counts else ""
    dock = metrics.get("dock")
    out["dock"] = "" if dock is None else f"{dock[0]},{dock[1]}"
    return out


def cover_row(spec: RunSpec) -> dict[str, Any]:
    """Run one spec and return its row (what every worker calls).

    Raises
    ------
    AntpathError
        A bad option or map (other than the per-map failures recorded in the row).
    """
    from ...coverage import cover

    p = spec.parameters
    grid = _grid(spec.map, p.get("resolution"))
    options = dict(robot_radius_m=p["radius_m"], order=spec.algorithm, seed=spec.seed, yardstick=p["yardstick"])
    room = p.get("room", "")
    row: dict[str, Any] = {"key": spec.key, "map_label": spec.tag_dict.get("map_label", ""), "room": room,
                           "method": spec.algorithm, "radius_m": p["radius_m"], "seed": spec.seed,
                           "size": f"{grid.height}x{grid.width}", "resolution": grid.resolution, "map": spec.map,
                           "labels": p.get("labels", "")}
    # the planner's warnings go into the row: a worker's stderr is no place for them
    with warnings.catch_warnings(record=True) as said:
        warnings.simplefilter("always", AntpathWarning)
        try:
            if room != "":
                scored = score_room(grid, _labels(p["labels"], grid, spec.map), room, **options)
                status = scored.pop("status")
            else:
                scored = cover_metrics(cover(grid, **options))
                scored["area_m2"] = float((~grid.blocked).sum() * grid.resolution ** 2)
                status = "ok"
        except PER_MAP_FAILURES as exc:
            return ordered({**row, "status": type(exc).__name__, "error": _one_line(exc), "warnings": ""})
    row.update(_flat(scored))
    # every row has the error and warnings columns, so any row may be the first
    row.update(status=status, error="", warnings=" | ".join(dict.fromkeys(
        _one_line(w.message) for w in said if issubclass(w.category, AntpathWarning))))
    return ordered(row)


def _one_line(text: object) -> str:
    return " ".join(str(text).split())


def ordered(row: Mapping[str, Any]) -> dict[str, Any]:
    """The row's columns in the campaign's order: leading, stage_*, count_*, trailing, the rest.

    >>> list(ordered({"error": "", "count_rooms": 2, "stage_space": 0.1, "key": "k"}))
    ['key', 'stage_space', 'count_rooms', 'error']

    Raises
    ------
    TypeError
        When ``row`` is not a mapping.
    """
    lead = [c for c in LEADING_COLUMNS if c in row]
    stages = [c for c in row if c.startswith("stage_") and c != "stage_seconds"]
    counts = [c for c in row if c.startswith("count_")]
    trail = [c for c in TRAILING_COLUMNS if c in row]
    rest = [c for c in row if c not in {*lead, *stages, *counts, *trail}]
    return {c: row[c] for c in (*lead, *stages, *counts, *trail, *rest)}


def comparable(rows: Iterable[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """Rows without timing or path columns, sorted by run: equal for the same campaign anywhere.

    Two campaigns that wrote their generated maps into different folders still compare
    (the run is named by its map's label, room, method, radius and seed).

    >>> comparable([{"key": "/a|x", "map": "/a", "labels": "", "map_label": "m", "room": "", "method": "aco",
    ...              "radius_m": "0.15", "seed": "0", "seconds": "1.2", "stage_space": "0.1", "coverage": "0.9"}])
    [{'map_label': 'm', 'room': '', 'method': 'aco', 'radius_m': '0.15', 'seed': '0', 'coverage': '0.9'}]

    Raises
    ------
    KeyError
        When a row lacks one of the run's naming columns.
    """
    drop = {*COVER_TIMING, *PATH_COLUMNS}
    out = [{k: v for k, v in r.items() if k not in drop and not k.startswith("stage_")} for r in rows]
    return sorted(out, key=lambda r: (r["map_label"], str(r["room"]), r["method"], str(r["radius_m"]), str(r["seed"])))
