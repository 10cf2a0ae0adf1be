"""The cable as a serial chain of n rigid segments (thesis 6.5.2, eq. 6.5.1-6.5.2, 6.5.16).

Generalised coordinates (the thesis's order) ``q = [x_L, y_L, theta_1..theta_n, o_1x..o_Nx,
o_1y..o_Ny]``: the left end ``w_0``, the *absolute* angle of every segment to the +x axis, and
the disk centres. Joint ``w_i = w_0 + sum_{k<=i} L_k u(theta_k)`` with ``u = (cos, sin)``;
``u' = (-sin, cos)`` is its derivative. Segment i is a uniform rod (mass ``m_i``, centre of mass
``p_i = w_{i-1} + L_i/2 u_i``, inertia ``m_i L_i^2 / 12``). The two robots are the cable's ends:
point masses ``m_L`` at ``w_0`` and ``m_R`` at ``w_n`` (so the robot is the end, no coupling
spring).

Kinetic energy (6.5.2) ``K = 1/2 q'^T M(q) q'`` with the exact mass matrix: writing
``p_i' = w_0' + sum_k beta_ik L_k u'_k theta_k'`` (``beta_ik`` = 1 for k < i, 1/2 for k = i)
and the tail mass ``T_k = sum_{i>k} m_i + m_R``,

* ``M_ww = (sum m_i + m_L + m_R) I``,
* ``M_w,theta_k = L_k c_k u'_k`` with ``c_k = T_k + m_k / 2``,
* ``M_theta_j,theta_k = L_j L_k G_jk cos(theta_j - theta_k)`` with ``G_jk = T_k + m_k/2`` for
  j < k and ``G_kk = T_k + m_k/4 + m_k/12`` (the last term is the rod's own inertia).

Lagrange's equations ``M q'' = V + Q`` with ``V = dK/dq - M' q'`` then give the exact velocity
terms ``V_w = sum_k L_k c_k u_k theta_k'^2`` and ``V_theta_j = -sum_k L_j L_k G_jk
sin(theta_j - theta_k) theta_k'^2`` (``tests/test_dynamics_chain.py`` checks both against finite
differences of K computed from the kinematics alone). The objects' block is diagonal (``M_j I``,
no velocity terms).

Why numba: one time step needs M, V, the drag matrix, the contacts and an LCP for a 42-DOF chain;
at this size the per-call overhead of numpy dominates (several hundred microseconds a step),
while the compiled loops take a few tens (the benchmark target is 20x real time at dt = 1 ms).
M and the drag matrix are O(n^2), V is O(n) by prefix and suffix sums, cached on disk (``cache=True``).
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def joints(q: np.ndarray, L: np.ndarray) -> np.ndarray:
    """Joint positions ``w_0..w_n`` (eq. 6.5.16), an (n+1, 2) array."""
    n = L.shape[0]
    w = np.empty((n + 1, 2))
    w[0, 0] = q[0]
    w[0, 1] = q[1]
    for i in range(n):
        w[i + 1, 0] = w[i, 0] + L[i] * np.cos(q[2 + i])
        w[i + 1, 1] = w[i, 1] + L[i] * np.sin(q[2 + i])
    return w


@njit(cache=True)
def _tail(m: np.ndarray, m_right: float) -> np.ndarray:
    """``T_k = sum_{i>k} m_i + m_R`` for k = 0..n-1."""
    n = m.shape[0]
    T = np.empty(n)
    acc = m_right
    for k in range(n - 1, -1, -1):
        T[k] = acc
        acc += m[k]
    return T


@njit(cache=True, fastmath=True)
def chain_mass(theta: np.ndarray, L: np.ndarray, m: np.ndarray, m_left: float, m_right: float,
               out: np.ndarray) -> None:
    """Fill ``out`` ((n+2) x (n+2)) with the chain's mass matrix M(q) (see the module docstring).

    The dense form, for the energy and tests; the time step uses ``chain_solve`` (O(n)).
    """
    n = L.shape[0]
    T = _tail(m, m_right)
    total = m_left + m_right
    for k in range(n):
        total += m[k]
    out[:, :] = 0.0
    out[0, 0] = total
    out[1, 1] = total
    cs = np.cos(theta)
    sn = np.sin(theta)
    for k in range(n):
        ck = L[k] * (T[k] + 0.5 * m[k])
        out[0, 2 + k] = -ck * sn[k]
        out[1, 2 + k] = ck * cs[k]
        out[2 + k, 0] = out[0, 2 + k]
        out[2 + k, 1] = out[1, 2 + k]
        out[2 + k, 2 + k] = L[k] * L[k] * (T[k] + m[k] / 4.0 + m[k] / 12.0)
        a = ck * cs[k]
        b = ck * sn[k]
        for j in range(k):
            g = L[j] * (cs[j] * a + sn[j] * b)
            out[2 + j, 2 + k] = g
            out[2 + k, 2 + j] = g


@njit(cache=True, fastmath=True)
def chain_velocity_terms(cs: np.ndarray, sn: np.ndarray, dtheta: np.ndarray, L: np.ndarray, m: np.ndarray,
                         m_right: float, out: np.ndarray) -> None:
    """Fill ``out`` (n+2) with V(q, q') = dK/dq - M'(q) q' of the chain (exact); ``cs``, ``sn``
    are the cosines and sines of the angles (computed once per step by the caller)."""
    n = L.shape[0]
    T = _tail(m, m_right)
    vx = 0.0
    vy = 0.0
    for k in range(n):
        a = L[k] * (T[k] + 0.5 * m[k]) * dtheta[k] * dtheta[k]
        vx += a * cs[k]
        vy += a * sn[k]
    out[0] = vx
    out[1] = vy
    # V_theta_j = -L_j sum_{k != j} L_k g_{max(j,k)} sin(theta_j - theta_k) theta_k'^2 with
    # g_k = T_k + m_k / 2: a prefix sum for k < j (g_j factors out) and a suffix sum for k > j.
    pc = 0.0
    ps = 0.0
    for j in range(n):
        g = T[j] + 0.5 * m[j]
        out[2 + j] = -L[j] * g * (sn[j] * pc - cs[j] * ps)
        d2 = dtheta[j] * dtheta[j]
        pc += L[j] * cs[j] * d2
        ps += L[j] * sn[j] * d2
    sc = 0.0
    ss = 0.0
    for j in range(n - 1, -1, -1):
        out[2 + j] -= L[j] * (sn[j] * sc - cs[j] * ss)
        a = L[j] * (T[j] + 0.5 * m[j]) * dtheta[j] * dtheta[j]
        sc += a * cs[j]
        ss += a * sn[j]


@njit(cache=True)
def point_jacobian_row(cs: np.ndarray, sn: np.ndarray, L: np.ndarray, i: int, nx: float, ny: float,
                       out: np.ndarray) -> None:
    """Add ``n^T J_{w_i}`` (the normal ``(nx, ny)`` times the Jacobian of joint i) to ``out``.

    ``J_{w_i} = [I, L_1 u'_1, ..., L_i u'_i, 0, ...]``.
    """
    out[0] += nx
    out[1] += ny
    for k in range(i):
        out[2 + k] += L[k] * (-nx * sn[k] + ny * cs[k])


def kinetic_energy(q: np.ndarray, qd: np.ndarray, L: np.ndarray, m: np.ndarray, m_left: float,
                   m_right: float, m_obj: np.ndarray) -> float:
    """K of eq. 6.5.2 (plus the robots' point masses), 1/2 q'^T M q'."""
    n = len(L)
    M = np.zeros((n + 2, n + 2))
    chain_mass(np.ascontiguousarray(q[2:2 + n]), L, m, m_left, m_right, M)
    c = qd[:n + 2]
    no = len(m_obj)
    vo = qd[n + 2:n + 2 + no] ** 2 + qd[n + 2 + no:n + 2 + 2 * no] ** 2
    return float(0.5 * c @ M @ c + 0.5 * np.sum(m_obj * vo))


def linear_momentum(q: np.ndarray, qd: np.ndarray, L: np.ndarray, m: np.ndarray, m_left: float,
                    m_right: float) -> np.ndarray:
    """Total linear momentum of the chain and robots (the first two rows of M q')."""
    n = len(L)
    M = np.zeros((n + 2, n + 2))
    chain_mass(np.ascontiguousarray(q[2:2 + n]), L, m, m_left, m_right, M)
    return M[:2] @ qd[:n + 2]


def angular_momentum(q: np.ndarray, qd: np.ndarray, L: np.ndarray, m: np.ndarray, m_left: float,
                     m_right: float) -> float:
    """Angular momentum of the chain and robots about the origin (rods: centre of mass + spin)."""
    n = len(L)
    th, dth = q[2:2 + n], qd[2:2 + n]
    u = np.stack([np.cos(th), np.sin(th)], 1)
    up = np.stack([-np.sin(th), np.cos(th)], 1)
    w = joints(np.ascontiguousarray(q), L)
    wd = np.vstack([qd[:2], qd[:2] + np.cumsum(L[:, None] * up * dth[:, None], axis=0)])
    p = w[:-1] + 0.5 * L[:, None] * u
    pd = wd[:-1] + 0.5 * L[:, None] * up * dth[:, None]
    Lz = np.sum(m * (p[:, 0] * pd[:, 1] - p[:, 1] * pd[:, 0])) + np.sum(m * L ** 2 / 12.0 * dth)
    for mass, k in ((m_left, 0), (m_right, n)):
        Lz += mass * (w[k, 0] * wd[k, 1] - w[k, 1] * wd[k, 0])
    return float(Lz)
