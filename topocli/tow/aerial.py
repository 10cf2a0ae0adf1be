"""Aerial payloads (section 5.2): the direct problem, its convex relaxation, uniqueness, inverse.

Model: the payload is represented by its anchor points p_i (the centre of mass is their
centroid, and for n = 1 a point c at distance r below the anchor), carrying m g split equally.
The direct problem minimises the potential m g c_vertical subject to ||p_i - q_i|| = l for taut
cables (<= l in general) and the rigid payload distances (eq. 5.2.5, 5.2.12); relaxing the
payload's equalities to <= gives the convex programs (5.2.7, 5.2.13). The multiplier of
``||p_i - q_i|| <= l`` is the cable tension; that of ``||p_i - p_j|| <= R`` the internal
(tensile) force of the payload along that edge.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

__all__ = ["planar_anchors", "spatial_anchors", "DirectSolution", "solve_relaxation",
           "kkt_multipliers", "cone_coefficients", "inverse_robots", "pairs_of", "rotation_zyx"]


def pairs_of(n: int) -> list[tuple[int, int]]:
    """Rigid payload edges: (0, 1) for n = 2; the triangle for n = 3."""
    return [(i, j) for i in range(n) for j in range(i + 1, n)] if n >= 2 else []


def rotation_zyx(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Rotation matrix Rz(yaw) Ry(pitch) Rx(roll)."""
    cr, sr, cp_, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch),
                               math.cos(yaw), math.sin(yaw))
    Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    Ry = np.array([[cp_, 0, sp], [0, 1, 0], [-sp, 0, cp_]])
    Rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    return Rz @ Ry @ Rx


def planar_anchors(n: int, pose: np.ndarray, size: float, r: float) -> tuple[np.ndarray, np.ndarray]:
    """Anchor points and centre of mass of a planar payload pose (x, y, theta).

    n = 1: the anchor is at distance r from the centre of mass, straight above it at theta = 0.
    n = 2: the anchors are at the centre +- R/2 along the payload axis (angle theta).
    """
    x, y, th = (float(v) for v in pose)
    c = np.array([x, y])
    if n == 1:
        return (c + r * np.array([-math.sin(th), math.cos(th)]))[None, :], c
    e = np.array([math.cos(th), math.sin(th)])
    return np.array([c - 0.5 * size * e, c + 0.5 * size * e]), c


def spatial_anchors(pose: np.ndarray, size: float) -> tuple[np.ndarray, np.ndarray]:
    """Anchors of an equilateral triangle of edge R, centred at the pose, and its centre."""
    c = np.asarray(pose[:3], dtype=float)
    rad = size / math.sqrt(3.0)
    body = np.array([[rad * math.cos(a), rad * math.sin(a), 0.0]
                     for a in (math.pi / 2, math.pi / 2 + 2 * math.pi / 3, math.pi / 2 + 4 * math.pi / 3)])
    return c + body @ rotation_zyx(*pose[3:6]).T, c


@dataclass
class DirectSolution:
    """A solution of the relaxed direct problem."""

    anchors: np.ndarray  # (n, d)
    com: np.ndarray  # (d,)
    tensions: np.ndarray  # (n,) cable multipliers
    internal: np.ndarray  # multipliers of the payload's distance constraints
    potential: float
    status: str
    tight: bool
    gaps: np.ndarray  # payload distance deficits R - ||p_i - p_j|| (or r - ||c - p|| for n = 1)
    solve_time_s: float


def solve_relaxation(q: np.ndarray, l: float, size: float, mass: float, gravity: float,
                     r: float = 0.2, tol: float = 1e-6) -> DirectSolution:
    """Solve the convex relaxation (5.2.7 / 5.2.13; the pendulum for n = 1) with cvxpy.

    Parameters
    ----------
    q
        (n, d) robot positions; d = 2 (vertical y) or 3 (vertical z).
    l
        Cable length.
    size
        R, the payload's anchor distance / triangle edge.
    mass, gravity
        Payload weight m g.
    r
        n = 1: distance from the anchor to the centre of mass.
    tol
        Relative tolerance on the payload distances for calling the relaxation tight.

    Returns
    -------
    DirectSolution
        Anchors, centre of mass, tensions (multipliers) and whether the relaxation is tight.
    """
    import cvxpy as cp  # heavy: imported only when a relaxation is solved

    q = np.asarray(q, dtype=float)
    n, d = q.shape
    p = cp.Variable((n, d))
    cables = [cp.norm(p[i] - q[i]) <= l for i in range(n)]
    mg = mass * gravity
    if n == 1:
        c = cp.Variable(d)
        internal = [cp.norm(c - p[0]) <= r]
        com = c
        ref = r
    else:
        internal = [cp.norm(p[i] - p[j]) <= size for i, j in pairs_of(n)]
        com = cp.sum(p, axis=0) / n
        ref = size
    prob = cp.Problem(cp.Minimize(mg * com[d - 1]), cables + internal)
    t0 = time.perf_counter()
    prob.solve(solver=cp.CLARABEL, tol_gap_abs=1e-10, tol_gap_rel=1e-10, tol_feas=1e-10)
    dt = time.perf_counter() - t0
    if p.value is None:
        nan = np.full((n, d), np.nan)
        return DirectSolution(nan, np.full(d, np.nan), np.full(n, np.nan), np.full(len(internal), np.nan),
                              math.nan, str(prob.status), False, np.full(len(internal), np.nan), dt)
    P = np.asarray(p.value, dtype=float)
    C = np.asarray(com.value, dtype=float)
    if n == 1:
        gaps = np.array([r - float(np.linalg.norm(C - P[0]))])
    else:
        gaps = np.array([size - float(np.linalg.norm(P[i] - P[j])) for i, j in pairs_of(n)])
    tens = np.array([float(cn.dual_value) for cn in cables])
    inner = np.array([float(cn.dual_value) for cn in internal])
    tight = bool(np.all(np.abs(gaps) <= tol * ref))
    return DirectSolution(P, C, tens, inner, float(prob.value), str(prob.status), tight, gaps, dt)


def kkt_multipliers(anchors: np.ndarray, com: np.ndarray, q: np.ndarray, mass: float,
                    gravity: float) -> tuple[np.ndarray, np.ndarray, float]:
    """Multipliers that make a configuration a static equilibrium, by least squares.

    Independent of any solver: given anchors p_i, the centre of mass and robots q_i, find cable
    tensions T_i and internal forces F (along the payload's edges, or anchor-to-centre for
    n = 1) such that every point of the payload model is in force balance. A cable shorter
    than the longest one (all have length l) is slack and gets no tension.

    Returns
    -------
    tuple
        (tensions, internal forces, residual norm / (m g)).
    """
    P = np.asarray(anchors, dtype=float)
    q = np.asarray(q, dtype=float)
    n, d = P.shape
    mg = mass * gravity
    ev = np.zeros(d)
    ev[-1] = 1.0
    if n == 1:
        # points: anchor p and centre c; unknowns T (cable), F (rod p-c, tension positive)
        u = (q[0] - P[0]) / np.linalg.norm(q[0] - P[0])
        e = (com - P[0]) / np.linalg.norm(com - P[0])
        M = np.zeros((2 * d, 2))
        M[:d, 0] = u
        M[:d, 1] = e
        M[d:, 1] = -e
        rhs = np.concatenate([np.zeros(d), mg * ev])
    else:
        prs = pairs_of(n)
        M = np.zeros((n * d, n + len(prs)))
        rhs = np.tile(mg / n * ev, n)
        for i in range(n):
            M[i * d:(i + 1) * d, i] = (q[i] - P[i]) / np.linalg.norm(q[i] - P[i])
        for k, (i, j) in enumerate(prs):
            e = (P[j] - P[i]) / np.linalg.norm(P[j] - P[i])
            M[i * d:(i + 1) * d, n + k] = e
            M[j * d:(j + 1) * d, n + k] = -e
    for i in range(1 if n == 1 else n):  # a slack cable carries nothing (complementarity)
        if np.linalg.norm(q[i] - P[i]) < (1 - 1e-6) * np.max(np.linalg.norm(q - P, axis=1)):
            M[:, i] = 0.0
    sol, *_ = np.linalg.lstsq(M, rhs, rcond=None)
    res = float(np.linalg.norm(M @ sol - rhs)) / mg
    k = 1 if n == 1 else n
    return sol[:k], sol[k:], res


def cone_coefficients(anchors: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Coefficients of q_i - p_i in the basis {p_i - p_j, p_i - p_k, e3} (Proposition 5.2.2).

    Returns an (3, 3) array; row i holds the coefficients for robot i. The cone condition holds
    when every entry is strictly positive (NaN where the basis is singular).
    """
    P = np.asarray(anchors, dtype=float)
    q = np.asarray(q, dtype=float)
    out = np.full((3, 3), np.nan)
    for i in range(3):
        j, k = [x for x in range(3) if x != i]
        Bm = np.column_stack([P[i] - P[j], P[i] - P[k], np.array([0.0, 0.0, 1.0])])
        if abs(np.linalg.det(Bm)) > 1e-12:
            out[i] = np.linalg.solve(Bm, q[i] - P[i])
    return out


def inverse_robots(anchors: np.ndarray, com: np.ndarray, l: float, mass: float, gravity: float,
                   spread: float) -> tuple[np.ndarray, np.ndarray]:
    """Robot positions that hold the payload at the given anchors with every cable taut.

    Each anchor carries m g / n; choosing an internal tensile force F = spread m g along each
    payload edge fixes the force each cable must supply, T_i u_i = m g / n e_v + F sum_j
    (p_i - p_j) / R, hence the cable direction u_i and q_i = p_i + l u_i. With F > 0 the robots
    satisfy the uniqueness conditions (||q1 - q2|| > R for n = 2; the cone condition for n = 3),
    and the convex relaxation is tight.

    Returns
    -------
    tuple
        (q, tensions).
    """
    P = np.asarray(anchors, dtype=float)
    n, d = P.shape
    mg = mass * gravity
    ev = np.zeros(d)
    ev[-1] = 1.0
    q = np.zeros_like(P)
    T = np.zeros(n)
    for i in range(n):
        f = mg / n * ev
        if n == 1:
            f = mg * (P[0] - com) / np.linalg.norm(P[0] - com)
        for a, b in pairs_of(n):
            if i in (a, b):
                j = b if i == a else a
                f = f + spread * mg * (P[i] - P[j]) / np.linalg.norm(P[i] - P[j])
        T[i] = float(np.linalg.norm(f))
        q[i] = P[i] + l * f / T[i]
    return q, T
