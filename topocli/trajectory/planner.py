"""`plan_trajectory`: the library call behind `topocli plan-trajectory` (thesis chapter 3).

Flow per class: the core's augmented-graph search gives the cheapest path of the class (the
guide); a method turns it into a smooth piecewise Bezier trajectory in the same class:

- ``guided``: convex regions grown around pieces of the guide, one corridor QP with every
  control point in its region, then the time-allocation refinement;
- ``homotopy``: the guide's word over the cells of the hyperplane arrangement, the set W_h of
  words of its homotopy class, one QP per word (3.3.1) and the time refinement (3.3.2);
- ``miqp``: the thesis's MIQP (3.2.8) with SCIP in a watchdog subprocess, warm-started from
  the ``guided`` solution.

Every trajectory is verified from a dense sampling by code that did not produce it.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from topocli.errors import InputError
from topocli.result import Check, Verification
from topocli.search.classes import ClassesRequest, robot_endpoints, find_classes, parse_class_spec
from topocli.topology.homotopy import format_word, has_repeat
from topocli.topology.rays import RaySet
from topocli.trajectory.bernstein import to_monomial
from topocli.trajectory.check import sample, verify
from topocli.trajectory.context import ClassSolution, Context
from topocli.trajectory.corridor import GuideTooShort, build_corridor, cut_guide, regions_around
from topocli.trajectory.flat import feedforward
from topocli.trajectory.homotopy_words import solve_homotopy
from topocli.trajectory.miqp import solve_miqp
from topocli.trajectory.model import (
    FailedClass,
    Feedforward,
    SegmentOut,
    SolverInfo,
    TrajectoryOut,
    TrajectoryRequest,
    TrajectoryResult,
    TrajectoryVerification,
)
from topocli.trajectory.obstacles import ConvexObstacle, convex_obstacles
from topocli.trajectory.qp import Boundary, CorridorQP, QPSolution, Region
from topocli.trajectory.timing import TimingResult, initial_durations, refine_durations
from topocli.world.geometry import path_clearance
from topocli.world.model import Robot, World


def proposition_321_segments(guide: np.ndarray, obstacles: list[ConvexObstacle], r: int) -> tuple[int, int]:
    """Proposition 3.2.1's sufficient segment count ``N_s = 2^r (m - 1) + 1`` for a guide path.

    ``m`` is the number of times the guide crosses the hyperplanes (face lines) of the obstacles.

    Returns
    -------
    (int, int)
        ``(m, N_s)``.
    """
    pts = np.asarray(guide, float)
    m = 0
    for ob in obstacles:
        if ob.vertices is None:
            continue
        V = ob.vertices
        for f in range(len(V)):
            a, b = V[f], V[(f + 1) % len(V)]
            n = np.array([b[1] - a[1], a[0] - b[0]])
            side = (pts - a) @ n
            sgn = np.sign(side)
            nz = sgn[sgn != 0]
            m += int(np.count_nonzero(nz[1:] != nz[:-1]))
    return m, 2 ** r * max(m - 1, 0) + 1


def _endpoints(world: World, req: TrajectoryRequest) -> tuple[tuple[float, float], tuple[float, float], float]:
    start, goal, radius = robot_endpoints(world, ClassesRequest(start=req.start, goal=req.goal))
    for name, p in (("start", start), ("goal", goal)):
        if not world.workspace.contains(p):
            raise InputError(f"{name} {tuple(p)} is outside the workspace", field=f"--{name}")
        c = path_clearance(world, np.asarray([p], float))
        if c < radius:
            raise InputError(f"{name} {tuple(p)} is inside an obstacle or within the robot radius {radius:g} of one "
                             f"(clearance {c:.3g})", field=f"--{name}", hint="move it into free space")
    return (float(start[0]), float(start[1])), (float(goal[0]), float(goal[1])), float(radius)


def _search(world: World, req: TrajectoryRequest, start, goal, radius: float, n: int):
    """The core's class search with the robot inflated by a guide margin (retried smaller)."""
    res = req.resolution or world.default_resolution()
    single = req.class_spec.strip().lower() != "all"
    k = req.k if req.k is not None else min(2 ** n, 32)
    last_err: InputError | None = None
    for margin in (1.5 * res, 0.5 * res, 0.0):
        w = world.model_copy(deep=True)
        robot = (w.robots[0] if w.robots else Robot()).model_copy(update={"radius": radius + margin})
        w.robots = [robot] + list(w.robots[1:])
        if single:
            creq = ClassesRequest(start=start, goal=goal, k=1, invariant=req.invariant, target=req.class_spec,
                                  no_repeat=not req.allow_loops, resolution=req.resolution)
        else:
            creq = ClassesRequest(start=start, goal=goal, k=k, invariant=req.invariant,
                                  no_repeat=not req.allow_loops, resolution=req.resolution)
        try:
            result = find_classes(w, creq)
        except InputError as err:
            if "inside an obstacle" in err.message or "outside the workspace" in err.message:
                last_err = err
                continue
            raise
        if result.classes or margin == 0.0:
            return result, margin
    assert last_err is not None
    raise last_err


def _check_class_spec(spec: str, n: int, allow_loops: bool) -> tuple[str, tuple[int, ...]]:
    kind, value = parse_class_spec(spec, n)
    if not allow_loops:
        if kind == "H" and any(abs(v) > 1 for v in value):
            raise InputError(f"class {spec} does not exist for a non-looping path: each H component of a path "
                             "that crosses every ray at most once is -1, 0 or 1", field="--class",
                             hint="pass --allow-loops to plan trajectories that wind around obstacles")
        if kind == "h" and has_repeat(value):
            raise InputError(f"class {spec!r} crosses a ray twice, which a non-looping path does not",
                             field="--class", hint="pass --allow-loops to allow it")
    return kind, value


def plan_trajectory(world: World, req: TrajectoryRequest,
                    progress: Callable[[str], None] | None = None) -> TrajectoryResult:
    """Plan optimal smooth trajectories in one class or in each of the K cheapest classes.

    Parameters
    ----------
    world
        The world (convex obstacles, or non-convex ones with pairwise-disjoint hulls).
    req
        The request.
    progress
        Optional callback receiving short progress messages.

    Returns
    -------
    TrajectoryResult
        ``status`` ``ok`` when at least one verified trajectory was found (a single requested
        class: when it was), else ``infeasible``.

    Raises
    ------
    InputError
        Bad input: start/goal in an obstacle, a class that cannot exist, too few segments,
        non-convex obstacles with overlapping hulls, an inconsistent degree.
    """
    obstacles, notes = convex_obstacles(world)
    start, goal, radius = _endpoints(world, req)
    n = len(world.obstacles)
    r = req.order
    cont = req.continuity if req.continuity is not None else r
    if req.degree < max(r + 1, 2 * cont + 1):
        raise InputError(f"degree {req.degree} is too low for cost order r={r} and C^{cont} junctions",
                         field="--degree", hint=f"use --degree {max(r + 1, 2 * cont + 1)} or more "
                                                "(the corridor QP is then always feasible)")
    single = req.class_spec.strip().lower() != "all"
    if single:
        kind, value = _check_class_spec(req.class_spec, n, req.allow_loops)
        if kind == "h":
            req = req.model_copy(update={"invariant": "homotopy"})
        else:
            req = req.model_copy(update={"invariant": "homology"})
    if req.method == "homotopy" and not single:
        req = req.model_copy(update={"invariant": "homotopy"}) if req.invariant != "homotopy" else req
    t_search = time.perf_counter()
    search, margin = _search(world, req, start, goal, radius, n)
    t_search = time.perf_counter() - t_search
    if progress:
        progress(f"guide search: {len(search.classes)} class(es) in {t_search:.2f} s")
    rays = RaySet(np.asarray([rp.point for rp in search.reference_points], float).reshape(-1, 2),
                  tuple(world.ray_direction))
    notes += [m for m in search.notes if "moved" in m or "only" in m]
    scale = max(world.workspace.width, world.workspace.height)
    res = req.resolution or world.default_resolution()
    pad = 1e-3 * scale
    ctx = Context(world=world, req=req, obstacles=obstacles, rays=rays,
                  bc=Boundary(start=np.asarray(start), goal=np.asarray(goal), start_vel=np.asarray(req.start_vel),
                              goal_vel=np.asarray(req.goal_vel)),
                  radius=radius, pad=pad, step=0.25 * res, eps=min(0.25 * margin, 0.25 * res) if margin else 1e-4 * scale,
                  continuity=cont)
    trajectories: list[TrajectoryOut] = []
    failed: list[FailedClass] = []
    for pc in search.classes:
        requested = {"H": pc.H} if req.invariant == "homology" else {"h": pc.h, "h_text": pc.h_text}
        guide = np.asarray(pc.path, float)
        expected_h = pc.h if req.invariant == "homotopy" else None
        try:
            sol = _solve_class(ctx, guide)
        except _SegmentsError as err:
            if single:
                raise InputError(str(err), field="--segments", hint=err.hint) from None
            failed.append(FailedClass(requested=requested, reason=str(err)))
            continue
        if sol is None:
            failed.append(FailedClass(requested=requested, reason="the solver found no trajectory"))
            continue
        ver = verify(world, rays, sol.control, sol.durations, pc.H, expected_h, radius, cont, ctx.bc.start,
                     ctx.bc.goal, ctx.bc.start_vel, ctx.bc.goal_vel)
        if not ver.ok:
            failed.append(FailedClass(requested=requested, reason=f"verification failed: {ver.model_dump()}"))
            continue
        trajectories.append(_output(ctx, sol, pc, requested, ver, guide))
        if progress:
            progress(f"class {requested}: cost {sol.cost:.4g}")
    trajectories.sort(key=lambda t: t.cost)
    for i, t in enumerate(trajectories, start=1):
        t.rank = i
    if single and not search.classes:
        notes.append("the requested class was not reached by the guide search")
    status = "ok" if trajectories and (not single or not failed) else "infeasible"
    if status == "ok" and req.method == "miqp":
        scip = [t.solver.status for t in trajectories]
        if all(st.startswith("optimal") for st in scip):
            status = "optimal"
        elif any(t.status == "warm_start_only" for t in trajectories):
            status = "feasible"
            notes.append("SCIP did not improve on the warm start for some class (see each trajectory's "
                         "solver.status: timelimit, solver_crashed, solver_hung or solver_error); the "
                         "verified guided warm start is returned")
    if req.method == "miqp":
        notes.append(f"miqp: SCIP ran up to --time-limit {req.time_limit:g} s per class, so its result "
                     "depends on the machine's speed (guided and homotopy depend only on --qp-budget)")
    result = TrajectoryResult(
        status=status, world=world.name, method=req.method, start=start, goal=goal, tf=req.tf, degree=req.degree,
        order=r, continuity=cont, robot_radius=radius, ray_direction=tuple(world.ray_direction),
        reference_points=[(float(p[0]), float(p[1])) for p in rays.points], request=req,
        trajectories=trajectories, failed=failed, verification=_verification(trajectories), notes=notes,
        stats={"classes_searched": len(search.classes), "qp_solves": sum(t.solver.qp_solves for t in trajectories)})
    result.finalize()
    return result


def solve(world: World, request: TrajectoryRequest,
          progress: Callable[[str], None] | None = None) -> TrajectoryResult:
    """The package's entry point (``solve(world, request) -> Result``): :func:`plan_trajectory`."""
    return plan_trajectory(world, request, progress)


def _verification(trajectories: list[TrajectoryOut]) -> Verification:
    """The result's verification: per returned trajectory, each independent check by name."""
    checks = []
    for t in trajectories:
        v = t.verification
        label = f"{t.H} {t.h_text}"
        checks += [Check(name=f"{label}: signature", passed=v.signature_ok,
                         detail=f"H {v.H_recomputed}, h {v.h_recomputed} from {v.samples_checked} samples"),
                   Check(name=f"{label}: collision_free", passed=v.collision_free,
                         detail=f"clearance {v.clearance:.4g} >= radius {v.robot_radius:g}"),
                   Check(name=f"{label}: continuity", passed=v.continuity_ok,
                         detail=f"C^{v.continuity_order}, max jumps {[round(x, 9) for x in v.continuity_max_jump]}"),
                   Check(name=f"{label}: boundary", passed=v.boundary_ok, detail=f"error {v.boundary_error:.3g}")]
    return Verification.of(checks, method=TrajectoryVerification.model_fields["method"].default)


class _SegmentsError(ValueError):
    def __init__(self, message: str, hint: str) -> None:
        super().__init__(message)
        self.hint = hint


@dataclass
class _GuidedRun:
    """The state of the guided method in one corridor: continued by :func:`_improve`."""

    qp: CorridorQP
    regions: list[Region]
    best: QPSolution
    first: float
    normals: list[np.ndarray] | None
    evals: int = 1
    iterations: int = 0
    history: list[tuple[int, float]] | None = None
    converged: bool = False


def _guided_start(ctx: Context, guide: np.ndarray, face_normals: list[np.ndarray] | None = None) -> _GuidedRun | None:
    """Cut the guide into a corridor and solve its QP once at the guide's minimum-effort timing."""
    req = ctx.req
    delta = ctx.radius + ctx.pad
    cut = cut_guide(guide, ctx.obstacles, delta, ctx.step, ctx.eps, face_normals)
    need = len(cut.pieces)
    if req.segments is not None and req.segments < need:
        m, ns = proposition_321_segments(guide, ctx.obstacles, req.order)
        raise _SegmentsError(
            f"{req.segments} segment(s) are too few for this class: its guide path needs at least {need} convex "
            f"pieces; Proposition 3.2.1 guarantees a solution with N_s = 2^r (m - 1) + 1 = {ns} segments "
            f"(the guide crosses the obstacles' face lines m = {m} times, r = {req.order})",
            hint=f"use --segments {need} or more")
    ns = req.segments if req.segments is not None else max(6, need)
    try:
        corridor = build_corridor(cut, ctx.obstacles, ctx.world.workspace, delta, ns)
    except GuideTooShort as err:
        raise _SegmentsError(f"{ns} segment(s) are more than this class's guide path can be cut into ({err})",
                             hint="use fewer --segments") from None
    qp = CorridorQP(corridor.regions, ctx.bc, req.degree, req.order, ctx.continuity)
    best = qp.solve(initial_durations(corridor.piece_lengths(), req.tf, req.order), gradient=True, hessian=True)
    if best.status != "optimal" or best.control is None:
        return None
    return _GuidedRun(qp=qp, regions=corridor.regions, best=best, first=best.cost, normals=face_normals,
                      history=[(1, best.cost)])


def _descend(ctx: Context, run: _GuidedRun, budget: int) -> TimingResult:
    """Newton's time allocation in the run's current corridor, with at most ``budget`` QP evaluations."""
    tr = refine_durations(run.qp.solve, run.best.durations, ctx.req.tf, budget, first=run.best, evals0=run.evals)
    run.evals += tr.qp_solves
    run.iterations += tr.iterations
    if tr.best.status == "optimal" and tr.best.cost <= run.best.cost:
        run.best = tr.best
        run.history += [(e, c) for e, c in tr.history if c < run.history[-1][1]]
    return tr


def _improve(ctx: Context, run: _GuidedRun, budget: int) -> _GuidedRun:
    """Spend up to ``budget`` more QP evaluations on a corridor run.

    Alternates (a) Newton's time allocation in the current corridor, to convergence, and (b)
    re-growing the corridor around the trajectory's own control points: the old solution stays
    feasible for the new regions, so the cost never increases, and the class is kept. Stops when
    a round (a + b) improves the cost by less than ``REGROW_TOL`` (relative).
    """
    req = ctx.req
    delta = ctx.radius + ctx.pad
    stop = run.evals + budget
    while run.evals < stop and not run.converged:
        before = run.best.cost
        _descend(ctx, run, stop - run.evals)
        if run.evals >= stop:
            break
        grown = regions_around(list(run.best.control), ctx.obstacles, ctx.world.workspace, delta, run.normals)
        if grown is not None:
            gqp = CorridorQP(grown, ctx.bc, req.degree, req.order, ctx.continuity)
            gqp.seed_active(run.best.control, parent=run.qp)
            cand = gqp.solve(run.best.durations, gradient=True, hessian=True)
            run.evals += 1
            if cand.status == "optimal" and cand.cost < run.best.cost:
                run.best, run.regions, run.qp = cand, grown, gqp
                run.history.append((run.evals, cand.cost))
        if run.best.cost > before * (1 - REGROW_TOL):
            run.converged = True
    return run


#: A re-growth round (time allocation + new corridor) that gains less than this fraction ends a run.
REGROW_TOL = 1e-5
#: After the time allocation in both initial corridors, a corridor whose cost is within this
#: fraction of the better one is re-grown too. Measured on Fig. 3.6 and Fig. 3.8 n = 2-4 (32
#: classes): re-growing every corridor gave the same costs as 0.1 (to 6 digits) with 22 % more QP
#: evaluations; 0.02 left three classes up to 0.5 % dearer, re-growing only the cheaper one five.
CLOSE_CALL = 0.1


def _solution(run: _GuidedRun, name: str) -> ClassSolution:
    best = run.best
    return ClassSolution(control=best.control, durations=best.durations, cost=best.cost, cost_initial=run.first,
                         status="locally_optimal", anytime=run.history, regions=run.regions,
                         solver=SolverInfo(name=name, status=best.status, qp_solves=run.evals,
                                           iterations=run.iterations))


def _guided(ctx: Context, guide: np.ndarray, budget: int,
            face_normals: list[np.ndarray] | None = None) -> ClassSolution | None:
    """The guided method in one corridor with at most ``budget`` QP evaluations."""
    run = _guided_start(ctx, guide, face_normals)
    if run is None:
        return None
    return _solution(_improve(ctx, run, budget - 1), GUIDED_NAME)


GUIDED_NAME = "clarabel (corridor QP, KKT warm starts) + Newton time allocation + corridor re-growth"


def _solve_class(ctx: Context, guide: np.ndarray) -> ClassSolution | None:
    method = ctx.req.method
    if method == "guided":
        # Two corridors: max-margin lines in any direction, and lines restricted to the obstacles'
        # faces (the cells of eq. 3.1.1); they lead to different local optima. Newton's time
        # allocation converges in each initial corridor within a few QP evaluations (at most half
        # of the class's budget each); the corridors within CLOSE_CALL of the cheaper one are then
        # improved by re-growing them, sharing what the budget has left.
        budget = ctx.req.qp_budget
        trial = max(2, budget // 2)
        runs = []
        for normals in (None, ctx.face_normals()):
            try:
                run = _guided_start(ctx, guide, normals)
            except (_SegmentsError, ValueError):
                if normals is None:
                    raise
                run = None
            if run is not None:
                _descend(ctx, run, trial - 1)
                runs.append(run)
        if not runs:
            return None
        lead = min(rn.best.cost for rn in runs)
        close = [rn for rn in runs if rn.best.cost <= lead * (1 + CLOSE_CALL)]
        for i, rn in enumerate(close):
            spent = sum(r.evals for r in runs)
            _improve(ctx, rn, (budget - spent) // (len(close) - i))
        win = min(runs, key=lambda rn: rn.best.cost)
        name = GUIDED_NAME + (" (face-restricted corridor)" if win.normals is not None else "")
        sol = _solution(win, name)
        sol.solver.qp_solves = sum(rn.evals for rn in runs)  # both corridors' evaluations
    elif method == "homotopy":
        sol = solve_homotopy(ctx, guide)
    else:
        sol = solve_miqp(ctx, guide, lambda normals: _guided(ctx, guide, ctx.req.qp_budget, normals))
    return sol


def _output(ctx: Context, sol: ClassSolution, pc, requested: dict, ver, guide: np.ndarray) -> TrajectoryOut:
    req = ctx.req
    ns = len(sol.control)
    per = max(10, 400 // ns)
    S = sample(sol.control, sol.durations, per)
    segs = []
    t0 = 0.0
    for j in range(ns):
        a = to_monomial(sol.control[j])
        reg = None
        if sol.regions is not None:
            reg = {"A": sol.regions[j].A.tolist(), "b": sol.regions[j].b.tolist()}
        segs.append(SegmentOut(index=j, t0=t0, duration=float(sol.durations[j]),
                               control_points=[(float(x), float(y)) for x, y in sol.control[j]],
                               coefficients_x=a[:, 0].tolist(), coefficients_y=a[:, 1].tolist(), region=reg))
        t0 += float(sol.durations[j])
    ff = None
    if req.vehicle != "none":
        cols, rows = feedforward(S, req.vehicle, req.wheelbase)
        ff = Feedforward(vehicle=req.vehicle, wheelbase=req.wheelbase if req.vehicle == "car" else None,
                         columns=cols, samples=rows)
    H = ver.H_recomputed
    h = ver.h_recomputed
    return TrajectoryOut(rank=0, requested=requested, H=H, h=h, h_text=format_word(h), cost=sol.cost,
                         cost_initial=sol.cost_initial, guide_length=float(pc.cost), method=req.method,
                         status=sol.status, durations=[float(d) for d in sol.durations], segments=segs,
                         samples=S.tolist(), anytime=sol.anytime, solver=sol.solver, feedforward=ff,
                         verification=ver)
