"""Lemke's complementary pivoting method for the LCP of eq. 6.5.24.

Find ``z >= 0`` with ``w = q + M z >= 0`` and ``z . w = 0``. Lemke's method (Cottle, Pang and
Stone, "The Linear Complementarity Problem", 4.4) augments the problem with an artificial
variable ``z0`` and covering vector ``d = 1``: ``w = q + M z + d z0``, starts from the basis of
all ``w`` with ``z0`` entering, and pivots complementary variables in until ``z0`` leaves. Ties in
the ratio test are broken lexicographically (rows of the current basis inverse), which rules out
cycling on degenerate problems; ``z0`` leaves whenever it is among the tied rows. For the
contact LCPs here ``M = dt G M^-1 G^T`` is symmetric positive semi-definite, for which the
method is guaranteed to find a solution when one exists (copositive-plus matrices).

Why by hand and compiled: no maintained Python LCP package exists, and the solver runs every
time step (tens of thousands of times a simulated minute), so it is a numba kernel over a dense
tableau (sizes here are tens of rows).
"""

from __future__ import annotations

import numpy as np
from numba import njit

LEMKE_OK, LEMKE_RAY, LEMKE_MAX_PIVOTS = 0, 1, 2


@njit(cache=True)
def lemke(M: np.ndarray, q: np.ndarray, max_pivots: int = 0, tol: float = 1e-12):
    """Solve the LCP (q, M) by Lemke's method.

    Parameters
    ----------
    M
        (m, m) matrix.
    q
        (m,) vector.
    max_pivots
        Pivot budget (0: ``50 m + 100``).
    tol
        Pivot entries at most ``tol`` (relative to the column's largest) are treated as zero.

    Returns
    -------
    z : ndarray
        The solution (zeros when the status is not ``LEMKE_OK``).
    pivots : int
        Pivots made.
    status : int
        ``LEMKE_OK``, ``LEMKE_RAY`` (ray termination: no solution found) or ``LEMKE_MAX_PIVOTS``.
    """
    m = q.shape[0]
    z = np.zeros(m)
    if m == 0:
        return z, 0, LEMKE_OK
    if np.min(q) >= 0.0:
        return z, 0, LEMKE_OK
    if max_pivots <= 0:
        max_pivots = 50 * m + 100
    # Tableau columns: w_0..w_{m-1}, z_0..z_{m-1}, z0 (artificial), rhs.  T x = rhs with basis B.
    ncol = 2 * m + 2
    T = np.zeros((m, ncol))
    for i in range(m):
        T[i, i] = 1.0
        for j in range(m):
            T[i, m + j] = -M[i, j]
        T[i, 2 * m] = -1.0
        T[i, 2 * m + 1] = q[i]
    basis = np.arange(m)
    art = 2 * m
    rhs = 2 * m + 1
    # First pivot: z0 enters on the row of the most negative q (lexicographic ties).
    r = 0
    for i in range(1, m):
        if q[i] < q[r]:
            r = i
    entering = art
    pivots = 0
    while True:
        # Pivot on (r, entering).
        piv = T[r, entering]
        for j in range(ncol):
            T[r, j] /= piv
        for i in range(m):
            if i != r:
                f = T[i, entering]
                if f != 0.0:
                    for j in range(ncol):
                        T[i, j] -= f * T[r, j]
        leaving = basis[r]
        basis[r] = entering
        pivots += 1
        if leaving == art:
            break
        if pivots >= max_pivots:
            return np.zeros(m), pivots, LEMKE_MAX_PIVOTS
        # The complement of the variable that left enters.
        entering = leaving + m if leaving < m else leaving - m
        colmax = 0.0
        for i in range(m):
            colmax = max(colmax, abs(T[i, entering]))
        thresh = tol * max(colmax, 1.0)
        r = -1
        for i in range(m):
            a = T[i, entering]
            if a <= thresh:
                continue
            if r < 0:
                r = i
                continue
            # Lexicographic comparison of (rhs, B^-1 row) / pivot entry; z0's row wins ties.
            ra = T[r, entering]
            d = T[i, rhs] / a - T[r, rhs] / ra
            scale = 1e-12 * (abs(T[i, rhs] / a) + abs(T[r, rhs] / ra) + 1e-300)
            if d < -scale:
                r = i
            elif d <= scale:
                if basis[i] == art:
                    r = i
                elif basis[r] != art:
                    for j in range(m):
                        dj = T[i, j] / a - T[r, j] / ra
                        if dj < -1e-15:
                            r = i
                            break
                        if dj > 1e-15:
                            break
        if r < 0:
            return np.zeros(m), pivots, LEMKE_RAY
    for i in range(m):
        b = basis[i]
        if m <= b < 2 * m:
            z[b - m] = max(T[i, rhs], 0.0)
    return z, pivots, LEMKE_OK


def lcp_residual(M: np.ndarray, q: np.ndarray, z: np.ndarray) -> float:
    """Largest violation of the LCP conditions: ``max(-z, -w, |z_i w_i|)`` with ``w = q + M z``."""
    if len(q) == 0:
        return 0.0
    w = q + M @ z
    return float(max(np.max(-z), np.max(-w), np.max(np.abs(z * w)), 0.0))


def lcp_qp(M: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Reference solution of the LCP for symmetric positive semi-definite M: the QP
    ``min 1/2 z^T M z + q^T z, z >= 0`` (its KKT conditions are the LCP), by cvxpy/Clarabel.

    For tests; lazily imports cvxpy (heavy).
    """
    import cvxpy as cp

    m = len(q)
    z = cp.Variable(m)
    Ms = 0.5 * (M + M.T)
    prob = cp.Problem(cp.Minimize(0.5 * cp.quad_form(z, cp.psd_wrap(Ms)) + q @ z), [z >= 0])
    prob.solve(solver=cp.CLARABEL)
    return np.maximum(np.asarray(z.value, dtype=float), 0.0)


def lcp_enumerate(M: np.ndarray, q: np.ndarray, tol: float = 1e-9) -> list[np.ndarray]:
    """Every solution of the LCP from a complementary basis (brute force over 2^m bases; tests)."""
    m = len(q)
    out = []
    for mask in range(1 << m):
        S = [i for i in range(m) if mask >> i & 1]  # z_S basic, w_S = 0
        z = np.zeros(m)
        if S:
            # Least squares handles singular principal blocks (redundant contacts); a basis counts
            # only when its system is consistent.
            MS = M[np.ix_(S, S)]
            zs = np.linalg.lstsq(MS, -q[S], rcond=1e-10)[0]
            if not np.allclose(MS @ zs, -q[S], atol=tol * (1 + np.abs(q).max())):
                continue
            z[S] = zs
        w = q + M @ z
        if np.all(z >= -tol) and np.all(w >= -tol):
            out.append(np.maximum(z, 0.0))
    return out
