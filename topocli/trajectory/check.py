"""Sampling of piecewise Bezier trajectories and their verification, independent of any solver."""

from __future__ import annotations

import numpy as np

from topocli.topology.rays import RaySet
from topocli.topology.signature import polyline_signature
from topocli.trajectory.bernstein import evaluate
from topocli.trajectory.model import TrajectoryVerification
from topocli.world.geometry import path_clearance
from topocli.world.model import World


def sample(control: np.ndarray, durations: np.ndarray, per_segment: int) -> np.ndarray:
    """Samples ``[t, x, y, vx, vy, ax, ay]`` with ``per_segment`` intervals per segment.

    Parameters
    ----------
    control
        ``(N_s, p + 1, 2)`` control points.
    durations
        ``(N_s,)`` segment durations.
    per_segment
        Sampling intervals per segment (junctions are sampled once).

    Returns
    -------
    numpy.ndarray
        ``(N_s * per_segment + 1, 7)``.
    """
    rows = []
    t0 = 0.0
    ns = len(control)
    for j in range(ns):
        T = float(durations[j])
        s = np.linspace(0.0, 1.0, per_segment + 1)
        if j < ns - 1:
            s = s[:-1]
        pos = evaluate(control[j], T, s, 0)
        vel = evaluate(control[j], T, s, 1)
        acc = evaluate(control[j], T, s, 2)
        rows.append(np.column_stack([t0 + s * T, pos, vel, acc]))
        t0 += T
    return np.vstack(rows)


def verify(world: World, rays: RaySet, control: np.ndarray, durations: np.ndarray, expected_H: list[int],
           expected_h: list[int] | None, radius: float, continuity: int, start: np.ndarray, goal: np.ndarray,
           start_vel: np.ndarray, goal_vel: np.ndarray, per_segment: int = 400) -> TrajectoryVerification:
    """Check a trajectory: signature and clearance from a dense sampling, continuity, boundary values.

    Parameters
    ----------
    world
        The world (its obstacles as given, not the convex hulls).
    rays
        Reference rays defining the classes.
    control, durations
        The trajectory.
    expected_H, expected_h
        The class it must be in (``expected_h`` None when only homology is asked).
    radius
        Robot radius: the clearance must be at least this.
    continuity
        Derivative orders ``0..continuity`` must agree at junctions.
    start, goal, start_vel, goal_vel
        Boundary conditions.
    per_segment
        Dense sampling intervals per segment.

    Returns
    -------
    TrajectoryVerification
    """
    S = sample(control, durations, per_segment)
    pts = S[:, 1:3]
    sig = polyline_signature(pts, rays)
    sig_ok = list(sig.H) == list(expected_H) and (expected_h is None or list(sig.h) == list(expected_h))
    clearance = path_clearance(world, pts)
    scale = max(world.workspace.width, world.workspace.height)
    tol_geo = 1e-6 * scale
    jumps = []
    for m in range(continuity + 1):
        worst = 0.0
        ref = 1.0
        for j in range(len(control) - 1):
            a = evaluate(control[j], float(durations[j]), np.array([1.0]), m)[0]
            b = evaluate(control[j + 1], float(durations[j + 1]), np.array([0.0]), m)[0]
            worst = max(worst, float(np.linalg.norm(a - b)))
            ref = max(ref, float(np.linalg.norm(a)), float(np.linalg.norm(b)))
        jumps.append(worst / ref)
    cont_ok = all(jv <= 1e-6 for jv in jumps)
    v0 = evaluate(control[0], float(durations[0]), np.array([0.0]), 1)[0]
    v1 = evaluate(control[-1], float(durations[-1]), np.array([1.0]), 1)[0]
    berr = max(float(np.linalg.norm(control[0, 0] - start)), float(np.linalg.norm(control[-1, -1] - goal)),
               float(np.linalg.norm(v0 - start_vel)), float(np.linalg.norm(v1 - goal_vel)))
    b_ok = berr <= tol_geo
    free = clearance >= radius - tol_geo
    return TrajectoryVerification(
        samples_checked=len(pts), H_recomputed=list(sig.H), h_recomputed=list(sig.h), signature_ok=sig_ok,
        clearance=float(clearance), robot_radius=radius, collision_free=free, continuity_order=continuity,
        continuity_max_jump=jumps, continuity_ok=cont_ok, boundary_error=berr, boundary_ok=b_ok,
        ok=sig_ok and free and cont_ok and b_ok)
