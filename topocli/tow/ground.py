"""Quasi-static towing with dry friction (section 5.1.1): the per-step convex program.

Each step finds the payload twist xi (body frame) that minimises the frictional dissipation
``sum_i mu lambda_n,i ||B_i xi||`` subject to the taut cables' constraints ``A xi >= b``
(eq. 5.1.1-5.1.14). The cable tensions are the multipliers of ``A xi >= b`` and the friction
forces the multipliers of the second-order cones, so the equilibrium (5.1.8), the friction
cones (5.1.12), maximal dissipation (5.1.14) and complementarity (5.1.6) can be checked from
them afterwards by code that does not trust the solver.

Why Clarabel directly rather than cvxpy: the program has 6 variables and at most 3 + 9 rows.
Even compiled once with Parameters and re-solved, cvxpy spends 3.5-4.5 ms per solve on this
machine (about 250 solves/s), which leaves no headroom for the 200 steps/s target for three
robots once the rest of a step is added; building the tiny conic problem for Clarabel (the SOCP
solver cvxpy itself ships with) and solving it takes about 1 ms (about 1000 steps/s).
``solve_twist_cvxpy`` keeps the cvxpy formulation as the reference the fast path is tested
against, and benchmarks/tow.py times both.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import clarabel
import numpy as np
import scipy.sparse as sp

from topocli.tow.body import normal_forces

__all__ = ["normal_forces", "support_matrices", "cable_rows", "TwistSolution", "solve_twist",
           "solve_twist_cvxpy", "CvxpyTwistSolver", "integrate_pose", "rot"]


def rot(theta: float) -> np.ndarray:
    """2x2 rotation matrix."""
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s], [s, c]])


def support_matrices(supports: np.ndarray) -> np.ndarray:
    """The 2x3 matrices B_i of eq. 5.1.9 / 5.1.13, stacked into shape (3, 2, 3)."""
    s = np.asarray(supports, dtype=float)
    B = np.zeros((len(s), 2, 3))
    B[:, 0, 0] = 1.0
    B[:, 1, 1] = 1.0
    B[:, 0, 2] = -s[:, 1]
    B[:, 1, 2] = s[:, 0]
    return B


def cable_rows(u_body: np.ndarray, rho: np.ndarray) -> np.ndarray:
    """Rows A_j of eq. 5.1.3 for unit cable directions ``u_body`` (k, 2) and anchors ``rho`` (k, 2)."""
    cross = rho[:, 0] * u_body[:, 1] - rho[:, 1] * u_body[:, 0]
    return np.column_stack([u_body[:, 0], u_body[:, 1], cross])


@dataclass
class TwistSolution:
    """One step's solution: twist, cable tensions, friction forces, solver status."""

    xi: np.ndarray  # (3,) body twist
    tensions: np.ndarray  # (k,) for the rows given
    friction: np.ndarray  # (3, 2) friction forces lambda_t,i (body frame)
    ok: bool
    status: str


_SETTINGS = None


def _settings() -> "clarabel.DefaultSettings":
    global _SETTINGS
    if _SETTINGS is None:
        st = clarabel.DefaultSettings()
        st.verbose = False
        st.tol_gap_abs = 1e-10
        st.tol_gap_rel = 1e-10
        st.tol_feas = 1e-10
        _SETTINGS = st
    return _SETTINGS


def solve_twist(A: np.ndarray, b: np.ndarray, B: np.ndarray, w: np.ndarray) -> TwistSolution:
    """Solve ``min sum_i w_i ||B_i xi||  s.t.  A xi >= b`` with Clarabel.

    Parameters
    ----------
    A, b
        (k, 3) and (k,) taut-cable constraints (k may be 0).
    B
        (3, 2, 3) support matrices.
    w
        (3,) weights mu * lambda_n,i.

    Returns
    -------
    TwistSolution
        Twist, tensions (multipliers of ``A xi >= b``) and friction forces (cone multipliers).
    """
    k = len(b)
    ns = len(w)
    if k == 0:
        return TwistSolution(np.zeros(3), np.zeros(0), np.zeros((ns, 2)), True, "no taut cable")
    nx = 3 + ns
    rows = np.zeros((k + 3 * ns, nx))
    rhs = np.zeros(k + 3 * ns)
    rows[:k, :3] = -A
    rhs[:k] = -b
    for i in range(ns):
        r = k + 3 * i
        rows[r, 3 + i] = -1.0
        rows[r + 1:r + 3, :3] = -B[i]
    q = np.concatenate([np.zeros(3), w])
    P = sp.csc_matrix((nx, nx))
    cones = [clarabel.NonnegativeConeT(k)] + [clarabel.SecondOrderConeT(3)] * ns
    solver = clarabel.DefaultSolver(P, q, sp.csc_matrix(rows), rhs, cones, _settings())
    sol = solver.solve()
    status = str(sol.status)
    ok = status in ("Solved", "AlmostSolved")
    x = np.asarray(sol.x)
    z = np.asarray(sol.z)
    friction = np.array([z[k + 3 * i + 1:k + 3 * i + 3] for i in range(ns)])
    return TwistSolution(x[:3].copy(), z[:k].copy(), friction, ok, status)


def solve_twist_cvxpy(A: np.ndarray, b: np.ndarray, B: np.ndarray, w: np.ndarray) -> TwistSolution:
    """The same program as :func:`solve_twist`, written in cvxpy (reference implementation)."""
    import cvxpy as cp

    xi = cp.Variable(3)
    obj = cp.Minimize(sum(w[i] * cp.norm(B[i] @ xi) for i in range(len(w))))
    cons = [A @ xi >= b] if len(b) else []
    prob = cp.Problem(obj, cons)
    prob.solve(solver=cp.CLARABEL)
    ok = prob.status in ("optimal", "optimal_inaccurate")
    lam = np.asarray(cons[0].dual_value, dtype=float).reshape(-1) if cons else np.zeros(0)
    return TwistSolution(np.asarray(xi.value, dtype=float), lam, np.full((len(w), 2), np.nan), ok,
                         prob.status)


class CvxpyTwistSolver:
    """The step program built once in cvxpy with Parameters and re-solved (for benchmarking).

    Slack cables keep their row with ``A_j = 0, b_j = -1`` so that the compiled problem's
    structure never changes.
    """

    def __init__(self, m: int, B: np.ndarray, w: np.ndarray) -> None:
        import cvxpy as cp

        self.cp = cp
        self.xi = cp.Variable(3)
        self.A = cp.Parameter((m, 3))
        self.b = cp.Parameter(m)
        self.cons = [self.A @ self.xi >= self.b]
        obj = cp.Minimize(sum(float(w[i]) * cp.norm(B[i] @ self.xi) for i in range(len(w))))
        self.prob = cp.Problem(obj, self.cons)
        self.m = m

    def solve(self, A: np.ndarray, b: np.ndarray) -> TwistSolution:
        """Solve for the given (m, 3) rows and (m,) right-hand side."""
        self.A.value = A
        self.b.value = b
        self.prob.solve(solver=self.cp.CLARABEL)
        lam = np.asarray(self.cons[0].dual_value, dtype=float).reshape(-1)
        return TwistSolution(np.asarray(self.xi.value, dtype=float), lam, np.zeros((3, 2)),
                             self.prob.status == "optimal", self.prob.status)


def integrate_pose(pose: np.ndarray, xi: np.ndarray, dt: float) -> np.ndarray:
    """Advance a pose (X, Y, theta) by the body twist ``xi`` for ``dt`` (exact on SE(2))."""
    vx, vy, w = xi
    a = w * dt
    if abs(a) < 1e-12:
        dx, dy = vx * dt, vy * dt
    else:
        s, c = math.sin(a), 1.0 - math.cos(a)
        dx = (s * vx - c * vy) / w
        dy = (c * vx + s * vy) / w
    R = rot(pose[2])
    d = R @ np.array([dx, dy])
    return np.array([pose[0] + d[0], pose[1] + d[1], pose[2] + a])
