"""O(n) products and solves with the chain's damped mass matrix ``M~ = M + dt D``.

The chain's kinetic energy and drag are sums over the rods of quadratic forms in each rod's own
velocity ``v_i = (w_i', theta_i')`` (left-end velocity and spin), ``v_i = J_i q'``, plus the two
robots' point masses at ``w_0`` and ``w_n``:

``M~ = sum_i J_i^T W_i J_i + m_L J_0^T J_0 + m_R J_n^T J_n`` with the 3 x 3 blocks

* mass (rod about its left end): ``m_i [[I, L/2 u'], [L/2 u'^T, L^2/3]]``,
* drag (``chain.drag``'s integrand per rod): ``dt [[L P_i, c_S L^2/2 u'], [c_S L^2/2 u'^T, c_S L^3/3]]``.

Since ``w_{i+1} = w_i + L_i u'_i theta_i'`` the system ``M~ x = r`` is a serial chain, solved like
an articulated-body recursion: a backward sweep eliminates ``theta_i'`` rod by rod (each tail
is a quadratic ``1/2 w^T A_i w - b_i^T w`` in the velocity of its first joint), a 2 x 2 solve
gives ``w_0'``, and a forward sweep recovers the angles' rates. This is exactly the dense
solve (``tests/test_dynamics_chain.py`` compares them) at O(n) instead of O(n^3): the step's
main cost for a 40-segment cable.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, fastmath=True)
def rod_blocks(cs, sn, L, m, c_v, c_s, dt, W):
    """Fill ``W`` (n, 3, 3) with every rod's damped block ``W_i + dt W_D,i`` (see module doc);
    ``cs``, ``sn``: cosines and sines of the angles."""
    n = L.shape[0]
    for i in range(n):
        c, s = cs[i], sn[i]
        ux, uy = -s, c  # u'
        Li = L[i]
        # Mass about the left end.
        a = m[i]
        W[i, 0, 0] = a
        W[i, 0, 1] = 0.0
        W[i, 1, 1] = a
        W[i, 0, 2] = a * Li / 2.0 * ux
        W[i, 1, 2] = a * Li / 2.0 * uy
        W[i, 2, 2] = a * Li * Li / 3.0
        if dt > 0.0:
            # P = c_V u u^T + c_S u' u'^T, u = (c, s).
            W[i, 0, 0] += dt * Li * (c_v * c * c + c_s * s * s)
            W[i, 0, 1] += dt * Li * (c_v - c_s) * c * s
            W[i, 1, 1] += dt * Li * (c_v * s * s + c_s * c * c)
            W[i, 0, 2] += dt * c_s * Li * Li / 2.0 * ux
            W[i, 1, 2] += dt * c_s * Li * Li / 2.0 * uy
            W[i, 2, 2] += dt * c_s * Li * Li * Li / 3.0
        W[i, 1, 0] = W[i, 0, 1]
        W[i, 2, 0] = W[i, 0, 2]
        W[i, 2, 1] = W[i, 1, 2]


@njit(cache=True, fastmath=True)
def factor(cs, sn, L, W, m_left, m_right, F):
    """Backward sweep of the solve (independent of the right-hand side).

    Fills ``F`` (n + 1, 6): per rod i ``[H_wtheta (2), H_thetatheta, l (2), 0]`` and in row n
    the base matrix ``A_0 + m_L I`` as ``[a, b, c, 0, 0, 0]`` (symmetric 2 x 2).
    """
    n = L.shape[0]
    a00, a01, a11 = m_right, 0.0, m_right  # A_{i+1}, starting with the right robot
    for i in range(n - 1, -1, -1):
        lx = -L[i] * sn[i]
        ly = L[i] * cs[i]
        Al_x = a00 * lx + a01 * ly
        Al_y = a01 * lx + a11 * ly
        hx = W[i, 0, 2] + Al_x
        hy = W[i, 1, 2] + Al_y
        htt = W[i, 2, 2] + lx * Al_x + ly * Al_y
        F[i, 0] = hx
        F[i, 1] = hy
        F[i, 2] = htt
        F[i, 3] = lx
        F[i, 4] = ly
        a00 = W[i, 0, 0] + a00 - hx * hx / htt
        a01 = W[i, 0, 1] + a01 - hx * hy / htt
        a11 = W[i, 1, 1] + a11 - hy * hy / htt
    F[n, 0] = a00 + m_left
    F[n, 1] = a01
    F[n, 2] = a11 + m_left


@njit(cache=True, fastmath=True)
def solve(F, r, x):
    """``x <- M~^-1 r`` (r, x of length n + 2) with the sweep ``F`` from ``factor``."""
    n = F.shape[0] - 1
    g = np.empty(n)
    bx, by = 0.0, 0.0
    for i in range(n - 1, -1, -1):
        gt = r[2 + i] + F[i, 3] * bx + F[i, 4] * by
        g[i] = gt
        bx -= F[i, 0] * gt / F[i, 2]
        by -= F[i, 1] * gt / F[i, 2]
    bx += r[0]
    by += r[1]
    a, b, c = F[n, 0], F[n, 1], F[n, 2]
    det = a * c - b * b
    wx = (c * bx - b * by) / det
    wy = (a * by - b * bx) / det
    x[0] = wx
    x[1] = wy
    for i in range(n):
        t = (g[i] - F[i, 0] * wx - F[i, 1] * wy) / F[i, 2]
        x[2 + i] = t
        wx += F[i, 3] * t
        wy += F[i, 4] * t


@njit(cache=True, fastmath=True)
def multiply(cs, sn, L, W, m_left, m_right, v, out):
    """``out <- M v`` for the blocks ``W`` (built with dt = 0 this is the mass matrix), O(n)."""
    n = L.shape[0]
    wx, wy = v[0], v[1]
    # Rod momenta pi_i = W_i (w_i', theta_i'); generalised force = J^T pi by suffix sums.
    px = np.empty(n)
    py = np.empty(n)
    pt = np.empty(n)
    lx = np.empty(n)
    ly = np.empty(n)
    for i in range(n):
        t = v[2 + i]
        px[i] = W[i, 0, 0] * wx + W[i, 0, 1] * wy + W[i, 0, 2] * t
        py[i] = W[i, 1, 0] * wx + W[i, 1, 1] * wy + W[i, 1, 2] * t
        pt[i] = W[i, 2, 0] * wx + W[i, 2, 1] * wy + W[i, 2, 2] * t
        lx[i] = -L[i] * sn[i]
        ly[i] = L[i] * cs[i]
        wx += lx[i] * t
        wy += ly[i] * t
    sx, sy = m_right * wx, m_right * wy  # momentum of everything beyond joint i+1
    for i in range(n - 1, -1, -1):
        out[2 + i] = pt[i] + lx[i] * sx + ly[i] * sy
        sx += px[i]
        sy += py[i]
    out[0] = sx + m_left * v[0]
    out[1] = sy + m_left * v[1]
