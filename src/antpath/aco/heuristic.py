"""The heuristic eta on directed edges: goal distance, step length, directional factor.

Every heuristic here depends only on the current cell i, the candidate j and the goal E,
so eta of each directed edge (i, move) is fixed for a run: it is computed once, here,
with numpy, and the kernel only reads ``eta ** beta``.

- ``distance="goal"`` (default, NOTES 2): d = Euclidean distance from j to E, in cells.
- ``distance="step"``: d = length of the step i -> j (the paper's printed 1/d_ij).
- ``directional=True`` (formulas 4-5): eta = 1 / (d + phi), phi = 360/theta for theta != 0,
  0.1 for theta = 0, where theta is the angle at j between j->i and j->E
  (``direction_reading="interior"``, NOTES 3.1) or its supplement, the deviation of the
  move from the goal direction (``"deviation"``).
- Without the directional factor eta = 1 / d, with d floored at ``GOAL_DISTANCE_FLOOR``
  so the goal itself gets a large finite eta (1 / 0.1 = 10, the value formula 5 gives it).

Examples
--------
>>> import numpy as np
>>> from antpath.grid import GridMap
>>> from antpath.aco.heuristic import edge_heuristic, directional_factor
>>> g = GridMap(np.zeros((3, 3), dtype=bool))
>>> eta = edge_heuristic(g.neighbours().cells, 3, g.index((2, 2)))
>>> round(float(eta[g.index((1, 1)), 3]), 4)     # SE from the centre lands on the goal: 1/0.1
10.0
>>> directional_factor(180.0), directional_factor(90.0)
(2.0, 4.0)
"""

from __future__ import annotations

import numpy as np

from ..grid import MOVE_COST, MOVES

#: d at the goal itself (formula 5's theta = 0 case gives phi = 0.1 there too)
GOAL_DISTANCE_FLOOR = 0.1
#: phi where j == E (formula 5, theta = 0)
PHI_AT_GOAL = 0.1
#: smallest theta in degrees, for a candidate straight away from the goal (true 0 degrees)
THETA_FLOOR_DEG = 1e-3

DISTANCES = ("goal", "step")
DIRECTION_READINGS = ("interior", "deviation")


def directional_factor(theta_deg):
    """phi = 360 / theta (formula 5), theta floored at ``THETA_FLOOR_DEG``; vectorised."""
    theta = np.maximum(np.asarray(theta_deg, dtype=float), THETA_FLOOR_DEG)
    phi = 360.0 / theta
    return float(phi) if np.ndim(phi) == 0 else phi


def candidate_angle(current, candidate, goal, reading: str = "interior"):
    """theta in degrees at ``candidate`` j between j->i and j->E (arrays of (row, col)).

    ``reading="deviation"`` gives 180 - theta: the angle between the move i->j and the
    direction j->E. Computed with atan2(|cross|, dot), exact 0 for collinear cells.
    """
    current, candidate, goal = (np.asarray(a, dtype=float) for a in (current, candidate, goal))
    back = current - candidate
    ahead = goal - candidate
    cross = back[..., 0] * ahead[..., 1] - back[..., 1] * ahead[..., 0]
    dot = (back * ahead).sum(axis=-1)
    theta = np.degrees(np.arctan2(np.abs(cross), dot))
    return 180.0 - theta if reading == "deviation" else theta


def edge_heuristic(
    moves: np.ndarray,
    width: int,
    goal: int,
    *,
    distance: str = "goal",
    directional: bool = False,
    direction_reading: str = "interior",
) -> np.ndarray:
    """eta on every directed edge, shape (cells, 8); 0 where there is no move."""
    n = moves.shape[0]
    rows, cols = np.divmod(np.arange(n), width)
    current = np.stack([rows, cols], axis=-1)[:, None, :].repeat(8, axis=1).astype(float)
    candidate = current + MOVES[None, :, :]
    goal_rc = np.array(divmod(goal, width), dtype=float)
    if distance == "goal":
        d = np.hypot(candidate[..., 0] - goal_rc[0], candidate[..., 1] - goal_rc[1])
    else:
        d = np.broadcast_to(MOVE_COST[None, :], (n, 8)).astype(float)
    at_goal = (candidate[..., 0] == goal_rc[0]) & (candidate[..., 1] == goal_rc[1])
    if directional:
        theta = candidate_angle(current, candidate, goal_rc, direction_reading)
        phi = np.where(at_goal, PHI_AT_GOAL, directional_factor(theta))
        eta = 1.0 / (d + phi)
    else:
        eta = 1.0 / np.maximum(d, GOAL_DISTANCE_FLOOR)
    eta[moves < 0] = 0.0
    return eta
