"""A separation problem set up from a World: the grid graph, start cells, goal edges, the
initial cable's word and the boundary-arc pieces, with every bad input refused (InputError)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from topocli.errors import InputError
from topocli.search.distances import plain_distances
from topocli.search.classes import build_graph
from topocli.search.graph import GridGraph
from topocli.separate.conditions import Enclose, separating_targets
from topocli.topology.homotopy import Word, hurewicz, reduce_word
from topocli.topology.rays import RaySet
from topocli.world.geometry import obstacle_shape
from topocli.world.model import World

LEFT, RIGHT = 1, 2
SIDE_NAMES = {LEFT: "left", RIGHT: "right"}


@dataclass
class Problem:
    """Everything the planners share (built once by ``build_problem``)."""

    world: World
    graph: GridGraph
    kinds: list[str]
    enclose: Enclose
    starts: tuple[tuple[float, float], tuple[float, float]]
    start_v: tuple[int, int]
    stub_letters: tuple[Word, Word]
    stub_cost: tuple[float, float]
    cable: list[tuple[float, float]]
    cable_word: Word
    side_of: bytearray
    goals: dict[int, list[int]]
    edge_x: dict[int, float]
    down_key: list[int]
    down_vectors: list[tuple[int, ...]]
    bottom_H: dict[tuple[int, int], tuple[int, ...]]
    dist: tuple[dict[int, np.ndarray], dict[int, np.ndarray]]
    radius: float
    targets: list[tuple[int, ...]] = field(default_factory=list)
    joined: list[list[str]] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    @property
    def rays(self) -> RaySet:
        return self.graph.rays

    @property
    def n(self) -> int:
        return self.graph.rays.n

    @property
    def cable_H(self) -> tuple[int, ...]:
        return hurewicz(self.cable_word, self.n)

    def arc_H(self, v1: int, v2: int) -> tuple[int, ...]:
        """H of the boundary arc from robot 2's final cell v2 to robot 1's final cell v1."""
        d1 = self.down_vectors[self.down_key[v1]]
        d2 = self.down_vectors[self.down_key[v2]]
        b = self.bottom_H[(self.side_of[v2], self.side_of[v1])]
        return tuple(x2 + bb - x1 for x1, x2, bb in zip(d1, d2, b))

    def arc_points(self, p1: tuple[float, float], p2: tuple[float, float], s1: int, s2: int) -> np.ndarray:
        """The boundary arc as a polyline from p2 (robot 2, side s2) to p1 (robot 1, side s1)."""
        ws = self.world.workspace
        x2 = ws.xmin if s2 == LEFT else ws.xmax
        x1 = ws.xmin if s1 == LEFT else ws.xmax
        return np.array([p2, (x2, p2[1]), (x2, ws.ymin), (x1, ws.ymin), (x1, p1[1]), p1], dtype=float)


def build_problem(world: World, enclose: Enclose = "either", resolution: float | None = None) -> Problem:
    """Check a world for ``separate`` and set up its planning structures.

    Parameters
    ----------
    world
        Two robots with starts, red/blue objects and the initial cable (robot 1 to robot 2).
    enclose
        Colour to enclose (``either`` accepts both).
    resolution
        Grid cell size (default: the world's).

    Raises
    ------
    InputError
        Raster worlds, fewer than two robots, a missing cable or one not joining the starts,
        objects overlapping each other / the robots / the boundary, a cable crossing an object,
        a colour with no member, or no way to reach opposite goal edges.
    """
    import shapely

    if world.raster is not None:
        raise InputError("separate needs vector objects, not an occupancy grid map", field="obstacles",
                         hint="give the objects as disks or polygons with kind red or blue")
    if len(world.robots) < 2 or any(r.start is None for r in world.robots[:2]):
        raise InputError("separate needs two robots with start positions", field="robots",
                         hint="list two robots, each with a start")
    if len(world.robots) > 2:
        raise InputError("separate plans for exactly two robots", field="robots")
    if not world.obstacles:
        raise InputError("no objects to separate", field="obstacles")
    kinds = [ob.kind or "" for ob in world.obstacles]
    for colour in ("red", "blue"):
        if colour not in kinds:
            raise InputError(f"no object of colour {colour!r}", field="obstacles",
                             hint="give at least one red and one blue object (kind: red / kind: blue)")
    starts = (tuple(map(float, world.robots[0].start)), tuple(map(float, world.robots[1].start)))
    radius = max(r.radius for r in world.robots[:2])
    ws = world.workspace
    box = shapely.box(ws.xmin, ws.ymin, ws.xmax, ws.ymax)
    shapes = [obstacle_shape(ob) for ob in world.obstacles]
    for i, (ob, s) in enumerate(zip(world.obstacles, shapes)):
        if not box.buffer(-1e-9 * max(ws.width, ws.height)).contains(s):
            raise InputError(f"object {ob.id!r} touches or leaves the workspace boundary",
                             field=f"obstacles.{i}", hint="the goal edges and the boundary arc must be free")
        for j in range(i):
            if s.intersects(shapes[j]):
                raise InputError(f"objects {world.obstacles[j].id!r} and {ob.id!r} overlap",
                                 field=f"obstacles.{i}", hint="move them apart")
    for k, robot in enumerate(world.robots[:2]):
        disk = shapely.Point(robot.start).buffer(robot.radius) if robot.radius > 0 else shapely.Point(robot.start)
        for i, s in enumerate(shapes):
            if disk.intersects(s):
                raise InputError(f"robot {robot.id!r} overlaps object {world.obstacles[i].id!r} at its start",
                                 field=f"robots.{k}.start", hint="move the robot or the object")
    if world.cable is None or len(world.cable) < 2:
        raise InputError("no initial cable", field="cable",
                         hint="give the cable as a polyline from robot 1's start to robot 2's start")
    cable = [tuple(map(float, p)) for p in world.cable]
    tol = 1e-6 * max(ws.width, ws.height)
    if math.dist(cable[0], starts[0]) > tol or math.dist(cable[-1], starts[1]) > tol:
        raise InputError("the cable must start at robot 1's start and end at robot 2's start",
                         field="cable", hint=f"first point {starts[0]}, last point {starts[1]}")
    cable[0], cable[-1] = starts[0], starts[1]
    line = shapely.LineString(cable)
    for i, s in enumerate(shapes):
        if line.intersects(s):
            raise InputError(f"the initial cable crosses object {world.obstacles[i].id!r}", field="cable",
                             hint="route the cable around the objects")
    if not all(ws.contains(p) for p in cable):
        raise InputError("the cable leaves the workspace", field="cable")

    graph = build_graph(world, resolution, None, radius)
    starts_v = []
    for k, p in enumerate(starts):
        v = graph.vertex_at(p)
        if v is None:
            raise InputError(f"robot {world.robots[k].id!r} starts in a blocked cell at this resolution",
                             field=f"robots.{k}.start", hint="move it or use a finer --resolution")
        starts_v.append(v)
    rays = graph.rays
    try:
        cable_word = reduce_word(rays.polyline_letters(np.asarray(cable)))
    except ValueError as exc:
        raise InputError(f"the cable: {exc}", field="cable") from None
    stubs, stub_cost = [], []
    for p, v in zip(starts, starts_v):
        c = tuple(graph.coords(v))
        stubs.append(rays.segment_letters(p, c))
        stub_cost.append(math.dist(p, c))

    occ = graph.occupancy
    xs, ys = occ.centers()
    ny, nx = occ.shape
    free = ~occ.blocked
    cols_ok = np.nonzero((xs - ws.xmin >= radius) & (ws.xmax - xs >= radius))[0]
    side_of = bytearray(graph.n_cells)
    goals: dict[int, list[int]] = {LEFT: [], RIGHT: []}
    edge_x: dict[int, float] = {}
    if len(cols_ok):
        for side, col in ((LEFT, int(cols_ok[0])), (RIGHT, int(cols_ok[-1]))):
            rows = np.nonzero(free[:, col])[0]
            edge_x[side] = float(xs[col])
            for r in rows:
                v = int(r) * nx + col
                side_of[v] = side
                goals[side].append(v)
    dist = ({}, {})
    for side in (LEFT, RIGHT):
        d = plain_distances(graph, goals[side]) if goals[side] else np.full(graph.n_cells, np.inf)
        for k in range(2):
            dist[k][side] = d
    v1, v2 = starts_v
    ok_lr = np.isfinite(dist[0][LEFT][v1]) and np.isfinite(dist[1][RIGHT][v2])
    ok_rl = np.isfinite(dist[0][RIGHT][v1]) and np.isfinite(dist[1][LEFT][v2])
    if not (ok_lr or ok_rl):
        raise InputError("the robots cannot reach opposite goal edges (left and right) of the workspace",
                         field="robots", hint="clear a way to the left and right edges or use a finer --resolution")

    # Boundary-arc pieces: from a goal cell sideways to its edge and down to the bottom corner.
    down_vectors: list[tuple[int, ...]] = [(0,) * rays.n]
    index = {down_vectors[0]: 0}
    down_key = [0] * graph.n_cells
    for side in (LEFT, RIGHT):
        x_edge = ws.xmin if side == LEFT else ws.xmax
        for v in goals[side]:
            c = graph.coords(v)
            pts = np.array([c, (x_edge, c[1]), (x_edge, ws.ymin)])
            H = hurewicz(rays.polyline_letters(pts), rays.n)
            down_key[v] = index.setdefault(H, len(down_vectors))
            if down_key[v] == len(down_vectors):
                down_vectors.append(H)
    bottom_H = {}
    for a in (LEFT, RIGHT):
        for b in (LEFT, RIGHT):
            xa = ws.xmin if a == LEFT else ws.xmax
            xb = ws.xmin if b == LEFT else ws.xmax
            bottom_H[(a, b)] = hurewicz(rays.segment_letters((xa, ws.ymin), (xb, ws.ymin)), rays.n)
    joined = joined_objects(graph, world, cable)
    index_of = {ob.id: i for i, ob in enumerate(world.obstacles)}
    targets = [t for t in separating_targets(kinds, enclose)
               if all(len({t[index_of[o]] for o in group}) == 1 for group in joined)]
    notes = list(world.notes)
    for m in graph.moves:
        notes.append(f"reference point of {m.obstacle} moved from ({m.old[0]:.6g}, {m.old[1]:.6g}) to "
                     f"({m.new[0]:.6g}, {m.new[1]:.6g}) so that no grid vertex lies on its ray")
    if world.robots[0].radius != world.robots[1].radius:
        notes.append(f"both robots plan on one grid inflated by the larger radius {radius:g}")
    return Problem(world=world, graph=graph, kinds=kinds, enclose=enclose, starts=starts,  # type: ignore[arg-type]
                   start_v=(v1, v2), stub_letters=(tuple(stubs[0]), tuple(stubs[1])),
                   stub_cost=(stub_cost[0], stub_cost[1]), cable=cable, cable_word=cable_word,
                   side_of=side_of, goals=goals, edge_x=edge_x, down_key=down_key,
                   down_vectors=down_vectors, bottom_H=bottom_H, dist=dist, radius=radius, targets=targets,
                   joined=joined, notes=notes)


def joined_objects(graph: GridGraph, world: World, cable: list[tuple[float, float]]) -> list[list[str]]:
    """Groups of objects that lie in one connected blob of blocked cells (8-connected, as
    diagonal moves need both side cells free) which neither the initial cable nor the workspace
    border touches. Every curve the robots can drag the cable into winds equally about the
    objects of such a group (the final cable is homotopic to -tau1 . C . tau2, which lies in the
    robots' free space), so no separating configuration splits a group."""
    from scipy.ndimage import label

    occ = graph.occupancy
    labels, count = label(occ.blocked, structure=np.ones((3, 3), dtype=bool))
    if count == 0:
        return []
    excluded = set(np.unique(np.concatenate([labels[0], labels[-1], labels[:, 0], labels[:, -1]])).tolist())
    pts = np.asarray(cable, float)
    step = occ.resolution / 4.0
    for a, b in zip(pts[:-1], pts[1:]):
        k = max(1, int(np.ceil(np.hypot(*(b - a)) / step)))
        for t in np.linspace(0.0, 1.0, k + 1):
            cell = occ.cell_of(tuple(a + t * (b - a)))
            if cell is not None:
                excluded.add(int(labels[cell]))
    groups: dict[int, list[str]] = {}
    for ob, p in zip(world.obstacles, graph.rays.points):
        cell = occ.cell_of((float(p[0]), float(p[1])))
        lab = int(labels[cell]) if cell is not None else 0
        if lab and lab not in excluded:
            groups.setdefault(lab, []).append(ob.id)  # type: ignore[arg-type]
    return [g for g in groups.values() if len(g) > 1]
