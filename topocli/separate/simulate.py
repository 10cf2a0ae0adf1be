"""`separate --simulate`: the static plan driven through the cable dynamics (thesis 6.5.2).

Glue between ``topocli.dynamics`` (physics, tracking, word updates) and the planners here:

* ``build_scene``: the chain laid along the world's cable, disks from the objects, the robots as
  the cable's ends; bad parameters are an ``InputError``.
* ``Replanner``: on a trigger, a problem is rebuilt from the current geometry (objects at their
  centres, robots at the cable's ends, the simulated cable as the initial cable), the robot words
  of eq. 6.5.27 are formed from the tracked cable word and the separating configuration's word,
  and each pair is costed with the sequential planner's class search (6.4.3), cheapest
  admissible bound first, until no untried pair can beat the best one.
* ``verify_final``: the final cable closed along the boundary, winding numbers about the final
  centres (complex form), checked against the ray form and the goal edges, plus the run's
  penetration and complementarity.
"""

from __future__ import annotations

import heapq
import math
import time
from dataclasses import dataclass, field

import numpy as np

from topocli.dynamics.control import Gains
from topocli.dynamics.model import Scene, chain_from_polyline, pack_state
from topocli.dynamics.simulator import NewPlan, SimOutcome, SimState, Simulator
from topocli.dynamics.words import replan_words
from topocli.errors import InputError
from topocli.result import Check, Verification
from topocli.search.classes import path_geometry
from topocli.separate.conditions import separates
from topocli.separate.heuristic import word_bound
from topocli.separate.problem import LEFT, RIGHT, Problem, build_problem
from topocli.separate.sequential import class_search, problem_geometry
from topocli.separate.models import SeparateRequest, SeparateResult
from topocli.separate.sim_models import (
    FinalState,
    LCPStats,
    ReplanInfo,
    SimulatedSeparateResult,
    SimulateOptions,
    SimulationResult,
)
from topocli.topology.homology import winding_numbers
from topocli.topology.homotopy import Word, hurewicz
from topocli.topology.rays import RaySet
from topocli.world.model import DiskObstacle, World

MODEL = ("cable: serial chain of rigid segments (left end + absolute angles), exact Lagrangian M(q), V(q, q'); "
         "drag 6.5.8-6.5.11 per segment and Stokes 6.5.12 on the disks, linearly implicit; robots: point masses "
         "at the cable's ends driven by force-limited PD tracking; contacts frictionless (segment-disk, joint-disk, "
         "disk-disk, walls), linearised below delta, impulses from the LCP 6.5.24 by Lemke's method every step")

PENETRATION_TOL = 0.02  # m: linearised contacts may overshoot by the step's curvature error
RESIDUAL_TOL = 1e-6


@dataclass
class SceneSetup:
    """The simulated system and what maps it back to the world."""

    scene: Scene
    q0: np.ndarray
    ids: list[str]
    kinds: list[str]
    gains: tuple[Gains, Gains]


def require_disks(world: World) -> None:
    """Refuse objects the simulation cannot model (``InputError``): it floats disks only."""
    for i, ob in enumerate(world.obstacles):
        if not isinstance(ob, DiskObstacle):
            raise InputError("--simulate models the objects as floating disks", field=f"obstacles.{i}",
                             hint="give every object as a disk (type: disk) or drop --simulate")


def build_scene(world: World, problem: Problem, opts: SimulateOptions) -> SceneSetup:
    """Scene, initial state and gains from a world already checked by ``build_problem``.

    Raises
    ------
    InputError
        Objects that are not disks, or a cable the segments cannot follow (too few segments for
        its bends, or segments shorter than the contact threshold).
    """
    require_disks(world)
    cable = np.asarray(problem.cable, dtype=float)
    chain_q, L = chain_from_polyline(cable, opts.segments)
    length = float(np.sum(np.hypot(*np.diff(cable, axis=0).T)))
    if L.sum() < 0.95 * length:  # joints lie on the cable; corners cut by the chords shorten it
        raise InputError(f"{opts.segments} segments cannot follow the cable: their chords are "
                         f"{100 * (1 - L.sum() / length):.1f} % shorter than its {length:.3g} m",
                         field="--segments", hint="use more segments or a smoother cable")
    if L.min() < 2 * opts.delta:
        raise InputError(f"segments of {L.min():.3g} m are shorter than twice the contact threshold "
                         f"{opts.delta:g} m", field="--segments", hint="use fewer segments or a smaller --delta")
    radii = np.array([float(ob.radius) for ob in world.obstacles])
    centres = np.array([[float(ob.center[0]), float(ob.center[1])] for ob in world.obstacles])
    ws = world.workspace
    r_end = max(r.radius for r in world.robots[:2])
    scene = Scene(L=L, m=opts.cable_density * L, m_left=opts.robot_mass, m_right=opts.robot_mass, r_end=r_end,
                  radii=radii, m_obj=opts.object_density * np.pi * radii ** 2, c_v=opts.c_v, c_s=opts.c_s,
                  mu=opts.mu, bounds=np.array([ws.xmin, ws.ymin, ws.xmax, ws.ymax]), delta=opts.delta)
    g = Gains.critically_damped(opts.robot_mass, opts.omega, opts.f_max, opts.speed,
                                max_lag=max(1.0, 2.0 * opts.speed / opts.omega))
    return SceneSetup(scene=scene, q0=pack_state(chain_q, centres), ids=[ob.id or f"o{i + 1}" for i, ob in
                                                                         enumerate(world.obstacles)],
                      kinds=[ob.kind or "" for ob in world.obstacles], gains=(g, g))


def current_world(world: World, state: SimState, margin: float) -> World:
    """The world as it is now: objects at their centres, robots at the cable's ends and the
    simulated cable (clipped into the workspace) as the initial cable. An object that the cable
    or a robot touches (clearance under ``margin``, contacts allow a hair of penetration) is
    shrunk just enough to clear it by ``margin``, so that the planner does not read the contact
    as the cable crossing the object; every other object keeps its radius."""
    import shapely

    ws = world.workspace
    cable = np.array(state.joints, dtype=float)
    cable[:, 0] = np.clip(cable[:, 0], ws.xmin, ws.xmax)
    cable[:, 1] = np.clip(cable[:, 1], ws.ymin, ws.ymax)
    line = shapely.LineString(cable)
    ends = [shapely.Point(cable[0]), shapely.Point(cable[-1])]
    obstacles = []
    for ob, c in zip(world.obstacles, state.centres):
        centre = shapely.Point(float(c[0]), float(c[1]))
        clear = min([line.distance(centre) - ob.radius]
                    + [e.distance(centre) - ob.radius - r.radius for e, r in zip(ends, world.robots[:2])])
        radius = ob.radius - max(0.0, margin - clear)
        obstacles.append(ob.model_copy(update={"center": (float(c[0]), float(c[1])), "radius": max(radius, 1e-3),
                                               "ref_point": None}))
    robots = [world.robots[0].model_copy(update={"start": (float(cable[0, 0]), float(cable[0, 1]))}),
              world.robots[1].model_copy(update={"start": (float(cable[-1, 0]), float(cable[-1, 1]))})]
    return world.model_copy(update={"obstacles": obstacles, "robots": robots,
                                    "cable": [(float(x), float(y)) for x, y in cable]})


@dataclass
class Replanner:
    """The re-planning callback of 6.5.2 for the simulator (see the module docstring)."""

    world: World
    enclose: str
    resolution: float | None
    sides: tuple[int, int]
    max_states: int
    margin: float
    max_searches: int = 40
    log: list[str] = field(default_factory=list)

    def __call__(self, state: SimState) -> NewPlan | None:
        world = current_world(self.world, state, self.margin)
        try:
            try:
                problem = build_problem(world, self.enclose, self.resolution)  # type: ignore[arg-type]
            except InputError:
                # A robot pressed against an object starts in a blocked cell: plan it as a point.
                world = world.model_copy(update={"robots": [r.model_copy(update={"radius": 0.0})
                                                            for r in world.robots]})
                problem = build_problem(world, self.enclose, self.resolution)  # type: ignore[arg-type]
            geo = problem_geometry(problem)
        except InputError as exc:
            self.log.append(f"t={state.time:.2f}s: re-plan skipped: {exc.message}")
            return None
        g_c = problem.cable_word
        if g_c != state.cable_word:
            self.log.append(f"t={state.time:.2f}s: planning rays give the cable word {g_c} (tracked "
                            f"{state.cable_word}); the planning word is used")
        pairs = replan_words(g_c, state.target_word)
        cache: dict[tuple[int, Word], tuple[float, list[int] | None]] = {}

        def bound(k: int, word: Word) -> float:
            return word_bound(geo, problem.starts[k], word, self.sides[k])

        def exact(k: int, word: Word) -> tuple[float, list[int] | None]:
            key = (k, word)
            if key not in cache:
                bm, _, _ = class_search(problem, geo, k, word, self.sides[k], self.max_states)
                cache[key] = (math.inf, None) if bm is None else (bm.cost + problem.stub_cost[k], bm.vertices)
            return cache[key]

        heap = [(bound(0, h1) + bound(1, h2), i, h1, h2) for i, (h1, h2) in enumerate(pairs)]
        heapq.heapify(heap)
        best: tuple[float, Word, Word] | None = None
        while heap and (best is None or heap[0][0] < best[0] - 1e-9):
            if best is not None and len(cache) >= self.max_searches:
                # A deterministic budget (not wall time), so that a run is reproducible.
                self.log.append(f"t={state.time:.2f}s: re-plan stopped after {len(cache)} class searches with "
                                f"{len(heap)} pairs untried; the best pair so far is used (not proven cheapest)")
                break
            _, _, h1, h2 = heapq.heappop(heap)
            c1, _ = exact(0, h1)
            if not math.isfinite(c1):
                continue
            c2, _ = exact(1, h2)
            if math.isfinite(c2) and (best is None or c1 + c2 < best[0]):
                best = (c1 + c2, h1, h2)
        if best is None:
            self.log.append(f"t={state.time:.2f}s: no path pair found for the {len(pairs)} candidate word pairs")
            return None
        cost, h1, h2 = best
        paths = tuple(path_geometry(problem.graph, exact(k, w)[1], problem.starts[k])  # type: ignore[arg-type]
                      for k, w in ((0, h1), (1, h2)))
        return NewPlan(paths=paths, words=(h1, h2), cost=cost, candidates=len(pairs))  # type: ignore[arg-type]


def final_loop(world: World, joints: np.ndarray, sides: tuple[int, int]) -> np.ndarray:
    """The final cable (robot 1 to robot 2) closed along the boundary: from robot 2 sideways to
    its goal edge, down, along the bottom and up robot 1's edge back to robot 1."""
    ws = world.workspace
    p1, p2 = joints[0], joints[-1]
    x1 = ws.xmin if sides[0] == LEFT else ws.xmax
    x2 = ws.xmin if sides[1] == LEFT else ws.xmax
    arc = np.array([p2, (x2, p2[1]), (x2, ws.ymin), (x1, ws.ymin), (x1, p1[1]), p1], dtype=float)
    return np.vstack([joints, arc[1:]])


def verify_final(world: World, setup: SceneSetup, out: SimOutcome, sides: tuple[int, int], enclose: str,
                 goal_tol: float) -> tuple[Verification, list[int], str | None, list[str]]:
    """Checks of the simulated end state from its coordinates (not from the tracked words)."""
    sc = setup.scene
    w = out.trajectory.joints[-1]
    centres = sc.objects(out.q)
    loop = final_loop(world, w, sides)
    wind = list(winding_numbers(loop, centres))
    colour = separates([-x for x in wind], setup.kinds, enclose)  # type: ignore[arg-type]
    enclosed = [i for i, x in zip(setup.ids, wind) if x != 0]
    checks = [Check(name="separated", passed=colour is not None,
                    detail=f"winding numbers {wind} of the final cable closed along the boundary")]
    try:
        ray_H = hurewicz(RaySet(points=centres, direction=world.ray_direction).polyline_letters(loop), len(centres))
        checks.append(Check(name="ray_form_agrees", passed=list(ray_H) == [-x for x in wind],
                            detail=f"ray-form H {list(ray_H)} = minus the winding numbers"))
    except ValueError as exc:
        checks.append(Check(name="ray_form_agrees", passed=False, detail=str(exc)))
    ws = world.workspace
    edge = {LEFT: ws.xmin, RIGHT: ws.xmax}
    gaps = [abs(w[0][0] - edge[sides[0]]), abs(w[-1][0] - edge[sides[1]])]
    checks.append(Check(name="robots_at_goal_edges", passed=max(gaps) <= goal_tol,
                        detail=f"distances to the goal edges {[round(g, 3) for g in gaps]} (tolerance {goal_tol:g})"))
    checks.append(Check(name="finished", passed=out.finished,
                        detail=f"both robots arrived and stopped at t = {out.time:.2f} s" if out.finished
                        else f"t_max reached at {out.time:.2f} s before the robots arrived"))
    pen = max(0.0, -out.stats["min_distance"])
    checks.append(Check(name="no_interpenetration", passed=pen <= PENETRATION_TOL,
                        detail=f"largest penetration over the run {pen:.2e} m (tolerance {PENETRATION_TOL:g})"))
    res = out.stats["max_residual"]
    checks.append(Check(name="lcp_complementarity", passed=res <= RESIDUAL_TOL and out.stats["lemke_failures"] == 0,
                        detail=f"largest residual {_roundoff(res)}, Lemke failures {out.stats['lemke_failures']}"))
    method = ("from coordinates: the final joints closed along the boundary arc, winding numbers about the final "
              "disk centres (complex form, eq. 2.2.1), ray form recomputed with exact crossings; goal edges "
              "measured; penetration and LCP residual recorded by the integrator at every step")
    return Verification.of(checks, method), wind, colour, enclosed


def goal_sides(problem: Problem, path1: np.ndarray, path2: np.ndarray) -> tuple[int, int]:
    """Goal edge of each robot from the end of its planned path."""
    xs = (path1[-1][0], path2[-1][0])
    mid = 0.5 * (problem.world.workspace.xmin + problem.world.workspace.xmax)
    return (LEFT if xs[0] < mid else RIGHT, LEFT if xs[1] < mid else RIGHT)


def simulate_plan(world: World, problem: Problem, paths: tuple[np.ndarray, np.ndarray], target: Word,
                  enclose: str, resolution: float | None, opts: SimulateOptions, needed_length: float = 0.0
                  ) -> tuple[SimulationResult, dict[str, np.ndarray], SimOutcome, SceneSetup]:
    """Simulate the planned ``paths`` (robot 1, robot 2) whose final cable word is ``target``.

    ``needed_length`` is the length of the planned final cable pulled tight: an inextensible
    cable shorter than that cannot reach the plan (``InputError``).

    Returns the ``simulation`` block, the trajectory arrays (for trajectory.npz), the raw outcome
    and the scene (for the plots).
    """
    setup = build_scene(world, problem, opts)
    have = float(setup.scene.L.sum())
    if have < needed_length:
        raise InputError(f"the cable ({have:.3g} m as {opts.segments} segments) is shorter than the planned final "
                         f"cable pulled tight ({needed_length:.3g} m); an inextensible cable cannot get there",
                         field="cable", hint="give a longer (slack) initial cable")
    sides = goal_sides(problem, *paths)
    res = problem.graph.occupancy.resolution
    replanner = Replanner(world=world, enclose=enclose, resolution=resolution, sides=sides,
                          max_states=opts.replan_states, margin=0.01 * res, max_searches=opts.replan_searches)
    planned = sum(float(np.sum(np.hypot(*np.diff(p, axis=0).T))) for p in paths) / 2.0 / opts.speed
    t_max = opts.t_max or (3.0 * planned + 30.0)
    sim = Simulator(setup.scene, setup.q0, np.zeros_like(setup.q0), opts.dt, paths, setup.gains,
                    world.ray_direction, target_word=target, replanner=replanner, frame_every=opts.frame_every,
                    cooldown=opts.cooldown)
    t0 = time.perf_counter()
    out = sim.run(t_max, arrive_tol=max(0.5 * res, 0.25), speed_tol=0.05)
    wall = time.perf_counter() - t0
    ver, wind, colour, enclosed = verify_final(world, setup, out, sides, enclose, goal_tol=max(res, 0.5))
    w = out.trajectory.joints[-1]
    final = FinalState(objects={i: (float(c[0]), float(c[1])) for i, c in zip(setup.ids, setup.scene.objects(out.q))},
                       cable=[(float(x), float(y)) for x, y in w], robots=[(float(w[0][0]), float(w[0][1])),
                                                                           (float(w[-1][0]), float(w[-1][1]))],
                       cable_h=list(out.cable_word))
    st = out.stats
    replans = [ReplanInfo(time=r.time, trigger=r.trigger, cable_h=list(r.cable_word), target_h=list(r.target_word),
                          h1=None if r.words is None else list(r.words[0]),
                          h2=None if r.words is None else list(r.words[1]), cost=r.cost, seconds=r.seconds,
                          candidates=r.candidates, note=r.note) for r in out.replans]
    result = SimulationResult(
        dt=opts.dt, steps=out.steps, simulated_seconds=out.time, wall_seconds=wall,
        real_time_factor=out.time / wall if wall > 0 else math.inf, finished=out.finished, model=MODEL,
        options=opts.model_copy(update={"t_max": t_max}), replans=replans, final=final,
        separated=colour is not None, enclosed=enclosed, enclosed_colour=colour, winding=wind,
        max_penetration=max(0.0, -st["min_distance"]), max_complementarity_residual=st["max_residual"],
        lcp=LCPStats(steps_with_contacts=st["lcp_steps"], max_size=st["max_contacts"], mean_size=st["mean_contacts"],
                     mean_pivots=st["mean_pivots"], max_pivots=st["max_pivots"], failures=st["lemke_failures"]),
        notes=list(replanner.log), verification=ver)
    tr = out.trajectory.arrays()
    tr["robots"] = tr["joints"][:, [0, -1], :]
    tr["radii"] = setup.scene.radii
    tr["object_ids"] = np.array(setup.ids)
    tr["object_kinds"] = np.array(setup.kinds)
    # Every plan's two paths, ragged: plan k's robot r path is path_points[offsets[2k+r]:offsets[2k+r+1]].
    tr["path_times"] = np.array([t for t, _ in out.paths[::2]])
    tr["path_points"] = np.vstack([p for _, p in out.paths])
    tr["path_offsets"] = np.concatenate([[0], np.cumsum([len(p) for _, p in out.paths])])
    return result, tr, out, setup


def attach_simulation(world: World, req: SeparateRequest, static: SeparateResult, opts: SimulateOptions
                      ) -> tuple[SimulatedSeparateResult, dict[str, np.ndarray] | None]:
    """The static result with its plan simulated (``simulation``) and the trajectory arrays.

    Without a plan there is nothing to simulate: the result carries a note and no block. A
    simulation whose verification fails adds a failed ``simulation`` check, so ``finalize``
    makes the result ``unverified`` (never a success).
    """
    data = {k: getattr(static, k) for k in type(static).model_fields}
    if static.cable is None or len(static.robots) < 2:
        res = SimulatedSeparateResult(**data)
        res.notes = list(res.notes) + ["--simulate: no plan to simulate"]
        return res, None
    problem = build_problem(world, req.enclose, req.resolution)
    paths = (np.asarray(static.robots[0].path, float), np.asarray(static.robots[1].path, float))
    sim, tr, _, _ = simulate_plan(world, problem, paths, tuple(static.cable.h), req.enclose, req.resolution,
                                  opts, needed_length=static.cable.length)
    res = SimulatedSeparateResult(**data, simulation=sim)
    res._cell_counts, res._grid_shape = static._cell_counts, static._grid_shape
    ver = res.verification.model_copy(deep=True)
    failed = [c.name for c in sim.verification.checks if not c.passed]
    ver.checks = list(ver.checks) + [Check(name="simulation", passed=sim.verification.passed,
                                           detail="simulation checks all passed" if not failed
                                           else "failed: " + ", ".join(failed))]
    ver.passed = ver.passed and sim.verification.passed
    res.verification = ver
    return res.finalize(), tr  # type: ignore[return-value]


def _roundoff(value: float, floor: float = 1e-12) -> str:
    """``value`` for a detail text, or ``below 1e-12`` at round-off level: a kernel numba has just
    compiled and the same kernel loaded from its cache can differ there (measured: 4e-20 against
    1.1e-18), and plan.json must not."""
    return f"{value:.1e}" if value >= floor else f"below {floor:.0e} (round-off)"

