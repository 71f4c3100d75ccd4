"""``cover``: the whole pipeline, dock to dock, room by room.

space -> rooms -> decomposition -> lanes -> (per room: cost matrix -> ordering) -> assembly
-> evaluation. Rooms are visited in the order of a room-level tour (exact over the rooms'
anchor cells, from and back to the dock); inside each room one generalized TSP orders its
cells' sweep variants. Its node 0 is where the robot arrives in the room (the dock, or the
previous room's last exit) and ``cost[i, 0]`` is the transit from exit ``i`` to the next
room's anchor (to the dock after the last room), so the closed tour of the instance is the
room's sweep followed by the way on. ``order_cost`` sums the chosen method's tour costs over
the rooms, ``yardstick_cost`` the yardstick's on the very same instances.

Examples
--------
>>> import numpy as np
>>> from antpath.grid import GridMap
>>> from antpath.coverage.planner import cover
>>> result = cover(GridMap(np.zeros((12, 16), bool)), robot_radius=1, order="nn2opt", seed=1)
>>> result.coverage, result.path[0].tolist() == result.path[-1].tolist()
(1.0, True)
"""

from __future__ import annotations

import itertools
import math
import time
from contextlib import contextmanager

import numpy as np
from scipy import ndimage

from ..errors import InvalidParameter
from ..grid import GridMap
from ..warmup import warm_once
from . import order as _order_pkg  # noqa: F401  (the package must import before its modules)
from .assemble import PathBuilder, RoomSweep, bad_steps
from .decomposition import boustrophedon
from .edges import perimeter
from .evaluate import evaluate, footprint_passes, path_length_cells, rotations
from .lanes import VARIANTS, lane_spacing, place_lanes, sweep_path
from .order.instance import GTSPInstance, OrderResult
from .result import CoverResult
from .rooms import MAX_ROOM_M2, segment_rooms
from .space import configuration_space
from .transit import MaskGraph

STAGES = ("space", "rooms", "decomposition", "lanes", "cost_matrix", "ordering", "assembly", "evaluation")
ORDERS = ("aco", "nn2opt", "yardstick", "best")


class _Clock:
    def __init__(self) -> None:
        self.seconds = {s: 0.0 for s in STAGES}

    @contextmanager
    def __call__(self, stage: str):
        t0 = time.perf_counter()
        try:
            yield
        finally:
            self.seconds[stage] = self.seconds.get(stage, 0.0) + time.perf_counter() - t0


def cover(grid: GridMap, start=None, *, robot_radius_m=None, robot_radius=None, tool_width_m=None,
          tool_width=None, keepout=None, rooms="auto", sweep_angle="auto", edges: bool = False,
          order: str = "aco", seed: int | None = None, lane_overlap: float = 0.1, speed_mps: float = 0.3,
          turn_speed_radps: float = 0.52, yardstick: bool = True, max_room_m2: float | None = MAX_ROOM_M2,
          hooks: bool = True, **order_parameters) -> CoverResult:
    """Plan a cleaning path over every reachable cell of ``grid``, from the dock and back.

    Parameters
    ----------
    grid : GridMap
    start : (row, col), optional
        The dock; default: see :func:`antpath.coverage.space.configuration_space`.
    robot_radius_m, robot_radius, tool_width_m, tool_width : float
        Radius in metres or cells (default 0.15 m; 1 cell at resolution 1), width (2 r).
    keepout : mask, path or GridMap, optional
        Forbidden cells (Nav2 keepout mask or any map of the same shape).
    rooms : "auto", "none", labels path or int array
        See :func:`antpath.coverage.rooms.segment_rooms`.
    sweep_angle : "auto", 0 or 90
        Lanes along x (0) or y (90); ``auto``: per room, the one quicker to sweep.
    edges : bool
        Perimeter pass around each room first.
    order : "aco", "nn2opt", "yardstick" or "best"
        Ordering method; ``best`` keeps the cheapest of the three per room.
    seed : int, optional
    lane_overlap : float
        Fraction of the tool's swath shared by neighbouring lanes (default 0.1).
    speed_mps, turn_speed_radps : float
        Speeds of the execution time.
    max_room_m2 : float or None
        Rooms above this area are cleaned zone by zone (default 60 m^2; None: never).
    hooks : bool
        Walk the wall strips the joins leave (default); False: about half the turning and
        about 2 % less coverage (docs/coverage.md).
    yardstick : bool
        Solve every instance with the yardstick too (``yardstick_cost``; its time is
        ``stage_seconds["yardstick"]``, outside ``seconds``).
    **order_parameters
        Passed to the ordering solver (colony size, iterations, ...).

    Returns
    -------
    CoverResult

    Raises
    ------
    InvalidParameter
        For an unknown order or sweep angle, or non-positive speeds.
    StartNotReachable, NothingAdmissible, KeepoutMismatch, RoomLabelsMismatch, OutsideMap

    Examples
    --------
    >>> import numpy as np
    >>> from antpath.grid import GridMap
    >>> r = cover(GridMap(np.zeros((10, 10), bool)), (5, 5), robot_radius=1, order="nn2opt")
    >>> r.start, r.counts["rooms"], r.coverage
    ((5, 5), 1, 1.0)
    """
    angles, warm = _check(order, sweep_angle, speed_mps, turn_speed_radps), ensure_compiled()
    clock = _Clock()
    t_start = time.perf_counter()
    with clock("space"):
        space = configuration_space(grid, start, robot_radius=robot_radius, robot_radius_m=robot_radius_m,
                                    tool_width=tool_width, tool_width_m=tool_width_m, keepout=keepout)
    with clock("rooms"):
        labels = segment_rooms(space, rooms, max_room_m2=max_room_m2)
    spacing = lane_spacing(space.radius, space.tool_width, lane_overlap)
    sweeps, cell_labels = _sweeps(space, labels, angles, spacing, speed_mps, turn_speed_radps, clock, edges, hooks)
    plan = _Plan(space, sweeps, order, seed, yardstick, edges, order_parameters, clock)
    plan.run()
    with clock("evaluation"):
        path = plan.builder.path()
        m = evaluate(path, radius=space.radius, sweepable=space.sweepable, free=space.free,
                     resolution=grid.resolution, speed_mps=speed_mps, turn_speed_radps=turn_speed_radps)
    total = time.perf_counter() - t_start - plan.yardstick_seconds - plan.compile_seconds
    options = dict(lane_spacing_cells=spacing, lane_overlap=lane_overlap,
                   rooms=rooms if isinstance(rooms, str) else "labels", sweep_angle=sweep_angle, edges=edges,
                   order=order, speed_mps=speed_mps, turn_speed_radps=turn_speed_radps, keepout=keepout is not None,
                   yardstick=yardstick, max_room_m2=max_room_m2, hooks=hooks, **order_parameters)
    return _result(grid, space, plan, m, labels, cell_labels, options, total, warm, clock, seed)


def _result(grid, space, plan, m, labels, cell_labels, options, total, warm, clock, seed) -> CoverResult:
    """The CoverResult of a finished plan (every figure, count, parameter and mask)."""
    path, segments, sweeps = plan.builder.path(), plan.builder.segments, plan.sweeps
    transit = sum(path_length_cells(path[s.start:s.end + 1]) for s in segments if s.kind == "transit")
    stage = dict(clock.seconds, yardstick=plan.yardstick_seconds)
    counts = dict(m.counts, reachable=int(space.reachable.sum()), rooms=len(sweeps),
                  cells=sum(len(s.lanes) for s in sweeps), lanes=sum(s.n_lanes for s in sweeps),
                  nodes=plan.nodes, points=len(path))
    params = dict(robot_radius_cells=space.radius, robot_radius_m=space.radius * grid.resolution,
                  tool_width_cells=space.tool_width, tool_width_m=space.tool_width * grid.resolution,
                  room_angles=[s.angle for s in sweeps], start_is_default=space.start_is_default, **options)
    return CoverResult(
        path=path, segments=segments, coverage=m.coverage, coverage_free=m.coverage_free, overlap=m.overlap,
        length_m=m.length_m, rotations_30=m.rotations_30, total_rotation_rad=m.total_rotation_rad,
        execution_s=m.execution_s, transit_m=transit * grid.resolution, order=plan.method_name,
        order_cost=plan.order_cost, yardstick_cost=plan.yardstick_cost if options["yardstick"] else None,
        yardstick_method="+".join(sorted(plan.yardstick_methods)), seconds=total, compile_seconds=plan.compile_seconds + warm,
        stage_seconds=stage, seed=seed, start=space.start, resolution=grid.resolution, origin=grid.origin,
        map_name=grid.name, parameters=params, counts=counts, history=plan.history, free=space.free,
        reachable=space.reachable, sweepable=space.sweepable, covered=m.covered, passes=m.passes,
        rooms=labels, cells=cell_labels, forbidden=space.forbidden, instances=plan.instances,
    )


def ensure_compiled() -> float:
    """Compile (or load from numba's cache) the transit and evaluator kernels; seconds it took.

    Returns 0 once done in this process, so ``compile_seconds`` counts it once.

    Raises
    ------
    RuntimeError
        Never (numba compiles fixed signatures).

    Examples
    --------
    >>> ensure_compiled() >= 0.0
    True
    """
    return warm_once(__name__, _warm)


def _warm() -> None:
    """The warm-up: each kernel once on a tiny problem."""
    graph = MaskGraph(np.ones((2, 2), bool))
    graph.distances([(0, 0)], [(1, 1)])
    graph.path((0, 0), (1, 1))
    evaluate(np.array([[0, 0], [1, 1]]), radius=1.0, sweepable=np.ones((2, 2), bool), free=np.ones((2, 2), bool))


def _check(order, sweep_angle, speed, turn_speed) -> tuple[int, ...]:
    if order not in ORDERS:
        raise InvalidParameter(f"order must be one of {', '.join(ORDERS)}, got {order!r}")
    for name, v in (("speed_mps", speed), ("turn_speed_radps", turn_speed)):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
            raise InvalidParameter(f"{name} must be a positive number, got {v!r}")
    if isinstance(sweep_angle, str) and sweep_angle == "auto":
        return (0, 90)
    if sweep_angle in (0, 90) and not isinstance(sweep_angle, bool):
        return (int(sweep_angle),)
    if isinstance(sweep_angle, str) and sweep_angle.strip() in ("0", "90"):
        return (int(sweep_angle),)
    raise InvalidParameter(f"sweep_angle must be 'auto', 0 or 90 (degrees), got {sweep_angle!r}")


def _sweeps(space, labels, angles, spacing, speed, turn_speed, clock,
            edges: bool = False, hooks: bool = True) -> tuple[list[RoomSweep], np.ndarray]:
    """Decompose and lay lanes in every room, choosing the angle per room.

    With ``edges`` the cells the perimeter pass will clean are left out of what hooks and
    joins must reach, so the lanes do not trace those walls a second time.
    """
    out: list[RoomSweep] = []
    cell_labels = np.zeros(space.shape, np.int64)
    res = space.grid.resolution
    for room, box in enumerate(ndimage.find_objects(labels), start=1):
        if box is None:
            continue
        # a margin wide enough for the sweepable strip beyond the room's reachable cells
        margin = math.floor(space.radius + 1e-9) + 1
        box = tuple(slice(max(0, s.start - margin), min(n, s.stop + margin)) for s, n in zip(box, space.shape))
        mask = labels[box] == room
        reach = space.reachable[box]
        sweepable = space.sweepable[box]
        if edges:
            sweepable = sweepable & ~(footprint_passes(perimeter(mask), mask.shape, space.radius) > 0)
        best = None
        for angle in angles:
            transposed = angle == 0
            with clock("decomposition"):
                dec = boustrophedon(mask, transposed)
            with clock("lanes"):
                frame, strip = (reach.T, sweepable.T) if transposed else (reach, sweepable)
                lanes = [place_lanes(c, frame, space.radius, spacing, strip, hooks) for c in dec.cells]
                # estimated sweep time of the cells swept one way (lanes, joins and hooks):
                # walls across the lanes cost hooks, so this prefers lanes along the long walls
                estimate = 0.0
                for cl in lanes:
                    pts, _ = sweep_path(cl, VARIANTS[0])
                    estimate += path_length_cells(pts) * res / speed + rotations(pts)[1] / turn_speed
            if best is None or estimate < best[0] - 1e-9:
                best = (estimate, RoomSweep(room, (box[0].start, box[1].start), transposed, lanes, mask, angle), dec)
        _, sweep, dec = best
        out.append(sweep)
        view = cell_labels[box]
        base = int(cell_labels.max())
        view[dec.labels > 0] = dec.labels[dec.labels > 0] + base
    return out, cell_labels


def _anchor(sweep: RoomSweep) -> tuple[int, int]:
    """The room cell nearest its centroid."""
    rows, cols = np.nonzero(sweep.mask)
    i = int(np.argmin((rows - rows.mean()) ** 2 + (cols - cols.mean()) ** 2))
    return int(rows[i]) + sweep.offset[0], int(cols[i]) + sweep.offset[1]


#: above this many reachable cells the room tour is planned on a coarser grid
COARSE_TOUR_CELLS = 300_000


def tour_distances(reachable: np.ndarray, anchors: list, full: MaskGraph) -> np.ndarray:
    """Transit lengths (cells) between the dock and the rooms' anchors, for the room tour.

    Exact on the reachable set; on maps with more than ``COARSE_TOUR_CELLS`` reachable cells,
    on a grid ``f`` times coarser (a coarse cell is reachable when any of its cells is; 4-
    adjacent cells stay connected), times ``f``: the room order only needs to be good, and
    exact lengths from every anchor would search the whole map once per room.

    Raises
    ------
    InvalidParameter
        Never for anchors on reachable cells.

    Examples
    --------
    >>> import numpy as np
    >>> reach = np.ones((4, 4), bool)
    >>> tour_distances(reach, [(0, 0), (0, 3)], MaskGraph(reach)).tolist()
    [[0.0, 3.0], [3.0, 0.0]]
    """
    n = int(reachable.sum())
    if n <= COARSE_TOUR_CELLS:
        return full.distances(anchors, anchors)
    f = int(math.ceil(math.sqrt(n / (COARSE_TOUR_CELLS / 3))))
    h, w = reachable.shape
    padded = np.zeros((-(-h // f) * f, -(-w // f) * f), bool)
    padded[:h, :w] = reachable
    coarse = padded.reshape(padded.shape[0] // f, f, padded.shape[1] // f, f).any(axis=(1, 3))
    cells = np.asarray(anchors, np.int64) // f
    return MaskGraph(coarse).distances(cells, cells) * f


def room_tour(cost: np.ndarray) -> list[int]:
    """Rooms 1..k in visiting order from the dock (node 0) and back: exact up to 7 rooms, else
    nearest neighbour then 2-opt.

    Raises
    ------
    InvalidParameter
        Never for a square matrix.

    Examples
    --------
    >>> import numpy as np
    >>> pts = np.array([0, 3, 1, 2])       # the dock at 0, rooms at 3, 1 and 2 on a line
    >>> room_tour(np.abs(pts[:, None] - pts[None, :]).astype(float))   # out to 3 and back
    [1, 3, 2]
    """
    k = cost.shape[0] - 1
    if k <= 1:
        return list(range(1, k + 1))

    def length(t):
        seq = [0, *t, 0]
        return sum(cost[a, b] for a, b in zip(seq, seq[1:]))

    if k <= 7:
        return list(min(itertools.permutations(range(1, k + 1)), key=length))
    tour, left = [], set(range(1, k + 1))
    at = 0
    while left:
        at = min(left, key=lambda j: cost[at, j])
        tour.append(at)
        left.remove(at)
    improved = True
    while improved:
        improved = False
        for i in range(len(tour) - 1):
            for j in range(i + 1, len(tour)):
                cand = tour[:i] + tour[i:j + 1][::-1] + tour[j + 1:]
                if length(cand) < length(tour) - 1e-9:
                    tour, improved = cand, True
    return tour


def solve(instance: GTSPInstance, method: str, seed: int | None = None, **params) -> OrderResult:
    """Order one instance with ``method`` (the order package's ``solve_order``, when present).

    A one-cluster instance (a room of one cell) is solved here: its best node is obvious.
    Until ``antpath.coverage.order.solve`` exists, every method falls back to a nearest
    neighbour tour (named ``"<method>-fallback-nn"``).

    Raises
    ------
    InvalidParameter
        From the solver, for bad parameters.

    Examples
    --------
    >>> import numpy as np
    >>> inst = GTSPInstance(cost=np.array([[0, 1, 2], [3, 0, 1], [1, 1, 0.]]), cluster=np.array([0, 1, 1]))
    >>> solve(inst, "nn2opt").tour
    [0, 2]
    """
    t0 = time.perf_counter()
    if instance.n_clusters == 2:
        nodes = instance.members[1]
        loop = instance.cost[0, nodes] + instance.cost[nodes, 0]
        j = int(nodes[int(np.argmin(loop))])
        return OrderResult(method, [0, j], float(loop.min()), time.perf_counter() - t0, seed=seed, optimal=True)
    try:
        from .order.solve import solve_order, yardstick
    except ImportError:
        return _nearest_neighbour(instance, method, seed, t0)
    if method == "yardstick":
        return yardstick(instance)
    return solve_order(instance, method, seed=seed, **params)


def _nearest_neighbour(instance: GTSPInstance, method: str, seed, t0: float) -> OrderResult:
    cost, cluster = instance.cost, instance.cluster
    seen = np.zeros(instance.n_clusters, bool)
    seen[0] = True
    tour, at = [0], 0
    while not seen.all():
        row = np.where(seen[cluster], np.inf, cost[at])
        at = int(np.argmin(row))
        tour.append(at)
        seen[cluster[at]] = True
    return OrderResult(f"{method}-fallback-nn", tour, instance.tour_cost(tour), time.perf_counter() - t0, seed=seed)


class _Plan:
    """Rooms one at a time: instance, ordering, then the room's part of the path."""

    def __init__(self, space, sweeps, order, seed, yardstick, edges, params, clock) -> None:
        with clock("cost_matrix"):
            self.full = MaskGraph(space.reachable)
        self.space, self.sweeps = space, sweeps
        self.order, self.seed, self.use_yardstick, self.edges = order, seed, yardstick, edges
        self.params, self.clock = params, clock
        self.builder = PathBuilder()
        self.order_cost = 0.0
        self.yardstick_cost = 0.0
        self.yardstick_seconds = 0.0
        self.compile_seconds = 0.0
        self.yardstick_methods: set[str] = set()
        self.method_name = order
        self.history: list[dict] | None = None
        self.nodes = 0
        self.instances: list[GTSPInstance] = []  # one per room, in visiting order

    def run(self) -> None:
        res = self.space.grid.resolution
        dock = self.space.start
        with self.clock("cost_matrix"):
            anchors = [dock] + [_anchor(s) for s in self.sweeps]
            d = tour_distances(self.space.reachable, anchors, self.full)
        with self.clock("ordering"):
            visit = room_tour(d)
        at = dock
        self.builder.add("transit", np.array([dock]))
        for i, k in enumerate(visit):
            target = anchors[visit[i + 1]] if i + 1 < len(visit) else dock
            at = self._room(self.sweeps[k - 1], at, target, res)
        with self.clock("assembly"):
            self.builder.add("transit", self.full.path(at, dock))

    def _room(self, sweep: RoomSweep, at, target, res: float):
        if self.edges:
            with self.clock("assembly"):
                at = self._edge(sweep, at)
        with self.clock("cost_matrix"):
            instance, entries, exits = self._instance(sweep, at, target, res)
        self.nodes += instance.n_nodes
        self.instances.append(instance)
        chosen = self._order(instance)
        with self.clock("assembly"):
            for node in chosen.tour[1:]:
                cell, variant = divmod(node - 1, 4)
                entry = tuple(entries[node - 1].tolist())
                prev = chosen.tour[chosen.tour.index(node) - 1]
                self.builder.add("transit", self.full.path(at, entry, instance.cost[prev, node] / res))
                pts, pieces = sweep.sweep(cell, variant)
                self.builder.add("lane", pts, pieces)
                at = tuple(exits[node - 1].tolist())
        return at

    def _instance(self, sweep: RoomSweep, at, target, res: float):
        entries, exits = sweep.ends()
        n = len(entries) + 1
        cost = np.zeros((n, n))
        cost[0, 1:] = self.full.distances([at], entries)[0]
        cost[1:, 0] = self.full.distances([target], exits)[0]  # moves are symmetric
        room = MaskGraph(sweep.mask, sweep.offset)
        ux, inv_x = np.unique(exits, axis=0, return_inverse=True)
        ue, inv_e = np.unique(entries, axis=0, return_inverse=True)
        inner = room.distances(ux, ue)
        cost[1:, 1:] = inner[np.ravel(inv_x)][:, np.ravel(inv_e)]
        cluster = np.concatenate([[0], 1 + np.arange(n - 1) // 4])
        lanes = sum(cl.lane_cells() for cl in sweep.lanes) * res
        return GTSPInstance(cost=cost * res, cluster=cluster, sweep_cost=lanes), entries, exits

    def _order(self, instance: GTSPInstance) -> OrderResult:
        methods = ("aco", "nn2opt", "yardstick") if self.order == "best" else (self.order,)
        results = []
        with self.clock("ordering"):
            for method in methods:
                r = solve(instance, method, seed=self.seed, **({} if method == "yardstick" else self.params))
                self.compile_seconds += r.compile_seconds
                results.append(r)
        chosen = min(results, key=lambda r: r.cost)
        ys = [r for r in results if r.method.startswith("yardstick")]
        if self.use_yardstick and not ys:
            # the yardstick is a measuring stick, not part of planning: timed apart
            t0 = time.perf_counter()
            ys = [solve(instance, "yardstick")]
            self.yardstick_seconds += time.perf_counter() - t0
        if ys:
            self.yardstick_cost += ys[0].cost
            self.yardstick_methods.add(ys[0].method)
        self.order_cost += chosen.cost
        if chosen.history:
            self.history = (self.history or []) + list(chosen.history)
        return chosen

    def _edge(self, sweep: RoomSweep, at):
        loop = perimeter(sweep.mask) + np.array(sweep.offset)
        if len(loop) < 3:  # a room of one cell (or two): nothing to go round
            return at
        loop = loop[:-1]
        i = int(np.argmin(((loop - np.array(at)) ** 2).sum(1)))
        loop = np.concatenate([loop[i:], loop[:i], loop[i:i + 1]])
        self.builder.add("transit", self.full.path(at, tuple(loop[0].tolist())))
        self.builder.add("edge", self._repaired(loop))
        return tuple(loop[0].tolist())

    def _repaired(self, pts: np.ndarray) -> np.ndarray:
        """Replace steps that cut a corner (or jump) by exact transits."""
        bad = bad_steps(pts, self.space.reachable)
        if not len(bad):
            return pts
        out, last = [], 0
        for i in bad.tolist():
            out.append(pts[last:i + 1])
            out.append(self.full.path(tuple(pts[i].tolist()), tuple(pts[i + 1].tolist()))[1:-1])
            last = i + 1
        out.append(pts[last:])
        return np.concatenate(out)
