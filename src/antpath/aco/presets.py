"""The colony presets: each a :class:`ColonyConfig` that composes the rules.

- ``aco``: basic ACO (formulas 1-3): goal-distance heuristic, fixed rho = rho0,
  every arrived ant deposits Q / L.
- ``tiaco``: the paper's improved algorithm (T-IACO): directional factor (formulas 4-5),
  adaptive rho (formula 6, printed stage-2 reading), high-quality ant update (7-9).
- ``acs``: Ant Colony System (Dorigo and Gambardella 1997), standing in for the paper's
  L[9]-IACO row ("a new mechanism of local and global pheromone updating"):
  q0 = 0.9, local update xi = 0.1, global update of the best-so-far walk with rho = 0.1.
- ``mmas``: Max-Min Ant System (Stuetzle and Hoos 2000): iteration-best deposit,
  pheromone bounded by [tau_min, tau_max], rho = 0.1.
- ``tiaco-step``: not the paper's default reading but a named variant of it (see
  docs/tiaco-yonlux.md): d in formula 4 is the step length i -> j (the paper's printed
  d_ij) and rho is fixed at 0.1; directional factor and high-quality update as ``tiaco``.
  It reaches the optimum of yonlux_30x30 in 78 of seeds 0-79 where ``tiaco`` reaches 12.
- ``tiaco-printed``: the paper as printed, nothing added: ``tiaco`` with d in formula 4
  the step length i -> j (the printed d_ij); Table 1 and formula 6 (adaptive rho from
  rho0 = 0.6) unchanged. Fast (median first optimum at iteration 9.5 on yonlux_30x30)
  but less reliable (44 of seeds 0-79 at the optimum there).

All take Table 1's ants, iterations, alpha, beta and Q; ACS and MMAS set tau_0
automatically (``initial_pheromone=0``) because their updates assume a tau_0 on the scale
of Q / L, not Table 1's 8.

Examples
--------
>>> from antpath.aco.presets import PRESETS
>>> sorted(PRESETS)
['aco', 'acs', 'mmas', 'tiaco', 'tiaco-printed', 'tiaco-step']
>>> PRESETS["tiaco"].directional, PRESETS["tiaco"].evaporation, PRESETS["tiaco"].deposit
(True, 'adaptive', 'ranked')
"""

from __future__ import annotations

from .config import ColonyConfig

PRESETS: dict[str, ColonyConfig] = {
    "aco": ColonyConfig(label="aco"),
    "tiaco": ColonyConfig(label="tiaco", directional=True, evaporation="adaptive", deposit="ranked"),
    "acs": ColonyConfig(
        label="acs", deposit="acs", q0=0.9, local_xi=0.1, rho=0.1, initial_pheromone=0.0
    ),
    "mmas": ColonyConfig(label="mmas", deposit="mmas", rho=0.1, initial_pheromone=0.0),
    "tiaco-step": ColonyConfig(
        label="tiaco-step", directional=True, distance="step", evaporation="fixed", rho=0.1, deposit="ranked"
    ),
    "tiaco-printed": ColonyConfig(
        label="tiaco-printed", directional=True, distance="step", evaporation="adaptive", deposit="ranked"
    ),
}

#: the three improvements of tiaco and the field that switches each off
TIACO_IMPROVEMENTS = {
    "directional": {"directional": False},
    "adaptive_rho": {"evaporation": "fixed"},
    "high_quality": {"deposit": "all"},
}
