"""The chain's mass matrix, velocity terms and drag against independent computations from the
kinematics alone, and the integrator's conservation and dissipation (thesis 6.5.2)."""

from __future__ import annotations

import numpy as np
import pytest

from topocli.dynamics.chain import angular_momentum, chain_mass, chain_velocity_terms, kinetic_energy, linear_momentum
from topocli.dynamics.chain_solve import factor, multiply, rod_blocks, solve
from topocli.dynamics.drag import chain_drag, segment_drag_quadrature
from topocli.dynamics.step import step

RNG = np.random.default_rng(7)


def _points(q, L):
    """Centres of mass of the segments and the two ends, straight from the kinematics."""
    n = len(L)
    th = q[2:2 + n]
    u = np.stack([np.cos(th), np.sin(th)], 1)
    w = np.vstack([q[:2], q[:2] + np.cumsum(L[:, None] * u, axis=0)])
    return w[:-1] + 0.5 * L[:, None] * u, w[0], w[-1]


def _mass_numeric(q, L, m, mL, mR):
    """M = sum m_i J_i^T J_i + I_i e_i e_i^T + robots, Jacobians by central differences."""
    n = len(L)
    k = n + 2
    eps = 1e-6
    Jp = np.zeros((n, 2, k))
    J0 = np.zeros((2, k))
    Jn = np.zeros((2, k))
    for a in range(k):
        dq = np.zeros_like(q)
        dq[a] = eps
        p1, a1, b1 = _points(q + dq, L)
        p0, a0, b0 = _points(q - dq, L)
        Jp[:, :, a] = (p1 - p0) / (2 * eps)
        J0[:, a] = (a1 - a0) / (2 * eps)
        Jn[:, a] = (b1 - b0) / (2 * eps)
    M = np.einsum("i,ira,irb->ab", m, Jp, Jp) + mL * J0.T @ J0 + mR * Jn.T @ Jn
    M[2:, 2:] += np.diag(m * L ** 2 / 12.0)
    return M


def _random_chain(n):
    L = RNG.uniform(0.3, 1.2, n)
    m = RNG.uniform(0.05, 0.5, n)
    q = np.concatenate([RNG.normal(0, 3, 2), RNG.uniform(-np.pi, np.pi, n)])
    qd = RNG.normal(0, 1, n + 2)
    return q, qd, L, m


@pytest.mark.parametrize("n", [1, 2, 5, 12])
def test_mass_matrix_matches_kinematics(n):
    q, _, L, m = _random_chain(n)
    M = np.zeros((n + 2, n + 2))
    chain_mass(q[2:].copy(), L, m, 1.7, 0.9, M)
    assert np.allclose(M, _mass_numeric(q, L, m, 1.7, 0.9), atol=1e-7)
    assert np.all(np.linalg.eigvalsh(M) > 0)


@pytest.mark.parametrize("n", [1, 3, 8])
def test_velocity_terms_are_dK_dq_minus_Mdot_qdot(n):
    q, qd, L, m = _random_chain(n)
    mL, mR = 1.3, 0.7

    def K(qq, vv):
        return 0.5 * vv @ _mass_numeric(qq, L, m, mL, mR) @ vv

    eps = 1e-5
    dK = np.array([(K(q + eps * e, qd) - K(q - eps * e, qd)) / (2 * eps) for e in np.eye(n + 2)])
    Mdot_qd = (_mass_numeric(q + eps * qd, L, m, mL, mR) - _mass_numeric(q - eps * qd, L, m, mL, mR)) @ qd / (2 * eps)
    V = np.zeros(n + 2)
    chain_velocity_terms(np.cos(q[2:]), np.sin(q[2:]), qd[2:].copy(), L, m, mR, V)
    assert np.allclose(V, dK - Mdot_qd, rtol=1e-4, atol=1e-4 * (1 + np.abs(V).max()))
    assert np.abs(V).max() > 1e-3  # not trivially zero


@pytest.mark.parametrize("n", [1, 4, 9])
def test_drag_matrix_matches_quadrature_of_6_5_8(n):
    q, qd, L, _ = _random_chain(n)
    D = np.zeros((n + 2, n + 2))
    chain_drag(q[2:].copy(), L, 0.3, 2.1, D)
    assert np.allclose(D, D.T)
    assert np.linalg.eigvalsh(D).min() > -1e-10
    Q = segment_drag_quadrature(q, qd, L, 0.3, 2.1, samples=2000)
    assert np.allclose(-D @ qd, Q, rtol=1e-4, atol=1e-6)


@pytest.mark.parametrize("n", [1, 2, 6, 40])
def test_linear_time_solve_equals_dense_solve(n):
    q, qd, L, m = _random_chain(n)
    th = q[2:].copy()
    M = np.zeros((n + 2, n + 2))
    D = np.zeros((n + 2, n + 2))
    chain_mass(th, L, m, 1.1, 0.6, M)
    chain_drag(th, L, 0.4, 3.0, D)
    dt = 1e-2
    W0, Wt = np.empty((n, 3, 3)), np.empty((n, 3, 3))
    cs, sn = np.cos(th), np.sin(th)
    rod_blocks(cs, sn, L, m, 0.4, 3.0, 0.0, W0)
    rod_blocks(cs, sn, L, m, 0.4, 3.0, dt, Wt)
    out = np.empty(n + 2)
    multiply(cs, sn, L, W0, 1.1, 0.6, qd, out)
    assert np.allclose(out, M @ qd, rtol=1e-10, atol=1e-12)
    multiply(cs, sn, L, Wt, 1.1, 0.6, qd, out)
    assert np.allclose(out, (M + dt * D) @ qd, rtol=1e-10, atol=1e-12)
    F = np.empty((n + 1, 6))
    factor(cs, sn, L, Wt, 1.1, 0.6, F)
    r = RNG.normal(size=n + 2)
    x = np.empty(n + 2)
    solve(F, r, x)
    assert np.allclose(x, np.linalg.solve(M + dt * D, r), rtol=1e-8, atol=1e-10)


def _free_chain(n=6, no=0):
    L = np.full(n, 0.5)
    m = np.full(n, 0.1)
    rng = np.random.default_rng(3)
    q = np.concatenate([[0.0, 0.0], np.linspace(0, 1.5, n) + rng.normal(0, 0.2, n), np.zeros(2 * no)])
    qd = np.concatenate([[0.4, -0.2], rng.normal(0, 2.0, n), np.zeros(2 * no)])
    return q, qd, L, m


def _run(q, qd, L, m, dt, T, c_v=0.0, c_s=0.0, record=None):
    none = np.zeros(0)
    bounds = np.array([-1e9, -1e9, 1e9, 1e9])
    for _ in range(int(round(T / dt))):
        q, qd, *_ = step(q, qd, dt, L, m, 0.5, 0.5, c_v, c_s, none, none, none, 0.0, bounds, 0.05,
                         np.zeros(2), np.zeros(2))
        if record is not None:
            record.append(kinetic_energy(q, qd, L, m, 0.5, 0.5, none))
    return q, qd


def test_energy_and_momentum_conserved_to_first_order():
    q0, qd0, L, m = _free_chain()
    none = np.zeros(0)
    E0 = kinetic_energy(q0, qd0, L, m, 0.5, 0.5, none)
    P0 = linear_momentum(q0, qd0, L, m, 0.5, 0.5)
    A0 = angular_momentum(q0, qd0, L, m, 0.5, 0.5)
    errs = []
    for dt in (2e-3, 1e-3, 5e-4):
        q, qd = _run(q0, qd0, L, m, dt, 1.0)
        errs.append((abs(kinetic_energy(q, qd, L, m, 0.5, 0.5, none) - E0) / E0,
                     np.abs(linear_momentum(q, qd, L, m, 0.5, 0.5) - P0).max(),
                     abs(angular_momentum(q, qd, L, m, 0.5, 0.5) - A0)))
    errs = np.array(errs)
    assert errs[-1, 0] < 0.02 and errs[-1, 1] < 0.01 and errs[-1, 2] < 0.01
    # First order: halving dt halves each error (ratio near 2).
    for col in range(3):
        r1, r2 = errs[0, col] / errs[1, col], errs[1, col] / errs[2, col]
        assert 1.6 < r1 < 2.5 and 1.6 < r2 < 2.5, (col, errs[:, col])


def test_energy_decreases_monotonically_with_drag():
    q0, qd0, L, m = _free_chain()
    energies = []
    _run(q0, qd0, L, m, 1e-3, 2.0, c_v=0.05, c_s=0.5, record=energies)
    e = np.array(energies)
    assert np.all(np.diff(e) <= 1e-12 * e[0])
    assert e[-1] < 0.5 * e[0]  # it did dissipate
