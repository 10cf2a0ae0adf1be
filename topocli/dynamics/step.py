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


@njit(cache=True)
def _cholesky_solve(C: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Solve ``C C^T X = B`` for a lower-triangular C and B of shape (k, r)."""
    k = C.shape[0]
    x = b.copy()
    r = x.shape[1]
    for c in range(r):
        for i in range(k):
            s = x[i, c]
            for j in range(i):
                s -= C[i, j] * x[j, c]
            x[i, c] = s / C[i, i]
        for i in range(k - 1, -1, -1):
            s = x[i, c]
            for j in range(i + 1, k):
                s -= C[j, i] * x[j, c]
            x[i, c] = s / C[i, i]
    return x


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
    rhs = M @ qd[:nc] + dt * (V + Q)
    Mt = M + dt * D
    C = np.linalg.cholesky(Mt)
    qd_u = np.empty(N)
    qd_u[:nc] = _cholesky_solve(C, rhs.reshape((nc, 1)))[:, 0]
    mo = np.empty(2 * no)
    mo[:no] = m_obj + dt * c_obj
    mo[no:] = m_obj + dt * c_obj
    for j in range(2 * no):
        qd_u[nc + j] = (m_obj[j % no] * qd[nc + j]) / mo[j]
    mc, dmin = contacts(q, L, radii, r_end, bounds, delta, f, G, kind)
    qd_new = qd_u
    pivots = 0
    status = 0
    residual = 0.0
    if mc > 0:
        Gm = G[:mc].copy()
        # Y = M~^-1 G^T (N x mc).
        Y = np.empty((N, mc))
        Y[:nc, :] = _cholesky_solve(C, np.ascontiguousarray(Gm[:, :nc].T))
        for j in range(2 * no):
            for p in range(mc):
                Y[nc + j, p] = Gm[p, nc + j] / mo[j]
        A = dt * (Gm @ Y)
        # Symmetrise away rounding (A is symmetric PSD in exact arithmetic).
        A = 0.5 * (A + A.T)
        b = f[:mc] + dt * (Gm @ qd_u)
        lam, pivots, status = lemke(A, b, 0, 1e-12)
        wv = b + A @ lam
        for p in range(mc):
            residual = max(residual, -lam[p], -wv[p], abs(lam[p] * wv[p]))
        qd_new = qd_u + Y @ lam
    q_new = q + dt * qd_new
    return q_new, qd_new, mc, pivots, status, residual, dmin
