"""Contacts: distance gradients, no interpenetration, complementarity, and the 1-D impulse balance
of a disk pushed by a taut straight segment."""

from __future__ import annotations

import numpy as np
import pytest

from topocli.dynamics.contacts import (
    KIND_DISKS,
    KIND_JOINT,
    KIND_SEGMENT,
    KIND_WALL_DISK,
    KIND_WALL_JOINT,
    contact_capacity,
    contacts,
)
from topocli.dynamics.control import Gains
from topocli.dynamics.model import Scene, chain_from_polyline, pack_state
from topocli.dynamics.simulator import Simulator
from topocli.dynamics.step import step


def _contacts(q, L, radii, r_end, bounds, delta):
    n, no = len(L), len(radii)
    cap = contact_capacity(n, no)
    f, G, kind = np.empty(cap), np.empty((cap, n + 2 + 2 * no)), np.empty(cap, dtype=np.int64)
    mc, dmin = contacts(q, np.cos(q[2:2 + n]), np.sin(q[2:2 + n]), L, radii, r_end, bounds, delta, f, G, kind)
    return f[:mc].copy(), G[:mc].copy(), kind[:mc].copy(), dmin


def test_contact_gradients_match_finite_differences():
    # A bent chain near three disks and the walls: every kind of row appears.
    chain_q, L = chain_from_polyline(np.array([[1.0, 1.0], [3.0, 2.2], [4.2, 4.0], [6.0, 4.3]]), 7)
    centres = np.array([[3.2, 1.1], [4.6, 3.3], [5.6, 3.3]])
    q = pack_state(chain_q, centres)
    radii = np.array([0.6, 0.35, 0.55])
    bounds = np.array([0.5, 0.4, 6.8, 6.0])
    f, G, kind, _ = _contacts(q, L, radii, 0.3, bounds, 5.0)
    assert {KIND_SEGMENT, KIND_JOINT, KIND_DISKS, KIND_WALL_DISK, KIND_WALL_JOINT} <= set(kind.tolist())
    eps = 1e-7
    for a in range(len(q)):
        dq = np.zeros_like(q)
        dq[a] = eps
        fp, _, kp, _ = _contacts(q + dq, L, radii, 0.3, bounds, 5.0)
        fm, _, km, _ = _contacts(q - dq, L, radii, 0.3, bounds, 5.0)
        assert np.array_equal(kp, kind) and np.array_equal(km, kind)
        assert np.allclose((fp - fm) / (2 * eps), G[:, a], atol=1e-5), a


def _scene(n_obj_pos, radii, n=20, rho=0.2):
    chain_q, L = chain_from_polyline(np.array([[4.0, 2.0], [10.0, 2.0]]), n)
    sc = Scene(L=L, m=rho * L, m_left=5.0, m_right=5.0, r_end=0.3, radii=np.asarray(radii, float),
               m_obj=np.full(len(radii), 3.0), c_v=0.2, c_s=2.0, mu=1.07e-3,
               bounds=np.array([0.0, 0.0, 14.0, 12.0]), delta=0.05)
    return sc, pack_state(chain_q, np.asarray(n_obj_pos, float))


def test_no_interpenetration_and_complementarity_when_sweeping_disks_into_a_wall():
    # The cable sweeps five disks up into each other and the top wall and keeps pushing.
    centres = [[5.0, 5.0], [6.3, 5.4], [7.6, 5.0], [8.9, 5.4], [7.0, 7.0]]
    sc, q0 = _scene(centres, [0.6] * 5)
    g = Gains.critically_damped(5.0, 2.0, 40.0, 1.0, 1.0)
    paths = (np.array([[4.0, 2.0], [4.0, 11.5]]), np.array([[10.0, 2.0], [10.0, 11.5]]))
    sim = Simulator(sc, q0, np.zeros_like(q0), 1e-3, paths, (g, g), (0.0, 1.0))
    out = sim.run(14.0)
    st = out.stats
    assert st["lcp_steps"] > 2000 and st["max_contacts"] >= 8  # contacts did happen, many at once
    assert st["lemke_failures"] == 0
    assert st["max_residual"] < 1e-8
    assert st["min_distance"] > -5e-3  # penetration at most 5 mm (linearisation error)
    top = sc.objects(out.q)[:, 1].max()
    assert top > 10.0  # the disks were pushed to the top wall (12 - 0.6)


@pytest.mark.parametrize("push", [0.0, 6.0])
def test_disk_pushed_by_taut_straight_segment_follows_impulse_balance(push):
    # One horizontal segment (n = 1) moving up at v0 hits a disk centred over its midpoint: a
    # plastic impact (the LCP is velocity-level, no restitution), so afterwards both move with
    # v1 = m v0 / (m + M); with a constant push F on the two ends, v(t) = v1 + F t / (m + M).
    L = np.array([2.0])
    m = np.array([0.5])
    mL = mR = 0.25
    Md = 2.0
    R = 0.4
    m_tot = m.sum() + mL + mR
    q = np.array([0.0, 0.0, 0.0, 1.0, 0.5])
    v0 = 1.0
    qd = np.array([0.0, v0, 0.0, 0.0, 0.0])
    dt = 1e-3
    bounds = np.array([-1e9, -1e9, 1e9, 1e9])
    hit = None
    vs = []
    for k in range(1500):
        q, qd, mc, piv, status, res, dmin = step(q, qd, dt, L, m, mL, mR, 0.0, 0.0, np.array([Md]), np.array([0.0]),
                                                 np.array([R]), 0.0, bounds, 0.05,
                                                 np.array([0.0, push / 2]), np.array([0.0, push / 2]))
        assert status == 0 and res < 1e-9
        if hit is None and qd[4] > 0:
            hit = k
        if hit is not None:
            vs.append((k - hit, qd[4], qd[1]))
    assert hit is not None
    # Momentum after the impact step: m v0 plus the push's impulse over steps 0..hit.
    v1 = (m_tot * v0 + push * (hit + 1) * dt) / (m_tot + Md)
    for j, vd, vc in vs[5:]:
        expect = v1 + push * j * dt / (m_tot + Md)
        assert vd == pytest.approx(expect, rel=1e-6, abs=1e-9)
        assert vc == pytest.approx(expect, rel=1e-6, abs=1e-9)  # the segment moves with it
    assert abs(q[2]) < 1e-9 and abs(q[3] - 1.0) < 1e-9  # no rotation, no sideways motion
