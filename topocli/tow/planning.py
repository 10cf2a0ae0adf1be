"""Planning towing motion to a goal pose from straight-line primitives (the stable motion of
Theorem 5.1.1), verified by simulating the plan.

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
"""

from __future__ import annotations

import math

import networkx as nx
import numpy as np
from shapely.geometry import LineString, Point, Polygon
from shapely.ops import unary_union
from shapely.prepared import prep

from topocli.errors import InputError
from topocli.tow.ground_model import Goal, GotoMotion, GroundScene
from topocli.tow.ground_result import GroundResult, PlanInfo
from topocli.tow.simulate import (TowSystem, build_result, default_outline, default_start,
                                  robot_trajectories, simulate_arrays, wrap)

__all__ = ["plan_to_goal", "simulate_checked", "obstacle_shapes", "route", "collision_free"]


def obstacle_shapes(scene: GroundScene) -> list:
    """Shapely geometries of the scene's obstacles."""
    out = []
    for ob in scene.obstacles:
        if ob.type == "polygon":
            out.append(Polygon(ob.points).buffer(0))
        else:
            out.append(Point(ob.center).buffer(ob.radius, quad_segs=16))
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


def _robot_waypoints(com_route: list[np.ndarray], lead: float) -> list[np.ndarray]:
    """Robot waypoints leading the centre of mass by ``lead`` along each segment."""
    pts: list[np.ndarray] = []
    for k in range(len(com_route) - 1):
        d = com_route[k + 1] - com_route[k]
        n = float(np.linalg.norm(d))
        if n < 1e-9:
            continue
        d = d / n
        pts.append(com_route[k] + lead * d)
        pts.append(com_route[k + 1] + lead * d)
    return pts


def _attempt(scene: GroundScene, system: TowSystem, goal: Goal, start: np.ndarray, S: np.ndarray,
             G: np.ndarray, u: np.ndarray, lead: float, inflated: list, approach_free,
             max_iterations: int) -> tuple | None:
    """Simulate-and-correct rounds for one obstacle inflation; the best round or None."""
    robot = scene.robots[0]
    gth = goal.pose[2]
    dt = scene.simulation.dt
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
        wps = [start] + _robot_waypoints(com_route, lead)
        motion = []
        for p0, p1 in zip(wps[:-1], wps[1:]):
            length = float(np.linalg.norm(p1 - p0))
            if length > 1e-9:
                motion.append(GotoMotion(to=tuple(p1), duration=length / goal.speed))
        trajs = robot_trajectories(scene.model_copy(update={"robots": [robot.model_copy(update={
            "motion": motion, "start": tuple(start)})]}))
        n = max(1, int(math.ceil(trajs[0].duration / dt)))
        robots = trajs[0].positions(np.arange(n + 1) * dt)[:, None, :]
        trace = simulate_arrays(system, scene.payload.pose, robots, dt)
        end = trace.poses[-1]
        err_xy = float(np.linalg.norm(end[:2] - G))
        err_th = abs(wrap(end[2] - gth))
        cand = (err_xy <= goal.tolerance_xy and err_th <= goal.tolerance_theta, err_xy + err_th,
                it, trace, wps, com_route)
        if best is None or (cand[0], -cand[1]) > (best[0], -best[1]):
            best = cand
        if cand[0]:
            break
        shift = shift - (end[:2] - G)
        if err_th > goal.tolerance_theta:
            approach = min(1.5 * approach, 12.0 * lead)  # phi decays exponentially with distance
    return best


def plan_to_goal(scene: GroundScene, goal: Goal, max_iterations: int = 8) -> GroundResult:
    """Plan straight-line towing that brings the payload to ``goal`` and verify it by simulation.

    Parameters
    ----------
    scene
        The scene (one towing robot; its ``motion`` is ignored).
    goal
        Goal pose, tolerances, speed and obstacle clearance.
    max_iterations
        Simulate-and-correct rounds.

    Returns
    -------
    GroundResult
        ``status`` is ``ok`` when the simulated plan ends within tolerance without collision,
        ``not_converged`` or ``collision`` otherwise.
    """
    if len(scene.robots) != 1:
        raise InputError("goal planning uses one towing robot (the primitive of Theorem 5.1.1); "
                         f"the scene has {len(scene.robots)}", field="robots",
                         hint="keep one robot in the scene for --goal")
    robot = scene.robots[0]
    a = np.asarray(robot.anchor, dtype=float)
    rho = float(np.linalg.norm(a))
    if rho < 1e-6:
        raise InputError("the anchor is at the centre of mass, so towing cannot orient the payload",
                         field="robots.0.anchor", hint="attach the cable away from the centre of mass")
    alpha = math.atan2(a[1], a[0])
    lead = rho + robot.cable_length
    outline = default_outline(scene)
    radius = max(math.hypot(*p) for p in outline)
    shapes = obstacle_shapes(scene)
    gx, gy, gth = goal.pose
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
    psi = gth + alpha
    u = np.array([math.cos(psi), math.sin(psi)])
    system = TowSystem.from_scene(scene)
    start = np.asarray(robot.start if robot.start is not None else
                       default_start(scene.payload.pose, robot.anchor, robot.cable_length), dtype=float)
    obs_clear = prep(unary_union([s.buffer(goal.clearance) for s in shapes])) if shapes else None

    def approach_free(A: np.ndarray) -> bool:
        """The payload's swept footprint and the cable ahead of it on the final straight line."""
        if obs_clear is None:
            return True
        c, s_ = math.cos(gth), math.sin(gth)
        body = np.asarray(outline) @ np.array([[c, s_], [-s_, c]])
        sweep = unary_union([Polygon(body + A), Polygon(body + G)]).convex_hull
        ahead = LineString([tuple(A), tuple(G + lead * u)])
        return not (obs_clear.intersects(sweep) or obs_clear.intersects(ahead))

    best = None
    for grow in (1.0, 1.6, 2.4):  # re-plan with a wider berth while the towed payload cuts a corner
        inflated = [s.buffer(grow * radius + goal.clearance, quad_segs=4, join_style="mitre")
                    for s in shapes]
        attempt = _attempt(scene, system, goal, start, S, G, u, lead, inflated, approach_free,
                           max_iterations)
        if attempt is None:
            continue
        free = collision_free(scene, outline, attempt[3].poses, attempt[3].robots, shapes)
        cand = (free,) + attempt
        if best is None or (cand[0], cand[1], -cand[2]) > (best[0], best[1], -best[2]):
            best = cand
        if free or not shapes:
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
                    tolerance_theta=goal.tolerance_theta, robot_waypoints=[tuple(p) for p in wps],
                    payload_route=[tuple(p) for p in com_route], final_error_xy=err_xy,
                    final_error_theta=err_th, iterations=it)
    if not free:
        status, msg = "collision", "the simulated plan touches an obstacle"
    elif not ok:
        status, msg = "not_converged", (f"after {it} rounds the simulated plan ends {err_xy:.3g} m / "
                                        f"{err_th:.3g} rad from the goal")
    elif trace.failures:
        status, msg = "solver_failed", f"the SOCP solver failed on {trace.failures} steps"
    else:
        status, msg = "ok", f"goal reached within tolerance after {it} round(s)"
    polys = [[tuple(c) for c in list(s.exterior.coords)[:-1]] for s in shapes]
    return build_result(scene, system, trace, mode="plan", collision_free=free, obstacles=polys,
                        status=status, message=msg, plan=plan)


def simulate_checked(scene: GroundScene) -> GroundResult:
    """Simulate the scene's prescribed robot motion; with obstacles, check and report collisions."""
    from topocli.tow.simulate import simulate_scene

    trace, system = simulate_scene(scene)
    shapes = obstacle_shapes(scene)
    free = collision_free(scene, default_outline(scene), trace.poses, trace.robots, shapes) if shapes else None
    polys = [[tuple(c) for c in list(s.exterior.coords)[:-1]] for s in shapes]
    status, msg = (("collision", "the payload or a cable touches an obstacle") if free is False
                   else (None, ""))
    return build_result(scene, system, trace, collision_free=free, obstacles=polys, status=status,
                        message=msg)
