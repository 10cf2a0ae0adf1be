"""Lemke's method against a QP solve of the same LCP and against brute-force enumeration of the
complementary bases, on random and degenerate cases."""

from __future__ import annotations

import numpy as np
import pytest

from topocli.dynamics.lcp import LEMKE_OK, LEMKE_RAY, lcp_enumerate, lcp_qp, lcp_residual, lemke


def _psd(rng, m, rank=None):
    B = rng.normal(size=(m, rank or m))
    return B @ B.T + (1e-3 * np.eye(m) if rank is None else 0.0)


@pytest.mark.parametrize("seed", range(12))
def test_lemke_equals_enumeration_and_qp_positive_definite(seed):
    rng = np.random.default_rng(seed)
    m = int(rng.integers(1, 8))
    A = _psd(rng, m)
    b = rng.normal(size=m)
    z, pivots, status = lemke(A, b)
    assert status == LEMKE_OK
    assert lcp_residual(A, b, z) < 1e-9
    sols = lcp_enumerate(A, b)
    assert len(sols) == 1  # positive definite: unique solution
    assert np.allclose(z, sols[0], atol=1e-8)
    assert np.allclose(z, lcp_qp(A, b), atol=1e-5)
    if np.any(b < 0):
        assert pivots >= 1


@pytest.mark.parametrize("seed", range(10))
def test_lemke_on_semidefinite_matches_qp_in_w(seed):
    # Rank-deficient A (more contacts than freedoms, as in a wedged cable): solutions need not be
    # unique, but w = b + A z is, and so is the QP's optimal value.
    rng = np.random.default_rng(100 + seed)
    m = int(rng.integers(3, 9))
    A = _psd(rng, m, rank=max(1, m // 2))
    # b = w* - A z* with z*, w* >= 0 complementary: feasible by construction, z* not unique.
    active = rng.random(m) < 0.5
    zs = np.where(active, rng.uniform(0.1, 1, m), 0.0)
    ws = np.where(active, 0.0, rng.uniform(0.1, 1, m))
    b = ws - A @ zs
    z, _, status = lemke(A, b)
    assert status == LEMKE_OK
    assert lcp_residual(A, b, z) < 1e-8
    zq = lcp_qp(A, b)
    obj = lambda v: 0.5 * v @ A @ v + b @ v  # noqa: E731
    assert obj(z) == pytest.approx(obj(zq), abs=1e-5)
    assert np.allclose(b + A @ z, ws, atol=1e-6)
    assert np.allclose(b + A @ zq, ws, atol=1e-4)
    sols = lcp_enumerate(A, b)
    assert sols and all(np.allclose(b + A @ s, ws, atol=1e-6) for s in sols)


def test_lemke_degenerate_and_duplicate_rows():
    # Two identical contact rows (the same constraint stacked twice) and a zero right-hand side.
    g = np.array([[1.0, 0.5], [1.0, 0.5], [0.0, 1.0]])
    A = g @ g.T
    for b in (np.array([-1.0, -1.0, 0.0]), np.array([0.0, 0.0, 0.0]), np.array([-1.0, -1.0, -2.0])):
        z, _, status = lemke(A, b)
        assert status == LEMKE_OK
        assert lcp_residual(A, b, z) < 1e-10
        sols = lcp_enumerate(A, b)
        assert any(np.allclose(b + A @ z, b + A @ s, atol=1e-9) for s in sols)


def test_lemke_reports_no_solution():
    # w = -1 + 0 z can never be non-negative.
    z, _, status = lemke(np.zeros((1, 1)), np.array([-1.0]))
    assert status == LEMKE_RAY
    assert lcp_enumerate(np.zeros((1, 1)), np.array([-1.0])) == []


def test_lemke_trivial_when_b_nonnegative():
    z, pivots, status = lemke(np.eye(3), np.array([0.0, 1.0, 2.0]))
    assert status == LEMKE_OK and pivots == 0 and not z.any()
