"""One time step of the cable-object system with contacts (eq. 6.5.13, 6.5.21-6.5.26).

``(M + dt D) q'_u = M q' + dt (V + Q)`` gives the unconstrained velocity (drag D linearly
implicit, see ``drag``); the distances below ``delta`` linearised (6.5.21) give the LCP
``b + A lambda >= 0, lambda >= 0, lambda . (b + A lambda) = 0`` with
``A = dt G M~^-1 G^T`` and ``b = f + dt G q'_u`` (6.5.23-6.5.24), solved by Lemke's method;
then ``q'^{k+1} = q'_u + M~^-1 G^T lambda`` (6.5.25) and ``q^{k+1} = q^k + dt q'^{k+1}``
(6.5.26). ``M~ = M + dt D`` is block diagonal (chain block, disks diagonal); the chain block is
never formed: ``chain_solve`` multiplies and solves with it in O(n) per right-hand side.

The robots act as forces ``f_L`` on ``w_0`` and ``f_R`` on ``w_n`` (generalised forces
``J_{w_0}^T f_L + J_{w_n}^T f_R``, the exact form of 6.5.3-6.5.5).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from topocli.dynamics.chain import chain_velocity_terms, point_jacobian_row
from topocli.dynamics.chain_solve import factor, multiply, rod_blocks, solve
from topocli.dynamics.contacts import contact_capacity, contacts
from topocli.dynamics.lcp import lemke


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
    cs = np.cos(q[2:n + 2])
    sn = np.sin(q[2:n + 2])
    return step_into(q, qd, cs, sn, dt, L, m, m_left, m_right, c_v, c_s, m_obj, c_obj, radii, r_end, bounds,
                     delta, f_left, f_right, f, G, kind)


@njit(cache=True)
def step_into(q, qd, cs, sn, dt, L, m, m_left, m_right, c_v, c_s, m_obj, c_obj, radii, r_end, bounds, delta,
              f_left, f_right, f, G, kind):
    """Advance the state by one step.

    Parameters
    ----------
    q, qd
        Generalised coordinates and velocities (thesis order, see ``chain``).
    cs, sn
        Cosines and sines of the angles ``q[2:n+2]`` (the caller has them from its event checks).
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
    dtheta = qd[2:nc].copy()
    V = np.empty(nc)
    chain_velocity_terms(cs, sn, dtheta, L, m, m_right, V)
    W0 = np.empty((n, 3, 3))
    Wt = np.empty((n, 3, 3))
    rod_blocks(cs, sn, L, m, c_v, c_s, 0.0, W0)
    rod_blocks(cs, sn, L, m, c_v, c_s, dt, Wt)
    F = np.empty((n + 1, 6))
    factor(cs, sn, L, Wt, m_left, m_right, F)
    rhs = np.zeros(nc)
    multiply(cs, sn, L, W0, m_left, m_right, qd, rhs)  # M q'
    rhs += dt * V
    rhs[0] += dt * f_left[0]
    rhs[1] += dt * f_left[1]
    point_jacobian_row(cs, sn, L, n, dt * f_right[0], dt * f_right[1], rhs)
    qd_u = np.empty(N)
    x = np.empty(nc)
    solve(F, rhs, x)
    qd_u[:nc] = x
    mo = np.empty(2 * no)
    for j in range(2 * no):
        mo[j] = m_obj[j % no] + dt * c_obj[j % no]
        qd_u[nc + j] = (m_obj[j % no] * qd[nc + j]) / mo[j]
    mc, dmin = contacts(q, cs, sn, L, radii, r_end, bounds, delta, f, G, kind)
    qd_new = qd_u
    pivots = 0
    status = 0
    residual = 0.0
    if mc > 0:
        # Y row p = M~^-1 grad f_p (chain part by the O(n) solve, disks diagonal).
        Y = np.empty((mc, N))
        for p in range(mc):
            solve(F, G[p, :nc], x)
            Y[p, :nc] = x
            for j in range(2 * no):
                Y[p, nc + j] = G[p, nc + j] / mo[j]
        A = np.empty((mc, mc))
        b = np.empty(mc)
        for p in range(mc):
            acc = 0.0
            for i in range(N):
                acc += G[p, i] * qd_u[i]
            b[p] = f[p] + dt * acc
            for r in range(p + 1):
                acc = 0.0
                for i in range(N):
                    acc += 0.5 * (G[p, i] * Y[r, i] + G[r, i] * Y[p, i])  # symmetric in exact arithmetic
                A[p, r] = dt * acc
                A[r, p] = dt * acc
        lam, pivots, status = lemke(A, b, 0, 1e-12)
        for p in range(mc):
            acc = b[p]
            for r in range(mc):
                acc += A[p, r] * lam[r]
            residual = max(residual, -lam[p], -acc, abs(lam[p] * acc))
        # q'^{k+1} = q'_u + M~^-1 G^T lambda (6.5.25).
        qd_new = qd_u.copy()
        for p in range(mc):
            if lam[p] != 0.0:
                for i in range(N):
                    qd_new[i] += Y[p, i] * lam[p]
    q_new = q + dt * qd_new
    return q_new, qd_new, mc, pivots, status, residual, dmin
