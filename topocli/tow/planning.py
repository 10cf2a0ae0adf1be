"""Planning towing motion to a goal pose from straight-line primitives (the stable motion of
Theorems 5.1.1 and 5.1.2), verified by simulating the plan.

With one robot moving along a straight line in direction psi, the payload converges to pure
translation with robot, cable, anchor and centre of mass aligned: theta = psi - alpha, where
alpha is the anchor's polar angle in the body frame. So the plan drives the centre of mass along
an obstacle-free polyline (a visibility-graph shortest path around obstacles inflated by the
payload's radius) to a pre-goal point, then along a final straight approach in direction
``theta_goal + alpha``. The robot leads the centre of mass by |rho| + L along each line. The plan
is simulated; the final target is corrected by the remaining position error and the approach
lengthened while the orientation has not converged, until the goal tolerance is met. A towed
payload cuts corners, so when the simulated footprints touch an obstacle the route is planned
again with the obstacles inflated further.

Several robots keep the formation of their starts and move together along parallel lines
(Theorem 5.1.2); the equilibrium heading offset and each robot's place relative to the centre
of mass are found once by simulating the formation along a straight line.
"""

from __future__ import annotations

import math

import networkx as nx
import numpy as np
from shapely.geometry import LineString, MultiPoint, Point, Polygon
from shapely.ops import unary_union
from shapely.prepared import prep

from topocli.errors import InputError
from topocli.tow.ground_model import Goal, GotoMotion, GroundScene
from topocli.tow.ground_result import GroundResult, PlanInfo
from topocli.tow.simulate import (StepBudget, StepBudgetExhausted, TowSystem, budget_times, build_result,
                                  default_outline, default_start, robot_trajectories, simulate_arrays,
                                  simulate_scene, wrap)

__all__ = ["plan_to_goal", "formation", "simulate_checked", "obstacle_shapes", "route",
           "collision_free"]


def obstacle_shapes(scene: GroundScene) -> list:
    """Shapely geometries of the scene's obstacles, as given (the scene validator refuses
    polygons that are not simple, so no repair such as ``buffer(0)`` is needed or wanted: it
    would cut a bow-tie to one lobe)."""
    out = []
    for ob in scene.obstacles:
        if ob.type == "polygon":
            out.append(Polygon(ob.points, ob.holes))
        else:
            out.append(Point(ob.center).buffer(ob.radius, quad_segs=16))
    return out


def inflate(scene: GroundScene, d: float) -> list:
    """Obstacles grown by ``d`` with few vertices (disks as circumscribed octagons, polygons with
    mitred corners), so that the visibility graph stays small."""
    out = []
    for ob in scene.obstacles:
        if ob.type == "polygon":
            out.append(Polygon(ob.points, ob.holes).buffer(d, join_style="mitre", mitre_limit=3.0))
        else:
            out.append(Point(ob.center).buffer((ob.radius + d) / math.cos(math.pi / 8), quad_segs=2))
    return out


def route(start: np.ndarray, target: np.ndarray, inflated: list) -> list[np.ndarray] | None:
    """Shortest polyline from ``start`` to ``target`` avoiding the inflated obstacles.

    Returns ``None`` when no route exists.
    """
    if not inflated:
        return [start, target]
    union = unary_union(inflated)
    core = prep(union.buffer(-1e-7))
    nodes = [tuple(start), tuple(target)]
    geoms = getattr(union, "geoms", [union])
    for g in geoms:
        nodes.extend(tuple(c) for c in list(g.exterior.coords)[:-1])
    G = nx.Graph()
    for i, a in enumerate(nodes):
        for j in range(i + 1, len(nodes)):
            b = nodes[j]
            if not core.intersects(LineString([a, b])):
                G.add_edge(i, j, weight=math.dist(a, b))
    try:
        path = nx.shortest_path(G, 0, 1, weight="weight")
    except (nx.NetworkXNoPath, nx.NodeNotFound):
        return None
    return [np.asarray(nodes[k], dtype=float) for k in path]


def collision_free(scene: GroundScene, outline: list, poses: np.ndarray, robots: np.ndarray,
                   shapes: list, every: int = 5) -> bool:
    """True when payload footprints, robots and cables stay clear of the obstacles."""
    if not shapes:
        return True
    obs = prep(unary_union(shapes))
    body = np.asarray(outline, dtype=float)
    anchors = np.array([r.anchor for r in scene.robots], dtype=float)
    idx = list(range(0, len(poses), every)) + [len(poses) - 1]
    for k in idx:
        X, Y, th = poses[k]
        c, s = math.cos(th), math.sin(th)
        Rm = np.array([[c, -s], [s, c]])
        if obs.intersects(Polygon(body @ Rm.T + [X, Y])):
            return False
        for j, a in enumerate(anchors):
            P = np.array([X, Y]) + Rm @ a
            if obs.intersects(LineString([tuple(P), tuple(robots[k, j])])):
                return False
    return True


def _rot(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s], [s, c]])


def _robot_waypoints(com_route: list[np.ndarray], w: np.ndarray) -> list[list[np.ndarray]]:
    """Each robot's waypoints: ahead of the centre of mass by its lead vector ``w_j`` (given in
    the frame of the direction of motion) along every segment of the route."""
    out: list[list[np.ndarray]] = [[] for _ in range(len(w))]
    for k in range(len(com_route) - 1):
        d = com_route[k + 1] - com_route[k]
        if float(np.linalg.norm(d)) < 1e-9:
            continue
        R = _rot(math.atan2(d[1], d[0]))
        for j, wj in enumerate(w):
            out[j].append(com_route[k] + R @ wj)
            out[j].append(com_route[k + 1] + R @ wj)
    return out


def _synchronised_motion(wps: list[list[np.ndarray]], speed: float) -> list[list[GotoMotion]]:
    """Timed straight lines, one list per robot, every robot starting each line together."""
    motions: list[list[GotoMotion]] = [[] for _ in wps]
    for i in range(len(wps[0]) - 1):
        length = max(float(np.linalg.norm(w[i + 1] - w[i])) for w in wps)
        if length < 1e-9:
            continue
        for j, w in enumerate(wps):
            motions[j].append(GotoMotion(to=tuple(w[i + 1]), duration=length / speed))
    return motions


def formation(scene: GroundScene, system: TowSystem, starts: np.ndarray, speed: float,
              budget: StepBudget | None = None) -> tuple[float, np.ndarray, float]:
    """The straight-line equilibrium of the robots' formation (Theorems 5.1.1 and 5.1.2).

    One robot: theta = psi - alpha with the robot |rho| + L ahead of the centre of mass.
    Several robots: found by simulating the formation (the robots' starting offsets) towing
    along a straight line until the payload translates; by rotation invariance the same
    relative configuration is reached for every direction psi.

    Returns
    -------
    tuple
        (delta, w, theta_rate): theta = psi - delta at equilibrium; ``w[j]`` is robot j's
        position relative to the centre of mass in the frame of the motion; the payload's
        angular rate at the end of the calibration (0 when it converged).
    """
    if len(starts) == 1:
        a = system.anchors[0]
        lead = float(np.linalg.norm(a)) + float(system.lengths[0])
        return math.atan2(a[1], a[0]), np.array([[lead, 0.0]]), 0.0
    pose0 = np.asarray(scene.payload.pose, dtype=float)
    d = starts.mean(axis=0) - pose0[:2]
    psi = math.atan2(d[1], d[0])
    u = np.array([math.cos(psi), math.sin(psi)])
    dt = scene.simulation.dt
    dist = 15.0 * float(np.max(np.linalg.norm(system.anchors, axis=1) + system.lengths))
    times, cut = budget_times(int(math.ceil(dist / (speed * dt))), dt, budget)
    robots = starts[None, :, :] + (times * speed)[:, None, None] * u
    trace = simulate_arrays(system, pose0, robots, dt, budget=budget)
    if cut and trace.stopped is None:
        raise StepBudgetExhausted(trace, budget.limit)
    if trace.stopped is not None:
        raise InputError("the robots' starting formation cannot tow along a straight line: "
                         + trace.stopped, field="robots", hint="give starts that keep every cable "
                         "within its length when the robots move together")
    end = trace.poses[-1]
    w = (trace.robots[-1] - end[:2]) @ _rot(psi)
    return wrap(psi - end[2]), w, float(trace.xis[-1, 2])


def _attempt(scene: GroundScene, system: TowSystem, goal: Goal, starts: np.ndarray, S: np.ndarray,
             G: np.ndarray, u: np.ndarray, w: np.ndarray, inflated: list, approach_free,
             max_iterations: int, budget: StepBudget | None = None) -> tuple | None:
    """Simulate-and-correct rounds for one obstacle inflation; the best round or None.

    Raises
    ------
    StepBudgetExhausted
        When a round needs more steps than are left (after simulating those).
    """
    gth = goal.pose[2]
    dt = scene.simulation.dt
    lead = float(np.max(np.linalg.norm(w, axis=1)))
    approach = 3.0 * lead
    shift = np.zeros(2)
    best = None
    for it in range(1, max_iterations + 1):
        A = G - approach * u
        pre = route(S, A, inflated) if approach_free(A) else None
        if pre is None:
            approach *= 0.7
            if approach < 0.5 * lead:
                return best
            continue
        com_route = pre + [G + shift]
        wps = [[st] + way for st, way in zip(starts, _robot_waypoints(com_route, w))]
        motions = _synchronised_motion(wps, goal.speed)
        robots_cfg = [r.model_copy(update={"motion": mo, "start": tuple(st)})
                      for r, mo, st in zip(scene.robots, motions, starts)]
        trajs = robot_trajectories(scene.model_copy(update={"robots": robots_cfg}))
        times, cut = budget_times(max(1, int(math.ceil(max(t.duration for t in trajs) / dt))), dt, budget)
        robots = np.stack([t.positions(times) for t in trajs], axis=1)
        trace = simulate_arrays(system, scene.payload.pose, robots, dt, budget=budget)
        if cut and trace.stopped is None:
            raise StepBudgetExhausted(trace, budget.limit)
        end = trace.poses[-1]
        err_xy = float(np.linalg.norm(end[:2] - G))
        err_th = abs(wrap(end[2] - gth))
        ok = trace.stopped is None and err_xy <= goal.tolerance_xy and err_th <= goal.tolerance_theta
        cand = (ok, err_xy + err_th, it, trace, wps, com_route)
        if best is None or (cand[0], -cand[1]) > (best[0], -best[1]):
            best = cand
        if ok or trace.stopped is not None:
            break
        shift = shift - (end[:2] - G)
        if err_th > goal.tolerance_theta:
            approach = min(1.5 * approach, 12.0 * lead)  # phi decays exponentially with distance
    return best


def plan_to_goal(scene: GroundScene, goal: Goal, max_iterations: int = 8,
                 budget: StepBudget | None = None) -> GroundResult:
    """Plan straight-line towing that brings the payload to ``goal`` and verify it by simulation.

    Parameters
    ----------
    scene
        The scene (its robots' ``motion`` is ignored). With several robots they keep the
        formation of their starts, moving together along parallel lines (Theorem 5.1.2).
    goal
        Goal pose, tolerances, speed and obstacle clearance.
    max_iterations
        Simulate-and-correct rounds.
    budget
        Time steps all simulations may take together (default: the scene's ``simulation.max_steps``).

    Returns
    -------
    GroundResult
        ``status`` ``ok`` (reason ``goal_reached``) when the simulated plan ends within tolerance
        without collision; ``infeasible`` (``collision``, ``cable_stretched``); ``truncated``
        (``not_converged``: the rounds ran out; ``step_budget``: the steps ran out).
    """
    budget = budget if budget is not None else StepBudget(scene.simulation.max_steps)
    system = TowSystem.from_scene(scene)
    rho = np.linalg.norm(system.anchors, axis=1)
    if len(scene.robots) == 1 and rho[0] < 1e-6:
        raise InputError("the anchor is at the centre of mass, so towing cannot orient the payload",
                         field="robots.0.anchor", hint="attach the cable away from the centre of mass")
    starts = np.array([r.start if r.start is not None else
                       default_start(scene.payload.pose, r.anchor, r.cable_length)
                       for r in scene.robots], dtype=float)
    outline = default_outline(scene)
    shapes = obstacle_shapes(scene)
    gx, gy, _ = goal.pose
    G = np.array([gx, gy])
    S = np.asarray(scene.payload.pose[:2], dtype=float)
    if shapes:
        obs = unary_union(shapes)
        for name, pose in (("payload.pose", scene.payload.pose), ("goal", goal.pose)):
            c, s = math.cos(pose[2]), math.sin(pose[2])
            fp = Polygon(np.asarray(outline) @ np.array([[c, s], [-s, c]]) + pose[:2])
            if fp.intersects(obs):
                raise InputError(f"the payload at {name} {tuple(round(v, 3) for v in pose)} overlaps an "
                                 "obstacle", field=name, hint="move the pose into free space")
    try:
        return _plan(scene, goal, system, starts, outline, shapes, S, G, max_iterations, budget)
    except StepBudgetExhausted as exc:
        t = exc.trace.times[-1]
        return build_result(scene, system, exc.trace, mode="plan", obstacles=_outlines(shapes),
                            collision_free=collision_free(scene, outline, exc.trace.poses, exc.trace.robots, shapes)
                            if shapes else None, reason="step_budget",
                            message=f"{exc} after {t:.4g} s of simulated time (the plan is unfinished)")


def _plan(scene: GroundScene, goal: Goal, system: TowSystem, starts: np.ndarray, outline: list, shapes: list,
          S: np.ndarray, G: np.ndarray, max_iterations: int, budget: StepBudget | None) -> GroundResult:
    gth = goal.pose[2]
    radius = max(math.hypot(*p) for p in outline)
    delta, w, _ = formation(scene, system, starts, goal.speed, budget)
    psi = gth + delta
    u = np.array([math.cos(psi), math.sin(psi)])
    Rg = _rot(psi)
    obs_clear = prep(unary_union([s.buffer(goal.clearance) for s in shapes])) if shapes else None

    def approach_free(A: np.ndarray) -> bool:
        """The payload's swept footprint and the robots and cables ahead of it on the final line."""
        if obs_clear is None:
            return True
        c, s_ = math.cos(gth), math.sin(gth)
        body = np.asarray(outline) @ np.array([[c, s_], [-s_, c]])
        pts = np.vstack([body + A, body + G, A + w @ Rg.T, G + w @ Rg.T])
        return not obs_clear.intersects(MultiPoint([tuple(p) for p in pts]).convex_hull)

    best = None
    for grow in (1.0, 1.6, 2.4):  # re-plan with a wider berth while the towed payload cuts a corner
        inflated = inflate(scene, grow * radius + goal.clearance)
        attempt = _attempt(scene, system, goal, starts, S, G, u, w, inflated, approach_free,
                           max_iterations, budget)
        if attempt is None:
            continue
        free = collision_free(scene, outline, attempt[3].poses, attempt[3].robots, shapes)
        cand = (free,) + attempt
        if best is None or (cand[0], cand[1], -cand[2]) > (best[0], best[1], -best[2]):
            best = cand
        if (free and cand[1]) or not shapes:
            break
    if best is None:
        raise InputError("no obstacle-free route and straight final approach for the payload to "
                         "the goal", field="goal",
                         hint="move the goal or the obstacles, or lower goal.clearance")
    free, ok, _, it, trace, wps, com_route = best
    end = trace.poses[-1]
    err_xy = float(np.linalg.norm(end[:2] - G))
    err_th = abs(wrap(end[2] - gth))
    plan = PlanInfo(goal=tuple(goal.pose), tolerance_xy=goal.tolerance_xy,
                    tolerance_theta=goal.tolerance_theta,
                    robot_waypoints=[[tuple(p) for p in way] for way in wps],
                    payload_route=[tuple(p) for p in com_route], final_error_xy=err_xy,
                    final_error_theta=err_th, iterations=it,
                    equilibrium_heading_offset=delta)
    if not free:
        reason, msg = "collision", "the simulated plan touches an obstacle"
    elif trace.stopped is not None:
        reason, msg = "cable_stretched", trace.stopped
    elif not ok:
        reason, msg = "not_converged", (f"after {it} rounds the simulated plan ends {err_xy:.3g} m / "
                                        f"{err_th:.3g} rad from the goal")
    else:
        reason, msg = "goal_reached", f"goal reached within tolerance after {it} round(s)"
    return build_result(scene, system, trace, mode="plan", collision_free=free, obstacles=_outlines(shapes),
                        reason=reason, message=msg, plan=plan)


def _outlines(shapes: list) -> list[list[tuple[float, float]]]:
    return [[tuple(c) for c in list(s.exterior.coords)[:-1]] for s in shapes]


def simulate_checked(scene: GroundScene, budget: StepBudget | None = None) -> GroundResult:
    """Simulate the scene's prescribed robot motion; with obstacles, check and report collisions.

    ``budget`` bounds the steps (default: the scene's ``simulation.max_steps``): a longer motion ends ``truncated``.
    """
    budget = budget if budget is not None else StepBudget(scene.simulation.max_steps)
    reason, msg = "simulated", ""
    try:
        trace, system = simulate_scene(scene, budget)
    except StepBudgetExhausted as exc:
        trace, system = exc.trace, TowSystem.from_scene(scene)
        reason, msg = "step_budget", f"{exc} after {exc.trace.times[-1]:.4g} s of simulated time"
    shapes = obstacle_shapes(scene)
    free = collision_free(scene, default_outline(scene), trace.poses, trace.robots, shapes) if shapes else None
    if free is False and reason == "simulated":
        reason, msg = "collision", "the payload or a cable touches an obstacle"
    return build_result(scene, system, trace, collision_free=free, obstacles=_outlines(shapes), reason=reason,
                        message=msg)
