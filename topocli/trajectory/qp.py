"""The corridor QP (eq. 3.3.1): piecewise Bezier trajectory, every control point of segment j in
the convex region j, continuity at the junctions, boundary conditions; min int ||q^(r)||^2.

Solved with Clarabel's own Python API (the solver cvxpy would call): the problem is built as
sparse matrices once per time allocation, which keeps one solve at a few milliseconds and makes
the time-allocation loop (3.3.2) cheap. No scipy: the matrices are handed to Clarabel as
:class:`CSC` (the attributes it reads of a ``scipy.sparse.csc_matrix``), and the equality
system (a few hundred entries) is dense; importing scipy.sparse cost about 0.3-0.6 s CPU, a
fifth of the whole ``plan-trajectory`` command.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property, lru_cache, partial

import numpy as np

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
class CSC:
    """A compressed-sparse-column matrix as Clarabel reads one: ``data``, ``indices`` (row of each
    entry, sorted within a column, no duplicates: ``has_canonical_format``), ``indptr``, ``shape``.
    Clarabel's Python API takes these attributes of a ``scipy.sparse.csc_matrix`` (a test checks
    that both give the same solution), so the command needs no scipy import."""

    data: np.ndarray
    indices: np.ndarray
    indptr: np.ndarray
    shape: tuple[int, int]
    has_canonical_format: bool = True

    def toarray(self) -> np.ndarray:
        """The dense matrix."""
        out = np.zeros(self.shape)
        cols = np.repeat(np.arange(self.shape[1]), np.diff(self.indptr))
        out[self.indices, cols] = self.data
        return out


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
    hessian_of: Callable[[], np.ndarray | None] | None = field(default=None, repr=False)

    @cached_property
    def hessian(self) -> np.ndarray | None:
        """``d2J*/dT_i dT_j`` at the solution's active set, computed when first read (a line
        search reads it only at the points it accepts); None when the solve gave no KKT system."""
        return None if self.hessian_of is None else self.hessian_of()


@dataclass
class _KKTPoint:
    """The optimum of the equality-constrained QP of an active set, with what its derivatives need."""

    x: np.ndarray
    y_eq: np.ndarray  # multipliers of the (scaled) boundary and continuity rows
    K: np.ndarray  # the KKT matrix (dense)
    P: np.ndarray  # the full cost matrix (dense, Clarabel's 2x)
    fac: np.ndarray  # per equality part: T_seg^-m over its row's scale
    W: np.ndarray  # the active region rows
    mu: np.ndarray  # their multipliers


def solve_corridor_qp(regions: list[Region], durations: np.ndarray, bc: Boundary, degree: int,
                      r: int, continuity: int, gradient: bool = False) -> QPSolution:
    """Solve the corridor QP for one time allocation (builds a :class:`CorridorQP` and solves once).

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
        Also return ``dJ*/dT`` from the multipliers (envelope theorem).

    Returns
    -------
    QPSolution
        ``status`` is ``optimal``, ``infeasible`` or ``error``.
    """
    return CorridorQP(regions, bc, degree, r, continuity).solve(durations, gradient)


#: Most repair rounds (KKT solves) of the warm-started active set before Clarabel takes over.
ROUNDS = 14


class CorridorQP:
    """The corridor QP of fixed regions, assembled once and re-solved for many time allocations.

    Only the cost blocks (``T_j^(1 - 2r)`` times a fixed matrix, Bernstein on normalised time) and
    the values of the equality rows (parts scaling as ``T_seg^-m``) depend on the durations; the
    sparsity pattern and the region rows do not. So the matrices are built once and each solve
    only rescales their values. (Clarabel's in-place ``update`` was tried: it keeps the first
    solve's equilibration, which made minimum-jerk problems fail where a fresh solver succeeds,
    and it would make a solve depend on the ones before it; a fresh solver is cheap here.)

    Parameters
    ----------
    regions, bc, degree, r, continuity
        As for :func:`solve_corridor_qp`.
    """

    def __init__(self, regions: list[Region], bc: Boundary, degree: int, r: int, continuity: int) -> None:
        import clarabel

        self._clarabel = clarabel
        ns = len(regions)
        p = degree
        nb = p + 1
        self.ns, self.p, self.nb, self.r = ns, p, nb, r
        nv = ns * nb * 2
        self.nv = nv
        # Cost: block diagonal, per segment kron(Q(T=1), I2), scaled by T_j^(1-2r); upper triangle only.
        bs = 2 * nb
        self.Q1 = cost_matrix(p, r, 1.0)
        blk = np.kron(self.Q1, np.eye(2))
        bi, bj = np.nonzero(np.triu(np.ones((bs, bs))))
        rows = np.concatenate([bi + j * bs for j in range(ns)])
        cols = np.concatenate([bj + j * bs for j in range(ns)])
        base = np.tile(2.0 * blk[bi, bj], ns)  # Clarabel minimises 1/2 x'Px
        seg = np.repeat(np.arange(ns), len(bi))
        order = np.lexsort((rows, cols))
        self._P_rows, self._P_cols = rows[order], cols[order]
        self._P_base, self._P_seg = base[order], seg[order]
        self._P_indptr = np.searchsorted(self._P_cols, np.arange(nv + 1)).astype(np.int64)

        eqs = _unit_equality_system(ns, p, _boundary_key(bc), continuity)
        self.eqs = eqs
        n_eq = eqs.A.shape[0]
        self.n_eq = n_eq
        # Equality entries: one COO entry per nonzero of each part (parts of one row are in
        # different segments' columns, so no two entries share a position).
        e_part, e_cols = np.nonzero(eqs.parts)
        e_rows = eqs.part_row[e_part]
        e_base = eqs.parts[e_part, e_cols]
        # Row scale for conditioning: the largest |entry| of the row at the current T.
        self._part_absmax = np.abs(eqs.parts).max(axis=1)
        # Inequalities: every control point of segment j in region j (normalised rows).
        g_rows, g_cols, g_vals, h_parts = [], [], [], []
        r0 = 0
        for j, reg in enumerate(regions):
            A = np.asarray(reg.A, float)
            norms = np.linalg.norm(A, axis=1)
            A = A / norms[:, None]
            b = np.asarray(reg.b, float) / norms
            mj = len(A)
            kk, ff = np.meshgrid(np.arange(nb), np.arange(mj), indexing="ij")
            rr = (r0 + kk * mj + ff).ravel()
            cb = ((j * nb) + kk.ravel()) * 2
            g_rows += [rr, rr]
            g_cols += [cb, cb + 1]
            g_vals += [np.tile(A[:, 0], nb), np.tile(A[:, 1], nb)]
            h_parts.append(np.tile(b, nb))
            r0 += nb * mj
        self.n_ineq = r0
        g_rows_a = np.concatenate(g_rows) + n_eq if g_rows else np.zeros(0, int)
        rows = np.concatenate([e_rows, g_rows_a])
        cols = np.concatenate([e_cols, np.concatenate(g_cols) if g_cols else np.zeros(0, int)])
        vals = np.concatenate([e_base, np.concatenate(g_vals) if g_vals else np.zeros(0)])
        part = np.concatenate([e_part, np.full(len(g_rows_a), -1)])
        order = np.lexsort((rows, cols))
        self._A_rows, self._A_cols = rows[order], cols[order]
        self._A_base, self._A_part = vals[order], part[order]
        self._A_indptr = np.searchsorted(self._A_cols, np.arange(nv + 1)).astype(np.int64)
        self._eq_mask = self._A_part >= 0
        self._b = np.concatenate([eqs.b, np.concatenate(h_parts) if h_parts else np.zeros(0)])
        self._cones = [clarabel.ZeroConeT(n_eq), clarabel.NonnegativeConeT(r0)]
        settings = clarabel.DefaultSettings()
        settings.verbose = False
        settings.tol_gap_abs = 1e-9
        settings.tol_gap_rel = 1e-9
        settings.tol_feas = 1e-9
        self._settings = settings
        # Dense parts for the KKT path: equality entries (values scale per part), region rows.
        self._E_rows, self._E_cols, self._E_base, self._E_part = e_rows, e_cols, e_base, e_part
        G = np.zeros((r0, nv))
        if g_rows:
            G[np.concatenate(g_rows), np.concatenate(g_cols)] = np.concatenate(g_vals)
        self._G, self._h = G, self._b[n_eq:]
        self._var_seg = np.repeat(np.arange(ns), bs)  # segment of each variable
        self.solves = 0
        self.kkt_solves = 0
        self._active: np.ndarray | None = None  # region rows active at the last solve
        self._sensitivity: tuple | None = None  # (T, KKT point, dx/dT, dmu/dT) of the last Hessian

    def _factors(self, T: np.ndarray) -> np.ndarray:
        """Per equality part: ``T_seg^-m`` divided by its row's scale (largest entry at T)."""
        eqs = self.eqs
        f = T[eqs.part_seg] ** (-eqs.part_m)
        scale = np.zeros(self.n_eq)
        np.maximum.at(scale, eqs.part_row, self._part_absmax * f)
        # Boundary rows keep their unit scale (they are not rescaled in equality_system either).
        single = np.bincount(eqs.part_row, minlength=self.n_eq) == 1
        scale[single] = 1.0
        return f / scale[eqs.part_row]

    def matrices(self, T: np.ndarray) -> tuple[CSC, CSC, np.ndarray]:
        """``(P_upper, A, b)`` of the QP at durations ``T`` (Clarabel's form)."""
        Pdata = self._P_base * T[self._P_seg] ** (1 - 2 * self.r)
        fac = self._factors(T)
        Adata = self._A_base.copy()
        Adata[self._eq_mask] *= fac[self._A_part[self._eq_mask]]
        P = CSC(Pdata, self._P_rows, self._P_indptr, (self.nv, self.nv))
        A = CSC(Adata, self._A_rows, self._A_indptr, (self.n_eq + self.n_ineq, self.nv))
        return P, A, self._b

    def solve(self, durations: np.ndarray, gradient: bool = False, hessian: bool = False) -> QPSolution:
        """Solve at ``durations``; with ``gradient`` also ``dJ*/dT``, with ``hessian`` also
        ``d2J*/dT2`` (computed when the solution's ``hessian`` is first read). Only the cost and
        the equality rows depend on the durations; the region rows do not.

        First the KKT system of the equality-constrained QP whose equalities are the boundary and
        continuity rows plus the region rows active at the previous solve (warm start), repaired
        for a few rounds (add violated rows, drop rows with negative multipliers); its solution is
        accepted only when it satisfies every KKT condition of the full QP (feasible, multipliers
        of the active rows >= 0; the QP is strictly convex on its feasible set, so that point is
        THE optimum). Otherwise, and at the first solve, Clarabel solves it; its active set is
        kept for the next solve and, when a Hessian is asked for, polished by the same KKT system
        (exact multipliers, and the matrix the Hessian needs).

        The gradient is the envelope theorem's; the Hessian is its derivative at the solution's
        active set (the sensitivity of the KKT solution, ``d(x, y)/dT = -K^-1 dK/dT (x, y)``, from
        one more solve with the same KKT matrix and N_s right-hand sides). It is the Hessian of
        ``J*`` wherever the active set does not change nearby (strict complementarity).
        """
        T = np.asarray(durations, dtype=float)
        self.solves += 1
        t0 = time.perf_counter()
        # cold, Clarabel: from the equality-only optimum, the repair converged in 22 of 28
        # corridors on Fig. 3.6 but needed up to 30 rounds, more CPU than one Clarabel solve
        pt = self._active_set(T, lstsq=hessian) if self._active is not None else None
        if pt is not None:
            self.kkt_solves += 1
            x, z_eq = pt.x, pt.y_eq
        else:
            P, A, b = self.matrices(T)
            try:
                sol = self._clarabel.DefaultSolver(P, np.zeros(self.nv), A, b, self._cones, self._settings).solve()
            except Exception:  # noqa: BLE001 - a solver failure is a status, not a crash
                return QPSolution("error", float("inf"), None, T, time.perf_counter() - t0)
            st = str(sol.status)
            if st not in ("Solved", "AlmostSolved", "SolverStatus.Solved", "SolverStatus.AlmostSolved") \
                    or not np.all(np.isfinite(np.asarray(sol.x))):
                status = "infeasible" if "Infeasible" in st else "error"
                return QPSolution(status, float("inf"), None, T, time.perf_counter() - t0)
            x = np.asarray(sol.x)
            zz = np.asarray(sol.z)
            z_eq = zz[: self.n_eq]
            # interior-point complementarity: on an active row the multiplier dominates the slack
            z_in, s_in = zz[self.n_eq:], np.asarray(sol.s)[self.n_eq:]
            self._active = np.flatnonzero(z_in > s_in)
            if hessian:  # the Hessian needs the KKT matrix (the gradient only Clarabel's multipliers)
                pt = self._active_set(T, rounds=2)
                if pt is not None:
                    x, z_eq = pt.x, pt.y_eq
        dt = time.perf_counter() - t0
        ctrl = x.reshape(self.ns, self.nb, 2)
        # per-segment cost x_j' Q(T_j) x_j (both coordinates)
        seg_cost = np.einsum("jkc,kl,jlc->j", ctrl, self.Q1, ctrl) * T ** (1 - 2 * self.r)
        cost = float(seg_cost.sum())
        grad = hess = None
        if gradient or hessian:
            fac = self._factors(T)
            grad = (1 - 2 * self.r) / T * seg_cost + z_eq @ self.eqs.residual_derivative(x, T, fac)
            if hessian and pt is not None:
                hess = partial(self._hessian, T, pt, seg_cost)
        return QPSolution("optimal", cost, ctrl, T, dt, grad, hess)

    def _hessian(self, T: np.ndarray, pt: _KKTPoint, seg_cost: np.ndarray) -> np.ndarray | None:
        """``d2J*/dT2`` at a KKT point (see :meth:`solve`).

        With ``g_i = dP/dT_i``-part + ``y' dE/dT_i x`` (envelope theorem), its total derivative is
        the explicit second derivative (diagonal: segment i's cost and rows scale as powers of T_i)
        plus ``v_i' dx/dT_j + (dE/dT_i x)' dy/dT_j`` with ``v_i = dP/dT_i x + dE/dT_i' y``; and
        ``K d(x, y, mu)/dT_j = -(v_j, dE/dT_j x, 0)``. So ``H = diag - R' K^-1 R`` with the
        columns of R stacking ``(v_j, dE/dT_j x, 0)``.
        """
        eqs, r, ns = self.eqs, self.r, self.ns
        x, y, fac = pt.x, pt.y_eq, pt.fac
        m, seg, row = eqs.part_m, eqs.part_seg, eqs.part_row
        ax = eqs.parts_times(x)
        explicit = (1 - 2 * r) * (-2 * r) / T ** 2 * seg_cost + np.bincount(
            seg, weights=y[row] * fac * m * (m + 1) / T[seg] ** 2 * ax, minlength=ns)
        u = (1 - 2 * r) / T[self._var_seg] * (pt.P @ x) + eqs.parts_t_times(y[row] * fac * (-m / T[seg]))
        R = np.zeros((len(pt.K), ns))
        R[np.arange(self.nv), self._var_seg] = u
        R[self.nv: self.nv + self.n_eq] = eqs.residual_derivative(x, T, fac)
        try:
            D = -np.linalg.solve(pt.K, R)  # d(x, y, mu)/dT
        except np.linalg.LinAlgError:  # a degenerate active set: no unique sensitivity
            return None
        self._sensitivity = (T, pt, D[: self.nv], D[self.nv + self.n_eq:])
        H = np.diag(explicit) + R.T @ D
        return 0.5 * (H + H.T)

    def _predicted_active(self, T: np.ndarray) -> np.ndarray | None:
        """The active set at ``T`` predicted to first order from the last Hessian's sensitivity
        (rows whose multiplier stays >= 0, plus rows the predicted x violates), when that Hessian
        was taken at the current active set; a warm start only (the KKT test decides)."""
        if self._sensitivity is None:
            return None
        T0, pt, dx, dmu = self._sensitivity
        if self._active is None or not np.array_equal(pt.W, self._active):
            return None
        step = T - T0
        x = pt.x + dx @ step
        mu = pt.mu + dmu @ step
        violated = np.flatnonzero(self._G @ x - self._h > 1e-9)
        return np.union1d(pt.W[mu >= 0], violated)

    def seed_active(self, control: np.ndarray, tol: float = 1e-7, parent: "CorridorQP | None" = None) -> None:
        """Warm-start the next solve with the region rows that ``control`` (a solution of another
        corridor, e.g. the one these regions were re-grown around) meets with equality, and with
        ``parent``'s active rows: a re-grown corridor has one row per (segment, control point,
        obstacle or workspace side) in the same order, and its optimum is near the parent's, so
        the same rows tend to be active (re-grown regions are max-margin, so ``control`` itself
        is rarely tight on them)."""
        x = np.asarray(control, float).ravel()
        slack = self._h - self._G @ x  # the region rows do not depend on T
        W = np.flatnonzero(slack <= tol)
        if parent is not None and parent._active is not None and parent.n_ineq == self.n_ineq:
            W = np.union1d(W, parent._active)
        self._active = W

    def _dense(self, T: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Full dense cost matrix, equality rows and per-part factors at ``T`` (for the KKT path)."""
        Pd = np.zeros((self.nv, self.nv))
        vals = self._P_base * T[self._P_seg] ** (1 - 2 * self.r)
        Pd[self._P_rows, self._P_cols] = vals
        Pd[self._P_cols, self._P_rows] = vals
        fac = self._factors(T)
        E = np.zeros((self.n_eq, self.nv))
        E[self._E_rows, self._E_cols] = self._E_base * fac[self._E_part]
        return Pd, E, fac

    def _active_set(self, T: np.ndarray, rounds: int = ROUNDS, tol: float = 1e-9,
                    lstsq: bool = True) -> _KKTPoint | None:
        """The optimum from the KKT system of the warm-start active set, or None.

        Dense linear algebra (the system has a few hundred rows): one ``numpy.linalg.solve`` is
        about a tenth of a Clarabel solve here. ``None`` when a few repair rounds do not reach a
        point satisfying every KKT condition within ``tol`` (the caller then runs Clarabel).
        """
        ne, nv = self.n_eq, self.nv
        Pd, E, fac = self._dense(T)
        G, h, be = self._G, self._h, self.eqs.b
        predicted = self._predicted_active(T)
        W = self._active if predicted is None else predicted
        scale = max(1.0, float(np.abs(Pd).max()))
        seen: set[bytes] = set()
        careful = singular = False
        for _ in range(rounds):
            C = np.vstack([E, G[W]])
            m = len(C)
            K = np.zeros((nv + m, nv + m))
            K[:nv, :nv] = Pd
            K[:nv, nv:] = C.T
            K[nv:, :nv] = C
            rhs = np.concatenate([np.zeros(nv), be, h[W]])
            try:
                sol = np.linalg.solve(K, rhs)
            except np.linalg.LinAlgError:
                # Dependent active rows (e.g. a junction on the face two cells share: both cells'
                # rows on it plus continuity): the least-squares solution has the unique x and one
                # choice of multipliers; a negative one is then dropped, which removes the
                # dependency. Once per call, and only for the Newton refinement (``lstsq``): an SVD
                # costs about ten LU solves, more than Clarabel's fallback saves the L-BFGS path.
                if singular or not lstsq:
                    return None
                singular = True
                sol = np.linalg.lstsq(K, rhs, rcond=None)[0]
            if not np.all(np.isfinite(sol)) or np.abs(K @ sol - rhs).max() > tol * scale * 10:
                return None
            x, y = sol[:nv], sol[nv:]
            mu = y[ne:]
            viol = G @ x - h
            add = np.flatnonzero(viol > tol)
            drop = mu < -tol * scale
            if not len(add) and not drop.any():
                self._active = W
                return _KKTPoint(x=x, y_eq=y[:ne], K=K, P=Pd, fac=fac, W=W, mu=mu)
            key = W.tobytes()
            if key in seen:  # cycling between sets: from now on one change per round
                careful = True
            seen.add(key)
            if careful:
                if drop.any():
                    W = np.delete(W, int(np.argmin(mu)))
                else:
                    W = np.union1d(W, [add[int(np.argmax(viol[add]))]])
            else:
                W = np.union1d(W[~drop], add)
        return None


def _boundary_key(bc: Boundary) -> tuple:
    return tuple(None if v is None else tuple(float(c) for c in v)
                 for v in (bc.start, bc.goal, bc.start_vel, bc.goal_vel, bc.start_acc, bc.goal_acc))


@lru_cache(maxsize=64)
def _unit_equality_system(ns: int, p: int, bc_key: tuple, continuity: int) -> "EqualitySystem":
    """The equality system at unit durations, shared by every corridor QP of the same shape (its
    rows are built in Python, which cost more than the solves it serves). Treated as read-only."""
    bc = Boundary(*(None if v is None else np.asarray(v) for v in bc_key))
    return equality_system(ns, p, np.ones(ns), bc, continuity)


@dataclass(frozen=True)
class EqualitySystem:
    """``A x = b`` plus its rows split into parts that scale as ``T_seg^-m`` (for dJ*/dT)."""

    A: np.ndarray  # dense: (rows, variables)
    b: np.ndarray
    parts: np.ndarray  # dense: (parts, variables)
    part_row: np.ndarray
    part_seg: np.ndarray
    part_m: np.ndarray

    @cached_property
    def _nonzeros(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        r, c = np.nonzero(self.parts)  # row-major, as a CSR matrix stores them
        return r, c, self.parts[r, c]

    def parts_times(self, x: np.ndarray) -> np.ndarray:
        """``parts @ x`` over the nonzeros, summed in CSR order (one entry after the other, as
        scipy.sparse did: a dense product rounds differently, and the Newton path follows it)."""
        r, c, v = self._nonzeros
        return np.bincount(r, weights=v * x[c], minlength=self.parts.shape[0])

    def parts_t_times(self, y: np.ndarray) -> np.ndarray:
        """``parts.T @ y`` over the nonzeros, in the same order."""
        r, c, v = self._nonzeros
        return np.bincount(c, weights=v * y[r], minlength=self.parts.shape[1])

    def residual_derivative(self, x: np.ndarray, T: np.ndarray, factors: np.ndarray | None = None) -> np.ndarray:
        """``d(A(T) x)/dT`` as a dense (n_rows, N_s) array at a fixed ``x``.

        The system is taken as built at unit durations: at ``T`` part p is ``factors_p`` times
        its unit value (default ``T_seg^-m``; the corridor QP passes ``T_seg^-m`` over its row's
        scale, held fixed), so its derivative is ``-m / T_seg`` times its value at ``T``, in
        column ``seg``. (A row scale that changes with T does not matter where ``A x = b``.)
        """
        f = T[self.part_seg] ** (-self.part_m) if factors is None else factors
        vals = self.parts_times(x) * f * (-self.part_m / T[self.part_seg])
        out = np.zeros((self.A.shape[0], len(T)))
        np.add.at(out, (self.part_row, self.part_seg), vals)
        return out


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
    parts = np.zeros((len(part_seg), nv))
    parts[prow, pcol] = pval  # the parts of one row are in different segments' columns: no overlap
    part_row_a = np.asarray(part_row)
    A = np.zeros((len(rhs), nv))
    np.add.at(A, part_row_a, parts)
    return EqualitySystem(A=A, b=np.asarray(rhs), parts=parts, part_row=part_row_a,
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
