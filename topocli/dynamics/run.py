"""The compiled inner loop: PD control, one time step, and the event detectors, repeated until
an event or a step budget (so Python runs once per recorded frame or event, not per step)."""

from __future__ import annotations

import numpy as np
from numba import njit

from topocli.dynamics.contacts import contact_capacity
from topocli.dynamics.control import pd_force
from topocli.dynamics.events import float_word, lateral_order, path_blocked
from topocli.dynamics.step import step_into

EV_BUDGET, EV_CROSSING, EV_ORDER, EV_PATH = 0, 1, 2, 3

# Indices into the stats vector.
ST_STEPS, ST_MAX_M, ST_SUM_M, ST_SUM_PIVOTS, ST_MAX_PIVOTS, ST_MAX_RESIDUAL, ST_MIN_DIST, ST_LEMKE_FAIL, \
    ST_LCP_STEPS = range(9)
N_STATS = 9


def new_stats() -> np.ndarray:
    """A fresh stats vector (min distance starts at +inf)."""
    s = np.zeros(N_STATS)
    s[ST_MIN_DIST] = np.inf
    return s


@njit(cache=True)
def _geometry(q, L, cs, sn, w):
    """Angles' cosines and sines and the joints of q, in place."""
    n = L.shape[0]
    w[0, 0], w[0, 1] = q[0], q[1]
    for i in range(n):
        cs[i] = np.cos(q[2 + i])
        sn[i] = np.sin(q[2 + i])
        w[i + 1, 0] = w[i, 0] + L[i] * cs[i]
        w[i + 1, 1] = w[i, 1] + L[i] * sn[i]


@njit(cache=True)
def _right_end_velocity(qd, L, cs, sn):
    vx, vy = qd[0], qd[1]
    for k in range(L.shape[0]):
        vx -= L[k] * sn[k] * qd[2 + k]
        vy += L[k] * cs[k] * qd[2 + k]
    return vx, vy


@njit(cache=True)
def run_chunk(q, qd, dt, L, m, m_left, m_right, c_v, c_s, m_obj, c_obj, radii, r_end, bounds, delta,
              path1, scum1, path2, scum2, s_ref, gains, ray_dx, ray_dy, word, word_len, order, check_paths,
              max_steps, stats, forces):
    """Run up to ``max_steps`` steps; stop right after a step that changes the cable's (float)
    word, the rays' lateral order, or blocks a planned path.

    ``s_ref`` (2,), ``word`` (capacity n N) with its length ``word_len`` (1,), ``order`` and
    ``stats`` are updated in place; ``gains`` is (2, 5):
    kp, kd, f_max, speed, max_lag per robot; ``forces`` (2, 2) receives the last robot forces.

    Returns
    -------
    q, qd, steps, event, blocked
        New state, steps taken, the event code (``EV_*``) and, for ``EV_PATH``, the robot (0/1)
        whose path is blocked (else -1).
    """
    n = L.shape[0]
    no = m_obj.shape[0]
    cap = contact_capacity(n, no)
    fbuf = np.empty(cap)
    G = np.empty((cap, n + 2 + 2 * no))
    kind = np.empty(cap, dtype=np.int64)
    fl = np.zeros(2)
    fr = np.zeros(2)
    w = np.empty((n + 1, 2))
    centres = np.empty((no, 2))
    newword = np.empty_like(word)
    cs = np.empty(n)
    sn = np.empty(n)
    _geometry(q, L, cs, sn, w)
    steps = 0
    event = EV_BUDGET
    blocked = -1
    while steps < max_steps:
        fx, fy, s0 = pd_force(path1, scum1, s_ref[0], q[0], q[1], qd[0], qd[1], gains[0, 0], gains[0, 1],
                              gains[0, 2], gains[0, 3], gains[0, 4], dt)
        fl[0], fl[1], s_ref[0] = fx, fy, s0
        vx2, vy2 = _right_end_velocity(qd, L, cs, sn)
        fx, fy, s1 = pd_force(path2, scum2, s_ref[1], w[n, 0], w[n, 1], vx2, vy2, gains[1, 0], gains[1, 1],
                              gains[1, 2], gains[1, 3], gains[1, 4], dt)
        fr[0], fr[1], s_ref[1] = fx, fy, s1
        q, qd, mc, piv, status, res, dmin = step_into(q, qd, cs, sn, dt, L, m, m_left, m_right, c_v, c_s, m_obj, c_obj,
                                                      radii, r_end, bounds, delta, fl, fr, fbuf, G, kind)
        steps += 1
        stats[ST_STEPS] += 1
        stats[ST_MAX_M] = max(stats[ST_MAX_M], mc)
        stats[ST_SUM_M] += mc
        if mc > 0:
            stats[ST_LCP_STEPS] += 1
        stats[ST_SUM_PIVOTS] += piv
        stats[ST_MAX_PIVOTS] = max(stats[ST_MAX_PIVOTS], piv)
        stats[ST_MAX_RESIDUAL] = max(stats[ST_MAX_RESIDUAL], res)
        stats[ST_MIN_DIST] = min(stats[ST_MIN_DIST], dmin)
        if status != 0:
            stats[ST_LEMKE_FAIL] += 1
        # Events, on the new state.
        _geometry(q, L, cs, sn, w)
        for j in range(no):
            centres[j, 0] = q[n + 2 + j]
            centres[j, 1] = q[n + 2 + no + j]
        nw = float_word(w, centres, ray_dx, ray_dy, newword)
        neworder = lateral_order(centres, ray_dx, ray_dy)
        changed_order = False
        for j in range(no):
            if neworder[j] != order[j]:
                changed_order = True
        changed_key = nw != word_len[0]
        if not changed_key:
            for i in range(nw):
                if newword[i] != word[i]:
                    changed_key = True
                    break
        if changed_key:
            word[:nw] = newword[:nw]
            word_len[0] = nw
        order[:] = neworder
        if changed_order:
            event = EV_ORDER
            break
        if changed_key:
            event = EV_CROSSING
            break
        if check_paths:
            b0 = path_blocked(path1, scum1, s_ref[0], centres, radii)
            b1 = path_blocked(path2, scum2, s_ref[1], centres, radii)
            if b0 >= 0 or b1 >= 0:
                event = EV_PATH
                blocked = 0 if b0 >= 0 else 1
                break
    forces[0, 0], forces[0, 1] = fl[0], fl[1]
    forces[1, 0], forces[1, 1] = fr[0], fr[1]
    return q, qd, steps, event, blocked
