"""Bernstein basis, cost matrices and the corridor QP's constraints."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from topocli.trajectory.bernstein import basis, cost_matrix, end_derivative_rows, evaluate, to_monomial
from topocli.trajectory.qp import Boundary, CorridorQP, Region, solve_corridor_qp, trajectory_cost


@pytest.mark.parametrize("p,r,T", [(8, 2, 1.7), (5, 3, 0.4), (9, 2, 10.0), (4, 1, 2.0)])
def test_cost_matrix_matches_numeric_integration(p: int, r: int, T: float) -> None:
    rng = np.random.default_rng(p * 10 + r)
    P = rng.normal(size=p + 1)
    Q = cost_matrix(p, r, T)
    numeric, _ = quad(lambda t: float(evaluate(P[:, None], T, np.array([t / T]), r)[0, 0]) ** 2, 0.0, T,
                      limit=200, epsabs=1e-12, epsrel=1e-12)
    assert P @ Q @ P == pytest.approx(numeric, rel=1e-8)


def test_partition_of_unity_and_monomial_form() -> None:
    s = np.linspace(0, 1, 11)
    assert np.allclose(basis(7, s).sum(axis=1), 1.0)
    P = np.random.default_rng(0).normal(size=(6, 2))
    a = to_monomial(P)
    direct = evaluate(P, 1.0, s)
    powers = s[:, None] ** np.arange(6)[None, :]
    assert np.allclose(powers @ a, direct)


@settings(max_examples=30, deadline=None)
@given(st.integers(2, 9), st.integers(0, 3), st.floats(0.1, 5.0))
def test_end_derivative_rows_match_evaluation(p: int, m: int, T: float) -> None:
    m = min(m, p)
    P = np.random.default_rng(p + m).normal(size=(p + 1, 1))
    a0, a1 = end_derivative_rows(p, m, T)
    assert a0 @ P[:, 0] == pytest.approx(evaluate(P, T, np.array([0.0]), m)[0, 0], rel=1e-9, abs=1e-9)
    assert a1 @ P[:, 0] == pytest.approx(evaluate(P, T, np.array([1.0]), m)[0, 0], rel=1e-9, abs=1e-9)


def _l_corridor() -> tuple[list[Region], Boundary, np.ndarray]:
    """An L-shaped corridor: right along the bottom, then up the right side."""
    box = Region(A=np.array([[1.0, 0], [-1, 0], [0, 1], [0, -1]]), b=np.array([10.0, 0, 10, 0]))
    low = Region(A=np.vstack([box.A, [[0, 1]]]), b=np.concatenate([box.b, [2.0]]))
    right = Region(A=np.vstack([box.A, [[-1, 0]]]), b=np.concatenate([box.b, [-8.0]]))
    bc = Boundary(start=np.array([1.0, 1.0]), goal=np.array([9.0, 9.0]), start_vel=np.array([0.5, 0.0]),
                  goal_vel=np.zeros(2))
    return [low, low, right, right], bc, np.array([3.0, 2.0, 2.0, 3.0])


def test_qp_meets_continuity_boundary_and_regions() -> None:
    regions, bc, T = _l_corridor()
    sol = solve_corridor_qp(regions, T, bc, degree=7, r=2, continuity=2)
    assert sol.status == "optimal"
    C = sol.control
    for j in range(3):
        for m in range(3):
            a = evaluate(C[j], T[j], np.array([1.0]), m)[0]
            b = evaluate(C[j + 1], T[j + 1], np.array([0.0]), m)[0]
            assert np.allclose(a, b, atol=1e-6)
    assert np.allclose(C[0, 0], bc.start, atol=1e-7) and np.allclose(C[-1, -1], bc.goal, atol=1e-7)
    assert np.allclose(evaluate(C[0], T[0], np.array([0.0]), 1)[0], bc.start_vel, atol=1e-6)
    assert np.allclose(evaluate(C[-1], T[-1], np.array([1.0]), 1)[0], 0.0, atol=1e-6)
    for j, reg in enumerate(regions):
        assert reg.contains(C[j], tol=1e-6).all()
        # Convex hull property: dense samples stay in the region too.
        assert reg.contains(evaluate(C[j], T[j], np.linspace(0, 1, 200)), tol=1e-6).all()
    assert sol.cost == pytest.approx(trajectory_cost(C, T, 2), rel=1e-9)


def test_duration_gradient_matches_finite_differences() -> None:
    regions, bc, T = _l_corridor()
    g = solve_corridor_qp(regions, T, bc, 7, 2, 2, gradient=True).gradient
    for j in range(4):
        h = 1e-5
        Tp, Tm = T.copy(), T.copy()
        Tp[j] += h
        Tm[j] -= h
        fd = (solve_corridor_qp(regions, Tp, bc, 7, 2, 2).cost - solve_corridor_qp(regions, Tm, bc, 7, 2, 2).cost) / (2 * h)
        assert g[j] == pytest.approx(fd, rel=1e-4)


def test_warm_kkt_solves_equal_fresh_clarabel_solves() -> None:
    # The active-set KKT path (every solve after the first) must give the optimum Clarabel gives
    # from scratch, multipliers (so dJ*/dT) included, and must actually be taken.
    regions, bc, T0 = _l_corridor()
    qp = CorridorQP(regions, bc, 7, 2, 2)
    qp.solve(T0, gradient=True)
    rng = np.random.default_rng(3)
    for _ in range(4):
        T = T0 * np.exp(rng.uniform(-0.15, 0.15, size=4))
        T *= T0.sum() / T.sum()
        warm = qp.solve(T, gradient=True)
        fresh = CorridorQP(regions, bc, 7, 2, 2).solve(T, gradient=True)
        assert warm.cost == pytest.approx(fresh.cost, rel=1e-7)
        assert np.allclose(warm.gradient, fresh.gradient, rtol=1e-4, atol=1e-6)
        for j, reg in enumerate(regions):
            assert reg.contains(warm.control[j], tol=1e-8).all()
    assert qp.kkt_solves >= 3
    # A corridor seeded from a point's tight rows solves by KKT at once.
    seeded = CorridorQP(regions, bc, 7, 2, 2)
    seeded.seed_active(warm.control)
    again = seeded.solve(warm.durations)
    assert seeded.kkt_solves == 1 and again.cost == pytest.approx(warm.cost, rel=1e-7)


def test_duration_hessian_matches_finite_differences_of_the_gradient() -> None:
    # d2J*/dT2 from the KKT sensitivity (one more solve with the same KKT matrix) against central
    # differences of the envelope-theorem gradient, for acceleration and jerk costs.
    regions, bc, T = _l_corridor()
    for deg, r, cont in ((7, 2, 2), (8, 2, 1), (9, 3, 3)):
        qp = CorridorQP(regions, bc, deg, r, cont)
        H = qp.solve(T, gradient=True, hessian=True).hessian
        assert H is not None and np.allclose(H, H.T)
        h = 1e-5
        fd = np.column_stack([(qp.solve(T + h * e, gradient=True).gradient
                               - qp.solve(T - h * e, gradient=True).gradient) / (2 * h) for e in np.eye(4)])
        assert np.abs(H - fd).max() <= 1e-4 * np.abs(fd).max()


def test_newton_time_allocation_converges_in_few_evaluations() -> None:
    # Newton with the exact Hessian reaches (at least) the L-BFGS optimum of the same corridor
    # with a fraction of its QP evaluations, and keeps sum T = t_f and T >= t_min.
    from topocli.trajectory.timing import project_durations, refine_durations, refine_durations_lbfgs

    regions, bc, T = _l_corridor()
    newton = refine_durations(CorridorQP(regions, bc, 7, 2, 2).solve, T, 10.0, 40)
    lbfgs = refine_durations_lbfgs(CorridorQP(regions, bc, 7, 2, 2).solve, T, 10.0, 40)
    assert newton.converged and newton.qp_solves <= 10
    assert newton.best.cost <= lbfgs.best.cost * (1 + 1e-7)
    assert newton.qp_solves < lbfgs.qp_solves
    assert newton.best.durations.sum() == pytest.approx(10.0)
    P = project_durations(np.array([5.0, -1.0, 4.0, 3.0]), 10.0, 0.1)
    assert P.sum() == pytest.approx(10.0) and P.min() >= 0.1 - 1e-12
    assert np.allclose(project_durations(np.array([2.0, 3.0, 5.0]), 10.0, 0.1), [2.0, 3.0, 5.0])
