"""The K cheapest classes between two points: the library call behind `topocli classes`."""

from __future__ import annotations

import json
import math
from typing import Literal

import numpy as np
from pydantic import BaseModel, Field

from topocli.errors import InputError
from topocli.result import Check, ResultBase, Status, Verification
from topocli.search.engine import SMALL_SEARCH, AugmentedSearch, FoundClass, no_repeat_signatures
from topocli.search.graph import GridGraph, build_grid_graph
from topocli.topology.homotopy import format_word, hurewicz, parse_word
from topocli.verify import check_path, winding_check
from topocli.world.geometry import check_obstacles
from topocli.world.grid import check_resolution, occupancy_grid
from topocli.world.model import World

Invariant = Literal["homotopy", "homology"]
# Expanded states a search may use unless --max-states says otherwise: about 2 GiB at the
# compiled engine's ~100 bytes per state, and ~1 min; a run that hits it ends `truncated`.
DEFAULT_MAX_STATES = 20_000_000


class ClassesRequest(BaseModel):
    """Options of a class search (CLI flags map one to one)."""

    start: tuple[float, float] | None = None
    goal: tuple[float, float] | None = None
    k: int = Field(3, ge=1)
    invariant: Invariant = "homotopy"
    max_cost: float | None = Field(None, gt=0)
    no_repeat: bool = False
    max_states: int | None = Field(None, ge=1)
    target: str | None = None
    exclude: list[str] = Field(default_factory=list)
    resolution: float | None = Field(None, gt=0)
    connectivity: Literal[4, 8] | None = None
    heuristic: Literal["exact", "euclid", "none"] = "exact"
    prune: bool = True


class GridInfo(BaseModel):
    resolution: float
    connectivity: int
    nx: int
    ny: int
    free_cells: int
    robot_radius: float


class ReferencePoint(BaseModel):
    obstacle: str
    point: tuple[float, float]
    moved_from: tuple[float, float] | None = None


class ClassVerification(BaseModel):
    signature_ok: bool
    collision_free: bool
    clearance: float
    winding_check_ok: bool | None = None
    ok: bool


class PathClass(BaseModel):
    rank: int
    cost: float
    H: list[int]
    h: list[int]
    h_text: str
    path: list[tuple[float, float]]
    verification: ClassVerification


class SearchStatsModel(BaseModel):
    expanded: int
    pushed: int
    pruned: int
    truncated: bool
    exhausted: bool
    max_cost_reached: bool


METHOD = ("H and h recomputed from each path's coordinates with exact ray crossings; "
          "H differences re-derived from winding numbers of the complex form (eq. 2.2.1); "
          "clearance to every obstacle and blocked cell measured with shapely")


class ClassesVerification(Verification):
    """The envelope's verification plus how many classes were checked."""

    checked: int = 0
    method: str = METHOD


class ClassesResult(ResultBase):
    """Result of `topocli classes` (schema topocli.classes/1); status ``ok``, ``infeasible`` (no
    class within the limits), ``truncated`` (the state budget ended the search before the K
    classes or the target were found) or ``unverified``."""

    schema_: str = Field("topocli.classes/1", alias="schema")
    status: Status
    world: str
    invariant: Invariant
    start: tuple[float, float]
    goal: tuple[float, float]
    k: int
    target: dict | None = None
    ray_direction: tuple[float, float]
    reference_points: list[ReferencePoint]
    grid: GridInfo
    classes: list[PathClass]
    stats: SearchStatsModel
    verification: ClassesVerification
    notes: list[str] = Field(default_factory=list)


def parse_class_spec(text: str, n: int, field: str = "--class") -> tuple[str, tuple[int, ...]]:
    """Parse a class: ``[1,0,-1]`` is an H vector, anything else an h-word (``r1+ r2-`` or ``1,-2``).

    Returns ``("H", vector)`` or ``("h", word)``.
    """
    t = text.strip()
    try:
        if t.startswith("["):
            vec = json.loads(t)
            if not (isinstance(vec, list) and all(isinstance(a, int) for a in vec)):
                raise ValueError("an H vector is a list of integers")
            if len(vec) != n:
                raise ValueError(f"an H vector here has {n} entries (one per obstacle), not {len(vec)}")
            return "H", tuple(vec)
        word = parse_word(t)
    except (ValueError, json.JSONDecodeError) as exc:
        raise InputError(f"cannot read class {text!r}: {exc}", field=field,
                         hint="write an H vector like [1,0,-1] or an h-word like 'r1+ r2-' (e for empty)") from None
    if any(abs(x) > n for x in word):
        raise InputError(f"class {text!r} names a ray beyond r{n}", field=field,
                         hint=f"this world has {n} reference rays")
    return "h", word


def robot_endpoints(world: World, req: ClassesRequest) -> tuple[tuple[float, float], tuple[float, float], float]:
    """Start, goal and radius: the request's start/goal, else the world's first robot's."""
    robot = world.robots[0] if world.robots else None
    start = req.start or (robot.start if robot else None)
    goal = req.goal or (robot.goal if robot else None)
    if start is None or goal is None:
        raise InputError("no start or goal", field="robots.0.start/goal",
                         hint="give them in the world's robots or with --start X,Y --goal X,Y")
    return tuple(start), tuple(goal), (robot.radius if robot else 0.0)


def compiled_search_likely(world: World, req: ClassesRequest) -> bool:
    """Whether ``find_classes`` will most likely run the compiled kernel (its engine is "auto":
    see ``engine.SMALL_SEARCH``), estimated before the grid is built, so that the CLI loads the
    kernel (numba's JIT when the AOT module is not current) in the background only when it will
    be used. A wrong guess costs time, never results."""
    from topocli.search import kernel

    if kernel.uses_aot():  # every search runs compiled (engine.SMALL_SEARCH)
        return True
    res = req.resolution or world.default_resolution()
    cells = math.ceil(world.workspace.width / res) * math.ceil(world.workspace.height / res)
    if req.no_repeat:  # the bound of AugmentedSearch.expansion_bound without pruning
        return no_repeat_signatures(req.invariant, len(world.obstacles)) * cells > SMALL_SEARCH
    if req.target is not None or req.exclude or not req.prune:
        return True
    return req.k * cells > SMALL_SEARCH


def build_graph(world: World, resolution: float | None, connectivity: int | None,
                robot_radius: float) -> GridGraph:
    """Rasterize ``world`` and build its augmented-graph base (with ray letters on edges)."""
    check_obstacles(world)
    res = resolution or world.default_resolution()
    conn = connectivity or world.grid.connectivity
    check_resolution(world, res, option=resolution is not None)
    occ = occupancy_grid(world, res, robot_radius)
    try:
        return build_grid_graph(world, occ, conn)
    except ValueError as exc:
        raise InputError(str(exc), field="obstacles") from None


def endpoint_vertex(graph: GridGraph, world: World, p: tuple[float, float], name: str) -> int:
    """The free cell holding endpoint ``p``, or a clear InputError."""
    if not world.workspace.contains(p):
        raise InputError(f"{name} {p} is outside the workspace", field=f"--{name}")
    v = graph.vertex_at(p)
    if v is None:
        raise InputError(f"{name} {p} is inside an obstacle (or within the robot's radius of one, "
                         "or of the boundary, at this grid resolution)", field=f"--{name}",
                         hint="move it into free space or use a finer --resolution")
    return v


def straight_runs_merged(vertices: list[int]) -> list[int]:
    """Drop interior vertices where the path keeps its grid step (the same direction on both
    sides): the geometry, and so every signature, is unchanged. Exact, since steps are integers."""
    if len(vertices) < 3:
        return list(vertices)
    keep = [vertices[0]]
    for a, b, c in zip(vertices, vertices[1:], vertices[2:]):
        if b - a != c - b:
            keep.append(b)
    keep.append(vertices[-1])
    return keep


def path_geometry(graph: GridGraph, vertices: list[int], start: tuple[float, float],
                  goal: tuple[float, float] | None = None) -> np.ndarray:
    """The polyline of a grid path from the exact ``start`` (and to the exact ``goal``, if
    given) through its cell centres, with straight runs merged and repeated points dropped."""
    centres = graph.coords(np.asarray(straight_runs_merged(vertices)))
    pts = [np.asarray(start, float)] + list(centres)
    if goal is not None:
        pts.append(np.asarray(goal, float))
    dedup = [pts[0]]
    for p in pts[1:]:
        if not np.array_equal(p, dedup[-1]):
            dedup.append(p)
    return np.asarray(dedup)


def find_classes(world: World, req: ClassesRequest, progress=None) -> ClassesResult:
    """Optimal paths of the K cheapest classes (or of one target class) between two points.

    Parameters
    ----------
    world
        The world.
    req
        Search options.
    progress
        Optional callback receiving the count of expanded states now and then.
    """
    start, goal, radius = robot_endpoints(world, req)
    budget = req.max_states or DEFAULT_MAX_STATES
    graph = build_graph(world, req.resolution, req.connectivity, radius)
    n = graph.rays.n
    sv = endpoint_vertex(graph, world, start, "start")
    gv = endpoint_vertex(graph, world, goal, "goal")
    start_letters = graph.rays.segment_letters(start, tuple(graph.coords(sv)))
    goal_letters = graph.rays.segment_letters(tuple(graph.coords(gv)), goal)

    invariant = req.invariant
    target = parse_class_spec(req.target, n) if req.target is not None else None
    target_info = None
    if target is not None:
        kind, value = target
        if kind == "H":
            invariant = "homology"  # an H vector names a homology class
        target_info = {"H": list(value)} if kind == "H" else {"h": list(value), "h_text": format_word(value)}
    target_sig = None
    if target is not None:
        kind, value = target
        target_sig = value if invariant == "homotopy" or kind == "H" else hurewicz(value, n)
    excluded = set()
    for spec in req.exclude:
        kind, value = parse_class_spec(spec, n, field="--exclude")
        if invariant == "homotopy" and kind == "h":
            excluded.add(value)
        elif invariant == "homology":
            excluded.add(value if kind == "H" else hurewicz(value, n))
        else:
            raise InputError("an H vector cannot exclude a homotopy class", field="--exclude",
                             hint="give an h-word, or use --invariant homology")
    search = AugmentedSearch(graph, sv, [gv], k=req.k, invariant=invariant,
                             bound=req.max_cost if req.max_cost is not None else math.inf,
                             no_repeat=req.no_repeat, max_states=budget,
                             heuristic=req.heuristic, prune=req.prune, start_letters=start_letters,
                             goal_letters={gv: goal_letters}, progress=progress,
                             target=target_sig, exclude=frozenset(excluded))
    table = search.table
    found = list(search)
    classes: list[PathClass] = []
    geoms: list[np.ndarray] = []
    for rank, fc in enumerate(found, start=1):
        geom = path_geometry(graph, fc.vertices, start, goal)
        if invariant == "homotopy":
            word = table.word(fc.signature_id)
            H = list(hurewicz(word, n))
            expected_h = list(word)
        else:
            H = list(table.vector(fc.signature_id))
            expected_h = None
        chk = check_path(world, graph.rays, geom, H, expected_h, radius)
        wind = winding_check(geom, geoms[0], graph.rays, H, classes[0].H) if geoms else None
        chk.winding_check_ok = wind
        geoms.append(geom)
        classes.append(PathClass(
            rank=rank, cost=fc.cost + _endpoint_cost(graph, fc, start, goal), H=H,
            h=chk.h_recomputed, h_text=format_word(chk.h_recomputed),
            path=[(float(x), float(y)) for x, y in geom],
            verification=ClassVerification(signature_ok=chk.signature_ok, collision_free=chk.collision_free,
                                           clearance=chk.clearance, winding_check_ok=wind, ok=chk.ok)))
    st = search.stats
    notes = list(world.notes)
    for m in graph.moves:
        notes.append(f"reference point of {m.obstacle} moved from ({m.old[0]:.6g}, {m.old[1]:.6g}) to "
                     f"({m.new[0]:.6g}, {m.new[1]:.6g}) so that no grid vertex lies on its ray")
    if st.truncated:
        notes.append(f"search stopped at its budget of {budget:,} expanded states: more classes may exist "
                     "(raise it with --max-states)")
    if req.target is None and len(classes) < req.k and not st.truncated:
        notes.append(f"only {len(classes)} class(es) exist within the limits (asked for {req.k})")
    if req.target is not None and not classes:
        notes.append("the target class was not reached within the limits"
                     + ("" if st.truncated or st.max_cost_reached else
                        " (it does not exist under these constraints)"))
    moved = {m.obstacle: m.old for m in graph.moves}
    refs = [ReferencePoint(obstacle=ob.id, point=(float(p[0]), float(p[1])), moved_from=moved.get(ob.id))
            for ob, p in zip(world.obstacles, graph.rays.points)]
    occ = graph.occupancy
    wanted = 1 if req.target is not None else req.k
    if len(classes) < wanted and st.truncated:
        status = "truncated"  # the budget, not the world, ended the search
    else:
        status = "ok" if classes else "infeasible"
    checks = [_check("signature", [c.rank for c in classes if not c.verification.signature_ok]),
              _check("collision_free", [c.rank for c in classes if not c.verification.collision_free]),
              _check("winding", [c.rank for c in classes if c.verification.winding_check_ok is False])]
    return ClassesResult(
        status=status, world=world.name, invariant=invariant,
        start=start, goal=goal, k=req.k, target=target_info, ray_direction=world.ray_direction,
        reference_points=refs,
        grid=GridInfo(resolution=occ.resolution, connectivity=graph.connectivity, nx=graph.nx, ny=graph.ny,
                      free_cells=int((~occ.blocked).sum()), robot_radius=radius),
        classes=classes,
        stats=SearchStatsModel(expanded=st.expanded, pushed=st.pushed, pruned=st.pruned,
                               truncated=st.truncated, exhausted=st.exhausted,
                               max_cost_reached=st.max_cost_reached),
        verification=ClassesVerification(passed=all(c.passed for c in checks), checks=checks, checked=len(classes)),
        notes=notes).finalize()


def _check(name: str, failed_ranks: list[int]) -> Check:
    return Check(name=name, passed=not failed_ranks,
                 detail=f"failed for class(es) {failed_ranks}" if failed_ranks else "")


def _endpoint_cost(graph: GridGraph, fc: FoundClass, start, goal) -> float:
    a = graph.coords(fc.vertices[0])
    b = graph.coords(fc.vertices[-1])
    return float(math.dist(start, a) + math.dist(b, goal))


def warm_up() -> None:
    """Load the compiled search kernel (``search.kernel``: its AOT module, or numba's JIT,
    compiled or loaded from its on-disk cache) with searches on a tiny grid, both invariants."""
    world = World.model_validate({"workspace": {"xmin": 0, "ymin": 0, "xmax": 4, "ymax": 4},
                                  "grid": {"resolution": 1.0},
                                  "obstacles": [{"type": "disk", "center": [2.0, 2.0], "radius": 0.4}]})
    graph = build_graph(world, None, None, 0.0)
    for invariant in ("homotopy", "homology"):
        list(AugmentedSearch(graph, graph.vertex_at((0.5, 0.5)), [graph.vertex_at((3.5, 3.5))], k=2,
                             invariant=invariant, engine="compiled"))
