"""Colony parameters on the command line and in TOML config files.

Every :class:`ColonyConfig` field becomes a flag (``ants`` -> ``--ants``, ``n_ta`` ->
``--n-ta``); booleans get ``--name`` / ``--no-name``. Three ablation switches turn off
each improvement of ``tiaco``: ``--no-directional``, ``--no-adaptive-rho``,
``--no-high-quality``. ``--config FILE.toml`` reads the same names (flat, or under a
``[colony]`` table, or both; every key must be a colony parameter, and no other table is
allowed); flags given on the command line win over the file.

Examples
--------
>>> import argparse
>>> from antpath.cli.colony_options import add_colony_arguments, colony_parameters
>>> parser = argparse.ArgumentParser()
>>> add_colony_arguments(parser)
>>> colony_parameters(parser.parse_args(["--ants", "20", "--no-adaptive-rho"]))
{'ants': 20, 'evaporation': 'fixed'}
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import fields
from pathlib import Path
from typing import Any

from ..aco.config import DEPOSITS, EVAPORATIONS, STAGE2_READINGS, ColonyConfig
from ..aco.heuristic import DIRECTION_READINGS, DISTANCES
from ..errors import InvalidParameter

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

_HELP = {
    "ants": "ants per iteration, M (Table 1: 50)",
    "iterations": "iterations, N (Table 1: 80)",
    "alpha": "pheromone weight alpha (Table 1: 1)",
    "beta": "heuristic weight beta (Table 1: 7)",
    "q": "pheromone intensity Q (Table 1: 10)",
    "initial_pheromone": "initial pheromone tau_0 (Table 1: 8; 0 = automatic, as ACS and MMAS use)",
    "rho": "evaporation rho, or rho0 of the adaptive schedule (Table 1: 0.6)",
    "lam": "lambda of the rank weights, formulas 8-9 (Table 1: 0.7)",
    "n_ta": "nTa: last iteration of stage 1 of formula 6 (Table 1: 20)",
    "n_tb": "nTb: last iteration of stage 2 of formula 6 (Table 1: 60)",
    "distance": "d in the heuristic: 'goal' (candidate to goal) or 'step' (step length)",
    "directional": "use the directional factor of formulas 4-5 (tiaco: on)",
    "direction_reading": "theta of formula 5: 'interior' (angle at the candidate) or 'deviation'",
    "evaporation": "'fixed' rho or 'adaptive' rho(n) of formula 6",
    "stage2": "reading of stage 2 of formula 6: printed rho0^n, n_over_ntb, ntb_over_n",
    "stagnation_a": "Ta: iterations without improvement that trigger stage 2",
    "stagnation_b": "Tb: iterations without improvement that trigger stage 3",
    "deposit": "'all' ants (formulas 2-3), 'ranked' high-quality ants (7-9), 'acs' or 'mmas'",
    "weakening": "weaken long paths with formula 9 (ranked deposit)",
    "weaken_after": "iteration after which formula 9 applies (0 = nTb)",
    "q0": "probability of taking the best move outright (ACS; 0 = formula 1 only)",
    "local_xi": "ACS local update strength xi (0 = none)",
    "p_best": "MMAS p_best, which sets tau_min",
    "tau_floor": "smallest pheromone on any edge",
    "backtrack": "a deadlocked ant steps back along its walk instead of being dropped (not in the paper)",
    "max_steps": "longest walk in moves (0 = number of free cells)",
}
_CHOICES = {
    "distance": DISTANCES,
    "direction_reading": DIRECTION_READINGS,
    "evaporation": EVAPORATIONS,
    "stage2": STAGE2_READINGS,
    "deposit": DEPOSITS,
}
_TYPES = {"int": int, "float": float, "str": str}
ABLATIONS = {
    "no_adaptive_rho": {"evaporation": "fixed"},
    "no_high_quality": {"deposit": "all"},
}


def _fields():
    return [f for f in fields(ColonyConfig) if f.name != "label"]


def add_colony_arguments(parser: argparse.ArgumentParser) -> None:
    """Add a 'colony parameters' group with one flag per :class:`ColonyConfig` field."""
    group = parser.add_argument_group(
        "colony parameters", "override the preset's values (defaults: the paper's Table 1)"
    )
    group.add_argument("--config", metavar="FILE.toml", help="read colony parameters from a TOML file")
    for f in _fields():
        flag = "--" + f.name.replace("_", "-")
        if f.type == "bool":
            group.add_argument(flag, dest=f.name, action=argparse.BooleanOptionalAction, default=None,
                               help=_HELP.get(f.name))
        else:
            group.add_argument(flag, dest=f.name, type=_TYPES[f.type], default=None,
                               choices=_CHOICES.get(f.name), metavar=None if f.name in _CHOICES else f.name.upper(),
                               help=_HELP.get(f.name))
    group.add_argument("--no-adaptive-rho", action="store_true",
                       help="ablation: fixed rho instead of formula 6")
    group.add_argument("--no-high-quality", action="store_true",
                       help="ablation: every arrived ant deposits Q/L instead of formulas 7-9")


def read_config(path: str | Path) -> dict[str, Any]:
    """Colony parameters from a TOML file; unknown keys are an error."""
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise InvalidParameter(f"config file {path} not found") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InvalidParameter(f"cannot read config file {path}: {exc}") from None
    except tomllib.TOMLDecodeError as exc:
        raise InvalidParameter(f"config file {path} is not valid TOML: {exc}") from None
    return _colony_keys(data, path)


def _colony_keys(data: dict[str, Any], path: Path) -> dict[str, Any]:
    """One rule for a config file: every key is a colony parameter, at the top or under ``[colony]``."""
    known = {f.name for f in _fields()}
    table = data.pop("colony", {})
    if not isinstance(table, dict):
        raise InvalidParameter(f"config file {path}: 'colony' must be a table ([colony]) of colony parameters, "
                               f"got {table!r}")
    for where, keys in (("", data), ("[colony] ", table)):
        unknown = sorted(set(keys) - known)
        if unknown:
            tables = [k for k in unknown if isinstance(keys[k], dict)]
            what = f"unknown table [{', '.join(tables)}]" if tables and where == "" else \
                f"unknown key {where}{', '.join(unknown)}"
            raise InvalidParameter(f"config file {path}: {what}; known keys (at the top or under [colony]): "
                                   f"{', '.join(sorted(known))}")
    twice = sorted(set(data) & set(table))
    if twice:
        raise InvalidParameter(f"config file {path}: {', '.join(twice)} given both at the top and under [colony]; "
                               "keep one")
    return {**data, **table}


def colony_parameters(args: argparse.Namespace) -> dict[str, Any]:
    """The colony overrides named by parsed arguments: config file first, flags on top."""
    params: dict[str, Any] = {}
    if getattr(args, "config", None):
        params.update(read_config(args.config))
    for f in _fields():
        value = getattr(args, f.name, None)
        if value is not None:
            params[f.name] = value
    for switch, change in ABLATIONS.items():
        if getattr(args, switch, False):
            params.update(change)
    return params
