"""The corridor QP (eq. 3.3.1): piecewise Bezier trajectory, every control point of segment j in
the convex region j, continuity at the junctions, boundary conditions; min int ||q^(r)||^2.

Solved with Clarabel's own Python API (the solver cvxpy would call): the problem is built as
sparse matrices once per time allocation, which keeps one solve at a few milliseconds and makes
the time-allocation loop (3.3.2) cheap.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from topocli.trajectory.bernstein import cost_matrix, end_derivative_rows


@dataclass(frozen=True)
class Region:
    """A convex region ``{q : A q <= b}`` (rows of A need not be normalised)."""

    A: np.ndarray
    b: np.ndarray

    def contains(self, pts: np.ndarray, tol: float = 1e-9) -> np.ndarray:
        """Whether each point satisfies every inequality within ``tol``."""
        P = np.asarray(pts, dtype=float).reshape(-1, 2)
        return np.all(P @ self.A.T <= self.b[None, :] + tol, axis=1)


@dataclass(frozen=True)
class Boundary:
    """Start/goal position and velocity (and optionally acceleration)."""

    start: np.ndarray
    goal: np.ndarray
    start_vel: np.ndarray
    goal_vel: np.ndarray
    start_acc: np.ndarray | None = None
    goal_acc: np.ndarray | None = None


@dataclass
class QPSolution:
    """Outcome of one corridor QP."""

    status: str
    cost: float
    control: np.ndarray | None  # (N_s, p + 1, 2)
    durations: np.ndarray
    solve_time: float
    gradient: np.ndarray | None = None  # dJ*/dT_j by the envelope theorem (when asked for)


def solve_corridor_qp(regions: list[Region], durations: np.ndarray, bc: Boundary, degree: int,
                      r: int, continuity: int, gradient: bool = False) -> QPSolution:
    """Solve the corridor QP for a fixed time allocation.

    Parameters
    ----------
    regions
        One convex region per segment; all control points of segment j satisfy region j.
    durations
        Segment durations (positive), summing to t_f.
    bc
        Boundary conditions.
    degree
        Bezier degree ``p`` (``p + 1`` basis functions per coordinate).
    r
        Derivative order of the cost.
    continuity
        The trajectory is ``continuity`` times continuously differentiable at junctions.
    gradient
        Also return ``dJ*/dT`` from the multipliers (envelope theorem: only the cost and the
        equality rows depend on the durations; the region constraints do not).

    Returns
    -------
    QPSolution
        ``status`` is ``optimal``, ``infeasible`` or ``error``.
    """
    import clarabel

    ns = len(regions)
    p = degree
    nb = p + 1
    T = np.asarray(durations, dtype=float)
    nv = ns * nb * 2

    def idx(j: int, k: int, c: int) -> int:
        return ((j * nb) + k) * 2 + c

    # Cost: block diagonal, the same per-segment matrix for x and y.
    blocks = []
    for j in range(ns):
        Q = cost_matrix(p, r, float(T[j]))
        blocks.append(np.kron(Q, np.eye(2)))
    P = sp.block_diag(blocks, format="csc")
    P = 2.0 * P  # Clarabel minimises 1/2 x'Px
    q = np.zeros(nv)

    Aeq, beq = equality_system(ns, p, T, bc, continuity)

    # Inequalities: every control point of segment j in region j.
    g_rows, g_cols, g_vals, h = [], [], [], []
    r0 = 0
    for j, reg in enumerate(regions):
        A = np.asarray(reg.A, float)
        b = np.asarray(reg.b, float)
        norms = np.linalg.norm(A, axis=1)
        A = A / norms[:, None]
        b = b / norms
        for k in range(nb):
            for f in range(len(A)):
                g_rows += [r0, r0]
                g_cols += [idx(j, k, 0), idx(j, k, 1)]
                g_vals += [A[f, 0], A[f, 1]]
                h.append(b[f])
                r0 += 1
    G = sp.csr_matrix((g_vals, (g_rows, g_cols)), shape=(r0, nv))
    Afull = sp.vstack([Aeq, G], format="csc")
    bfull = np.concatenate([beq, np.asarray(h)])
    cones = [clarabel.ZeroConeT(Aeq.shape[0]), clarabel.NonnegativeConeT(r0)]
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    settings.tol_gap_abs = 1e-9
    settings.tol_gap_rel = 1e-9
    settings.tol_feas = 1e-9
    t0 = time.perf_counter()
    try:
        solver = clarabel.DefaultSolver(sp.triu(P, format="csc"), q, Afull, bfull, cones, settings)
        sol = solver.solve()
    except Exception:  # noqa: BLE001 - a solver failure is a status, not a crash
        return QPSolution("error", float("inf"), None, T, time.perf_counter() - t0)
    dt = time.perf_counter() - t0
    st = str(sol.status)
    if st not in ("Solved", "AlmostSolved", "SolverStatus.Solved", "SolverStatus.AlmostSolved") \
            or not np.all(np.isfinite(np.asarray(sol.x))):
        status = "infeasible" if "Infeasible" in st else "error"
        return QPSolution(status, float("inf"), None, T, dt)
    x = np.asarray(sol.x)
    ctrl = x.reshape(ns, nb, 2)
    cost = float(x @ (P @ x)) / 2.0
    grad = None
    if gradient:
        z = np.asarray(sol.z)[: Aeq.shape[0]]
        grad = np.zeros(ns)
        for j in range(ns):
            seg_cost = sum(float(ctrl[j, :, c] @ cost_matrix(p, r, float(T[j])) @ ctrl[j, :, c]) for c in range(2))
            h = 1e-6 * float(T[j])
            Tp = T.copy()
            Tp[j] += h
            Ap, bp = equality_system(ns, p, Tp, bc, continuity)
            dres = ((Ap @ x - bp) - (Aeq @ x - beq)) / h
            grad[j] = (1 - 2 * r) / float(T[j]) * seg_cost + float(z @ dres)
    return QPSolution("optimal", cost, ctrl, T, dt, grad)


def equality_system(ns: int, p: int, T: np.ndarray, bc: Boundary, continuity: int) -> tuple[sp.csr_matrix, np.ndarray]:
    """Boundary conditions and junction continuity as ``A x = b`` over the stacked control points.

    ``x[((j * (p + 1)) + k) * 2 + c]`` is coordinate c of control point k of segment j.

    Returns
    -------
    (scipy.sparse.csr_matrix, numpy.ndarray)
    """
    nb = p + 1
    nv = ns * nb * 2

    def idx(j: int, k: int, c: int) -> int:
        return ((j * nb) + k) * 2 + c

    rows: list[np.ndarray] = []
    rhs: list[float] = []

    def eq(coeffs: dict[int, float], value: float) -> None:
        row = np.zeros(nv)
        for i, v in coeffs.items():
            row[i] += v
        rows.append(row)
        rhs.append(value)

    for c in range(2):
        eq({idx(0, 0, c): 1.0}, float(bc.start[c]))
        eq({idx(ns - 1, p, c): 1.0}, float(bc.goal[c]))
    for c in range(2):
        a0, _ = end_derivative_rows(p, 1, float(T[0]))
        eq({idx(0, k, c): a0[k] for k in range(nb) if a0[k] != 0}, float(bc.start_vel[c]))
        _, a1 = end_derivative_rows(p, 1, float(T[-1]))
        eq({idx(ns - 1, k, c): a1[k] for k in range(nb) if a1[k] != 0}, float(bc.goal_vel[c]))
        if bc.start_acc is not None and p >= 2:
            a0, _ = end_derivative_rows(p, 2, float(T[0]))
            eq({idx(0, k, c): a0[k] for k in range(nb) if a0[k] != 0}, float(bc.start_acc[c]))
        if bc.goal_acc is not None and p >= 2:
            _, a1 = end_derivative_rows(p, 2, float(T[-1]))
            eq({idx(ns - 1, k, c): a1[k] for k in range(nb) if a1[k] != 0}, float(bc.goal_acc[c]))
    for j in range(ns - 1):
        for m in range(continuity + 1):
            _, a1 = end_derivative_rows(p, m, float(T[j]))
            a0, _ = end_derivative_rows(p, m, float(T[j + 1]))
            # Normalise each row by its largest entry for conditioning.
            s = max(np.abs(a1).max(), np.abs(a0).max())
            for c in range(2):
                coeffs: dict[int, float] = {}
                for k in range(nb):
                    if a1[k] != 0:
                        coeffs[idx(j, k, c)] = coeffs.get(idx(j, k, c), 0.0) + a1[k] / s
                    if a0[k] != 0:
                        coeffs[idx(j + 1, k, c)] = coeffs.get(idx(j + 1, k, c), 0.0) - a0[k] / s
                eq(coeffs, 0.0)
    return sp.csr_matrix(np.vstack(rows)), np.asarray(rhs)


def trajectory_cost(control: np.ndarray, durations: np.ndarray, r: int) -> float:
    """``int ||q^(r)||^2 dt`` of a piecewise Bezier trajectory from its control points."""
    total = 0.0
    p = control.shape[1] - 1
    for j in range(len(control)):
        Q = cost_matrix(p, r, float(durations[j]))
        for c in range(2):
            total += float(control[j, :, c] @ Q @ control[j, :, c])
    return total
