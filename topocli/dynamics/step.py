"""One time step of the cable-object system with contacts (eq. 6.5.13, 6.5.21-6.5.26).

``(M + dt D) q'_u = M q' + dt (V + Q)`` gives the unconstrained velocity (drag D linearly
implicit, see ``drag``); the distances below ``delta`` linearised (6.5.21) give the LCP
``b + A lambda >= 0, lambda >= 0, lambda . (b + A lambda) = 0`` with
``A = dt G M~^-1 G^T`` and ``b = f + dt G q'_u`` (6.5.23-6.5.24), solved by Lemke's method;
then ``q'^{k+1} = q'_u + M~^-1 G^T lambda`` (6.5.25) and ``q^{k+1} = q^k + dt q'^{k+1}``
(6.5.26). ``M~ = M + dt D`` is block diagonal (chain block dense, disks diagonal), so one
Cholesky factor of the (n+2)-square chain block serves every solve of the step.

The robots act as forces ``f_L`` on ``w_0`` and ``f_R`` on ``w_n`` (generalised forces
``J_{w_0}^T f_L + J_{w_n}^T f_R``, the exact form of 6.5.3-6.5.5).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from topocli.dynamics.chain import chain_mass, chain_velocity_terms, point_jacobian_row
from topocli.dynamics.contacts import contact_capacity, contacts
from topocli.dynamics.drag import chain_drag
from topocli.dynamics.lcp import lemke


@njit(cache=True, fastmath=True)
def _cholesky(A: np.ndarray) -> np.ndarray:
    """Lower-triangular C with ``C C^T = A`` (A symmetric positive definite; by hand, as LAPACK's
    call overhead exceeds the work at this size)."""
    k = A.shape[0]
    C = np.zeros((k, k))
    for j in range(k):
        s = A[j, j]
        for p in range(j):
            s -= C[j, p] * C[j, p]
        d = np.sqrt(s)
        C[j, j] = d
        for i in range(j + 1, k):
            t = A[i, j]
            for p in range(j):
                t -= C[i, p] * C[j, p]
            C[i, j] = t / d
    return C


@njit(cache=True, fastmath=True)
def _forward(C: np.ndarray, B: np.ndarray) -> None:
    """In place: every row b of B (shape (r, k)) becomes ``C^-1 b``, C lower-triangular."""
    k = C.shape[0]
    for c in range(B.shape[0]):
        for i in range(k):
            s = B[c, i]
            for j in range(i):
                s -= C[i, j] * B[c, j]
            B[c, i] = s / C[i, i]


@njit(cache=True, fastmath=True)
def _backward(C: np.ndarray, x: np.ndarray) -> None:
    """In place: ``x <- C^-T x`` for lower-triangular C."""
    k = C.shape[0]
    for i in range(k - 1, -1, -1):
        s = x[i]
        for j in range(i + 1, k):
            s -= C[j, i] * x[j]
        x[i] = s / C[i, i]


@njit(cache=True)
def step(q, qd, dt, L, m, m_left, m_right, c_v, c_s, m_obj, c_obj, radii, r_end, bounds, delta,
         f_left, f_right):
    """Advance the state by one step (allocates its buffers; see ``step_into``)."""
    n = L.shape[0]
    no = m_obj.shape[0]
    cap = contact_capacity(n, no)
    f = np.empty(cap)
    G = np.empty((cap, n + 2 + 2 * no))
    kind = np.empty(cap, dtype=np.int64)
    return step_into(q, qd, dt, L, m, m_left, m_right, c_v, c_s, m_obj, c_obj, radii, r_end, bounds, delta,
                     f_left, f_right, f, G, kind)


@njit(cache=True)
def step_into(q, qd, dt, L, m, m_left, m_right, c_v, c_s, m_obj, c_obj, radii, r_end, bounds, delta,
              f_left, f_right, f, G, kind):
    """Advance the state by one step.

    Parameters
    ----------
    q, qd
        Generalised coordinates and velocities (thesis order, see ``chain``).
    dt
        Time step.
    L, m
        Segment lengths and masses (n,).
    m_left, m_right
        Masses of the robots at the ends.
    c_v, c_s
        Drag constants along / across the segments (per unit length).
    m_obj, c_obj, radii
        Disk masses, Stokes coefficients and radii (N,).
    r_end
        Robot radius (contact with disks and walls).
    bounds
        ``[xmin, ymin, xmax, ymax]``.
    delta
        Contact threshold.
    f_left, f_right
        Robot forces on the two ends (2,).
    f, G, kind
        Contact buffers of ``contact_capacity(n, N)`` rows (reused across steps).

    Returns
    -------
    q_new, qd_new : ndarray
    m_contacts : int
        LCP size.
    pivots : int
        Lemke pivots.
    status : int
        Lemke's status (0 ok).
    residual : float
        Complementarity residual ``max(-lambda, -(b + A lambda), |lambda_i (b + A lambda)_i|)``.
    min_distance : float
        Smallest distance function at the *start* of the step.
    """
    n = L.shape[0]
    no = m_obj.shape[0]
    nc = n + 2
    N = nc + 2 * no
    theta = q[2:nc].copy()
    dtheta = qd[2:nc].copy()
    M = np.empty((nc, nc))
    D = np.empty((nc, nc))
    V = np.empty(nc)
    chain_mass(theta, L, m, m_left, m_right, M)
    chain_drag(theta, L, c_v, c_s, D)
    chain_velocity_terms(theta, dtheta, L, m, m_right, V)
    Q = np.zeros(nc)
    Q[0] += f_left[0]
    Q[1] += f_left[1]
    point_jacobian_row(theta, L, n, f_right[0], f_right[1], Q)
    rhs = np.empty((1, nc))
    Mt = np.empty((nc, nc))
    for i in range(nc):
        acc = 0.0
        for j in range(nc):
            acc += M[i, j] * qd[j]
            Mt[i, j] = M[i, j] + dt * D[i, j]
        rhs[0, i] = acc + dt * (V[i] + Q[i])
    C = _cholesky(Mt)
    _forward(C, rhs)
    qd_u = np.empty(N)
    x = rhs[0].copy()
    _backward(C, x)
    qd_u[:nc] = x
    mo = np.empty(2 * no)
    for j in range(2 * no):
        mo[j] = m_obj[j % no] + dt * c_obj[j % no]
        qd_u[nc + j] = (m_obj[j % no] * qd[nc + j]) / mo[j]
    mc, dmin = contacts(q, L, radii, r_end, bounds, delta, f, G, kind)
    qd_new = qd_u
    pivots = 0
    status = 0
    residual = 0.0
    if mc > 0:
        # Z = C^-1 G_chain^T, so that G M~^-1 G^T = Z^T Z + (object part, diagonal masses).
        Z = np.empty((mc, nc))  # row p: C^-1 (grad f_p restricted to the chain)
        for p in range(mc):
            for i in range(nc):
                Z[p, i] = G[p, i]
        _forward(C, Z)
        A = np.empty((mc, mc))
        b = np.empty(mc)
        for p in range(mc):
            acc = 0.0
            for i in range(N):
                acc += G[p, i] * qd_u[i]
            b[p] = f[p] + dt * acc
            for r in range(p + 1):
                acc = 0.0
                for i in range(nc):
                    acc += Z[p, i] * Z[r, i]
                for j in range(2 * no):
                    gp = G[p, nc + j]
                    if gp != 0.0:
                        acc += gp * G[r, nc + j] / mo[j]
                A[p, r] = dt * acc
                A[r, p] = dt * acc
        lam, pivots, status = lemke(A, b, 0, 1e-12)
        for p in range(mc):
            acc = b[p]
            for r in range(mc):
                acc += A[p, r] * lam[r]
            residual = max(residual, -lam[p], -acc, abs(lam[p] * acc))
        # q'^{k+1} = q'_u + M~^-1 G^T lambda.
        y = np.zeros(nc)
        for p in range(mc):
            if lam[p] != 0.0:
                for i in range(nc):
                    y[i] += Z[p, i] * lam[p]
        _backward(C, y)
        qd_new = qd_u.copy()
        for i in range(nc):
            qd_new[i] += y[i]
        for j in range(2 * no):
            acc = 0.0
            for p in range(mc):
                acc += G[p, nc + j] * lam[p]
            qd_new[nc + j] += acc / mo[j]
    q_new = q + dt * qd_new
    return q_new, qd_new, mc, pivots, status, residual, dmin
