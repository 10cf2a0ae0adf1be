"""Fluid drag on the cable's segments (eq. 6.5.8-6.5.11) and on the disks (Stokes, eq. 6.5.12).

On segment i (left end ``w_i``, direction ``u_i``, 0-based) the point at arc length s moves at
``r'(s) = J_{w_i} q' + s u'_i theta_i'``; the drag density is ``-(c_V v_par + c_S v_perp) =
-P_i r'(s)`` with ``P_i = c_V u_i u_i^T + c_S u'_i u'_i^T``. Its generalised force (the force
``F_i`` of 6.5.8 on ``w_i`` and the torque ``tau_i`` of 6.5.9 about the left end, mapped through
the kinematics) is ``Q = -D(q) q'`` with the symmetric positive semi-definite

``D = sum_i int_0^{L_i} J_i(s)^T P_i J_i(s) ds``,

assembled in O(n^2) from the suffix sums ``S_k = sum_{i>k} L_i P_i``:

* ``D_ww = S_{-1}``;  ``D_w,theta_k = L_k S_k u'_k + c_S L_k^2 / 2 u'_k``,
* ``D_theta_k,theta_l = L_k L_l u'_k^T S_l u'_l + c_S L_k L_l^2 / 2 cos(theta_k - theta_l)`` (k < l),
* ``D_theta_k,theta_k = L_k^2 u'_k^T S_k u'_k + c_S L_k^3 / 3``.

The time step treats drag linearly implicitly (``(M + dt D) q'^{k+1} = ...``), which is
unconditionally stable for the light segments and stiff drag of a real cable; the thesis's
explicit first-order step is recovered as dt -> 0.

The disks: ``c_j = 3 pi mu R_j`` (half a sphere in the water, eq. 6.5.12), ``mu`` the fluid's
viscosity (seawater at 20 C: 1.07e-3 kg/(m s)).
"""

from __future__ import annotations

import numpy as np
from numba import njit

SEAWATER_MU = 1.07e-3


@njit(cache=True, fastmath=True)
def chain_drag(theta: np.ndarray, L: np.ndarray, c_v: float, c_s: float, out: np.ndarray) -> None:
    """Fill ``out`` ((n+2) x (n+2)) with the drag matrix D(q) of the chain (see module docstring).

    The dense form, for tests and analysis; the time step never forms it (``chain_solve`` adds the
    same drag per rod and solves in O(n)).
    """
    n = L.shape[0]
    cs = np.cos(theta)
    sn = np.sin(theta)
    # Suffix sums S_k = sum_{i>k} L_i P_i (2x2 symmetric: a = xx, b = xy, c = yy); S[n] = 0.
    Sa = np.zeros(n + 1)
    Sb = np.zeros(n + 1)
    Sc = np.zeros(n + 1)
    for i in range(n - 1, -1, -1):
        Sa[i] = Sa[i + 1] + L[i] * (c_v * cs[i] * cs[i] + c_s * sn[i] * sn[i])
        Sb[i] = Sb[i + 1] + L[i] * (c_v - c_s) * cs[i] * sn[i]
        Sc[i] = Sc[i + 1] + L[i] * (c_v * sn[i] * sn[i] + c_s * cs[i] * cs[i])
    # S_{k} in the docstring (segments after k) is index k + 1 here; S_{-1} is index 0.
    # t_l = S_l u'_l + c_S L_l / 2 u'_l, so that D_kl = L_k L_l u'_k . t_l for k < l.
    tx = np.empty(n)
    ty = np.empty(n)
    for l in range(n):
        vx = -sn[l]
        vy = cs[l]
        tx[l] = Sa[l + 1] * vx + Sb[l + 1] * vy + 0.5 * c_s * L[l] * vx
        ty[l] = Sb[l + 1] * vx + Sc[l + 1] * vy + 0.5 * c_s * L[l] * vy
    out[:, :] = 0.0
    out[0, 0] = Sa[0]
    out[0, 1] = Sb[0]
    out[1, 0] = Sb[0]
    out[1, 1] = Sc[0]
    for k in range(n):
        ux = -sn[k]
        uy = cs[k]
        a, b, c = Sa[k + 1], Sb[k + 1], Sc[k + 1]
        sx = a * ux + b * uy  # S_k u'_k
        sy = b * ux + c * uy
        half = 0.5 * c_s * L[k] * L[k]
        out[0, 2 + k] = L[k] * sx + half * ux
        out[1, 2 + k] = L[k] * sy + half * uy
        out[2 + k, 0] = out[0, 2 + k]
        out[2 + k, 1] = out[1, 2 + k]
        out[2 + k, 2 + k] = L[k] * L[k] * (ux * sx + uy * sy) + c_s * L[k] ** 3 / 3.0
        for l in range(k + 1, n):
            v = L[k] * L[l] * (ux * tx[l] + uy * ty[l])
            out[2 + k, 2 + l] = v
            out[2 + l, 2 + k] = v


def stokes_coefficients(radii: np.ndarray, mu: float = SEAWATER_MU) -> np.ndarray:
    """``c_j = 3 pi mu R_j`` for every disk (eq. 6.5.12)."""
    return 3.0 * np.pi * mu * np.asarray(radii, dtype=float)


def segment_drag_quadrature(q: np.ndarray, qd: np.ndarray, L: np.ndarray, c_v: float, c_s: float,
                            samples: int = 200) -> np.ndarray:
    """Generalised drag force of the chain by direct quadrature of eq. 6.5.8-6.5.11.

    A reference for tests (slow): per segment, F_i and tau_i (about the left end) from the
    decomposed relative velocity along the segment, mapped to q by the kinematics.
    """
    n = len(L)
    th, dth = q[2:2 + n], qd[2:2 + n]
    out = np.zeros(n + 2)
    wdot = qd[:2].astype(float).copy()
    for i in range(n):
        u = np.array([np.cos(th[i]), np.sin(th[i])])
        up = np.array([-np.sin(th[i]), np.cos(th[i])])
        s = (np.arange(samples) + 0.5) / samples * L[i]
        rdot = wdot[None, :] + s[:, None] * up[None, :] * dth[i]
        vpar = (rdot @ u)[:, None] * u[None, :]
        vperp = (rdot @ up)[:, None] * up[None, :]
        f = -(c_v * vpar + c_s * vperp)
        ds = L[i] / samples
        F = f.sum(axis=0) * ds
        r = s[:, None] * u[None, :]
        tau = np.sum(r[:, 0] * f[:, 1] - r[:, 1] * f[:, 0]) * ds
        # F acts on w_i (Jacobian [I, L_k u'_k, k < i]); tau on theta_i.
        out[:2] += F
        for k in range(i):
            out[2 + k] += L[k] * (np.array([-np.sin(th[k]), np.cos(th[k])]) @ F)
        out[2 + i] += tau
        wdot = wdot + L[i] * up * dth[i]
    return out
