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

    # Cost: block diagonal, the same per-segment matrix for x and y (assembled as COO directly).
    bs = 2 * nb
    li, lj = np.meshgrid(np.arange(bs), np.arange(bs), indexing="ij")
    vals = np.concatenate([np.kron(cost_matrix(p, r, float(T[j])), np.eye(2)).ravel() for j in range(ns)])
    offs = np.repeat(np.arange(ns) * bs, bs * bs)
    P = sp.csc_matrix((2.0 * vals, (np.tile(li.ravel(), ns) + offs, np.tile(lj.ravel(), ns) + offs)),
                      shape=(nv, nv))  # Clarabel minimises 1/2 x'Px
    q = np.zeros(nv)

    eqs = equality_system(ns, p, T, bc, continuity)
    Aeq, beq = eqs.A, eqs.b

    # Inequalities: every control point of segment j in region j (COO assembled directly).
    rows_l, cols_l, vals_l, h_parts = [], [], [], []
    r0 = 0
    for j, reg in enumerate(regions):
        A = np.asarray(reg.A, float)
        norms = np.linalg.norm(A, axis=1)
        A = A / norms[:, None]
        b = np.asarray(reg.b, float) / norms
        mj = len(A)
        kk, ff = np.meshgrid(np.arange(nb), np.arange(mj), indexing="ij")
        rr = (r0 + kk * mj + ff).ravel()
        base = ((j * nb) + kk.ravel()) * 2
        rows_l += [rr, rr]
        cols_l += [base, base + 1]
        vals_l += [np.tile(A[:, 0], nb), np.tile(A[:, 1], nb)]
        h_parts.append(np.tile(b, nb))
        r0 += nb * mj
    G = sp.csr_matrix((np.concatenate(vals_l), (np.concatenate(rows_l), np.concatenate(cols_l))), shape=(r0, nv))
    h = np.concatenate(h_parts)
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
        seg_cost = np.array([sum(float(ctrl[j, :, c] @ cost_matrix(p, r, float(T[j])) @ ctrl[j, :, c])
                                 for c in range(2)) for j in range(ns)])
        grad = (1 - 2 * r) / T * seg_cost + eqs.residual_derivative(x, T).T @ z
    return QPSolution("optimal", cost, ctrl, T, dt, grad)


@dataclass(frozen=True)
class EqualitySystem:
    """``A x = b`` plus its rows split into parts that scale as ``T_seg^-m`` (for dJ*/dT)."""

    A: sp.csr_matrix
    b: np.ndarray
    parts: sp.csr_matrix
    part_row: np.ndarray
    part_seg: np.ndarray
    part_m: np.ndarray

    def residual_derivative(self, x: np.ndarray, T: np.ndarray) -> sp.csr_matrix:
        """``d(A x - b)/dT`` as an (n_rows, N_s) matrix at ``x``: a part of order m changes by
        ``-m / T_seg`` times its value (the row scaling does not matter where ``A x = b``)."""
        vals = (self.parts @ x) * (-self.part_m / T[self.part_seg])
        return sp.csr_matrix((vals, (self.part_row, self.part_seg)), shape=(self.A.shape[0], len(T)))


def equality_system(ns: int, p: int, T: np.ndarray, bc: Boundary, continuity: int) -> EqualitySystem:
    """Boundary conditions and junction continuity as ``A x = b`` over the stacked control points.

    ``x[((j * (p + 1)) + k) * 2 + c]`` is coordinate c of control point k of segment j.
    Junction rows are scaled by their largest entry for conditioning.

    Returns
    -------
    EqualitySystem
    """
    nb = p + 1
    nv = ns * nb * 2
    ks = np.arange(nb)
    prow, pcol, pval, part_row, part_seg, part_m = [], [], [], [], [], []
    rhs: list[float] = []

    def eq(parts: list[tuple[int, int, np.ndarray, int]], value: float) -> None:
        r = len(rhs)
        for seg, m, coef, c in parts:
            nz = np.nonzero(coef)[0]
            k = len(part_seg)
            prow.extend([k] * len(nz))
            pcol.extend(((seg * nb + ks[nz]) * 2 + c).tolist())
            pval.extend(coef[nz].tolist())
            part_row.append(r)
            part_seg.append(seg)
            part_m.append(m)
        rhs.append(value)

    one = np.zeros(nb)
    one[0] = 1.0
    last = np.zeros(nb)
    last[-1] = 1.0
    for c in range(2):
        eq([(0, 0, one, c)], float(bc.start[c]))
        eq([(ns - 1, 0, last, c)], float(bc.goal[c]))
    ends = [(1, bc.start_vel, bc.goal_vel)]
    if p >= 2:
        ends.append((2, bc.start_acc, bc.goal_acc))
    for m, v_start, v_goal in ends:
        a0, _ = end_derivative_rows(p, m, float(T[0]))
        _, a1 = end_derivative_rows(p, m, float(T[-1]))
        for c in range(2):
            if v_start is not None:
                eq([(0, m, a0, c)], float(v_start[c]))
            if v_goal is not None:
                eq([(ns - 1, m, a1, c)], float(v_goal[c]))
    for j in range(ns - 1):
        for m in range(continuity + 1):
            _, a1 = end_derivative_rows(p, m, float(T[j]))
            a0, _ = end_derivative_rows(p, m, float(T[j + 1]))
            s = max(np.abs(a1).max(), np.abs(a0).max())
            for c in range(2):
                eq([(j, m, a1 / s, c), (j + 1, m, -a0 / s, c)], 0.0)
    parts = sp.csr_matrix((pval, (prow, pcol)), shape=(len(part_seg), nv))
    part_row_a = np.asarray(part_row)
    A = sp.csr_matrix((np.ones(len(part_row)), (part_row_a, np.arange(len(part_row)))),
                      shape=(len(rhs), len(part_row))) @ parts
    return EqualitySystem(A=sp.csr_matrix(A), b=np.asarray(rhs), parts=parts, part_row=part_row_a,
                          part_seg=np.asarray(part_seg), part_m=np.asarray(part_m, dtype=float))


def trajectory_cost(control: np.ndarray, durations: np.ndarray, r: int) -> float:
    """``int ||q^(r)||^2 dt`` of a piecewise Bezier trajectory from its control points."""
    total = 0.0
    p = control.shape[1] - 1
    for j in range(len(control)):
        Q = cost_matrix(p, r, float(durations[j]))
        for c in range(2):
            total += float(control[j, :, c] @ Q @ control[j, :, c])
    return total
