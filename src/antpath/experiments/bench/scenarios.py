"""Which MovingAI problems a benchmark runs: ``.scen`` files, their maps, a fair sample.

A MovingAI ``.scen`` file sorts its problems into buckets by optimal length (bucket b
holds lengths in [4b, 4b + 4) for most sets), usually 10 per bucket. Running every
problem of every file is hours of colony runs, so a benchmark takes K per bucket, picked
deterministically (the centres of K equal slices of the bucket, in file order), so the
same command always runs the same problems and the hardest buckets are always in.

Examples
--------
>>> from antpath.io.movingai import Scenario
>>> scen = [Scenario(b, "m.map", 4, 4, (0, 0), (1, 1), 1.0, 8) for b in (0, 0, 0, 0, 1, 1)]
>>> sample_per_bucket(scen, 2)
[1, 3, 4, 5]
>>> sample_per_bucket(scen, 1)
[2, 5]
>>> parse_buckets("0-2,7")
frozenset({0, 1, 2, 7})
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import NamedTuple

from ...errors import InvalidParameter, MapNotFound
from ...io.movingai import Scenario, read_scen, scen_map_path


class BenchScenario(NamedTuple):
    """One sampled problem: its ``.scen`` file, its index there, the problem, its map."""

    scen: Path
    index: int  # position among the file's scenarios (0-based, version line not counted)
    scenario: Scenario
    map_path: Path

    @property
    def map_label(self) -> str:
        """``dao/arena``: the map's folder and stem, which names a MovingAI map uniquely."""
        return f"{self.map_path.parent.name}/{self.map_path.stem}"


def scen_files(paths: Iterable[str | Path]) -> list[Path]:
    """The ``.scen`` files named: a file as is, a folder as every ``*.scen`` under it.

    Sorted within a folder and without duplicates, so a benchmark's order is stable.
    """
    out: dict[Path, None] = {}
    for given in paths:
        path = Path(given)
        if path.is_dir():
            found = sorted(path.rglob("*.scen"))
            if not found:
                raise InvalidParameter(f"{path} holds no .scen file (searched every folder under it)")
            out.update(dict.fromkeys(p.resolve() for p in found))
        elif path.is_file():
            out[path.resolve()] = None
        else:
            raise MapNotFound(f"scenario file or folder {path} not found")
    return list(out)


def sample_per_bucket(scenarios: Sequence[Scenario], k: int) -> list[int]:
    """Indices of ``k`` scenarios per bucket: the centres of ``k`` equal slices of each.

    Deterministic and spread over the bucket (not its first ``k``, which MovingAI
    generators often fill with near-duplicates); a bucket with ``k`` or fewer gives all.
    """
    if k < 1:
        raise InvalidParameter(f"--per-bucket must be >= 1, got {k}")
    by_bucket: dict[int, list[int]] = {}
    for i, s in enumerate(scenarios):
        by_bucket.setdefault(s.bucket, []).append(i)
    picked = []
    for members in by_bucket.values():
        n = len(members)
        if n <= k:
            picked.extend(members)
        else:
            picked.extend(members[(2 * j + 1) * n // (2 * k)] for j in range(k))
    return sorted(picked)


def spread(items: Sequence, n: int) -> list:
    """``n`` items evenly spaced over ``items``, both ends kept (``n == 1``: the last).

    Used to thin a file's buckets: the last is the hardest, the one worth keeping.

    >>> spread(list(range(10)), 3)
    [0, 4, 9]
    """
    m = len(items)
    if n < 1:
        raise InvalidParameter(f"--max-scenarios must be >= 1, got {n}")
    if n >= m:
        return list(items)
    if n == 1:
        return [items[-1]]
    return [items[round(i * (m - 1) / (n - 1))] for i in range(n)]


def parse_buckets(text: str | None) -> frozenset[int] | None:
    """``"0-3,10"`` -> the set of buckets {0, 1, 2, 3, 10}; None keeps every bucket."""
    if text is None:
        return None
    buckets: set[int] = set()
    try:
        for part in text.replace(" ", "").split(","):
            low, _, high = part.partition("-")
            first = int(low)
            last = int(high) if high else first
            if first < 0 or last < first:
                raise ValueError
            buckets.update(range(first, last + 1))
    except ValueError:
        raise InvalidParameter(
            f"--buckets must be bucket numbers and ranges such as 0-3,10, got {text!r}"
        ) from None
    return frozenset(buckets)


def collect(
    paths: Iterable[str | Path],
    *,
    per_bucket: int = 1,
    buckets: frozenset[int] | None = None,
    max_scenarios: int | None = None,
    max_cells: int | None = None,
) -> tuple[list[BenchScenario], list[str]]:
    """The sampled problems of every ``.scen`` file named, and notes on files skipped.

    Per file: keep the ``buckets`` asked for, take ``per_bucket`` per bucket
    (:func:`sample_per_bucket`), then at most ``max_scenarios`` evenly spread over the
    buckets (:func:`spread`). A file whose map has more than ``max_cells`` cells is
    skipped with a note. The map is resolved beside the scenario file
    (:func:`antpath.io.movingai.scen_map_path`), as MovingAI lays them out.
    """
    chosen: list[BenchScenario] = []
    notes: list[str] = []
    for scen in scen_files(paths):
        scenarios = read_scen(scen)
        if not scenarios:
            notes.append(f"{scen}: no scenarios, skipped")
            continue
        first = scenarios[0]
        if max_cells is not None and first.width * first.height > max_cells:
            notes.append(f"{scen}: map {first.height}x{first.width} has more than {max_cells} cells, skipped")
            continue
        kept = [i for i, s in enumerate(scenarios) if buckets is None or s.bucket in buckets]
        picked = [kept[j] for j in sample_per_bucket([scenarios[i] for i in kept], per_bucket)]
        if max_scenarios is not None:
            picked = spread(picked, max_scenarios)
        if not picked:
            notes.append(f"{scen}: no scenario in the buckets asked for, skipped")
            continue
        # one lookup per file: every line of a MovingAI .scen names the same map
        map_path = scen_map_path(scen, first)
        for i in picked:
            s = scenarios[i]
            if s.map_name != first.map_name:
                map_path_i = scen_map_path(scen, s)
            else:
                map_path_i = map_path
            chosen.append(BenchScenario(scen, i, s, map_path_i))
    return chosen, notes
