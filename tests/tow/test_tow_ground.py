"""Ground towing (thesis section 5.1): the step program, Theorems 5.1.1 and 5.1.2, planning."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pydantic import ValidationError

from topocli.errors import InputError
from topocli.tow.ground import (cable_rows, normal_forces, solve_twist, solve_twist_cvxpy,
                                support_matrices)
from topocli.tow.ground_model import GroundScene
from topocli.tow.planning import plan_to_goal
from topocli.tow.simulate import build_result, simulate_scene

SUPPORTS = [[0.4, 0.0], [-0.3, 0.3], [-0.3, -0.3]]


def one_robot(phi0: float, duration: float = 30.0, dt: float = 0.05, v=(0.5, 0.0),
              pull: bool = False) -> GroundScene:
    """One robot with its cable taut at angle phi0 from the anchor line; it moves with velocity
    ``v``, or with speed |v| straight along the initial cable direction when ``pull``."""
    a, L = (0.4, 0.0), 1.0
    start = (a[0] + L * math.cos(phi0), a[1] + L * math.sin(phi0))
    if pull:
        v = (math.hypot(*v) * math.cos(phi0), math.hypot(*v) * math.sin(phi0))
    return GroundScene.model_validate(dict(
        payload=dict(mass=2.0, mu=0.4, supports=SUPPORTS),
        robots=[dict(anchor=a, cable_length=L, start=start,
                     motion=[dict(kind="line", velocity=list(v), duration=duration)])],
        simulation=dict(dt=dt)))


def test_normal_forces_balance_weight_and_moments():
    s = np.array(SUPPORTS)
    lam = normal_forces(s, 2.0, 9.81)
    assert lam.sum() == pytest.approx(2.0 * 9.81)
    assert lam @ s[:, 0] == pytest.approx(0.0, abs=1e-12)
    assert lam @ s[:, 1] == pytest.approx(0.0, abs=1e-12)
    assert np.all(lam > 0)


@pytest.mark.parametrize("supports, words", [
    ([[0, 0], [1, 0], [2, 0]], "collinear"),
    ([[1, 1], [2, 1], [1, 2]], "outside the support triangle"),
])
def test_bad_supports_rejected(supports, words):
    with pytest.raises(ValidationError, match=words):
        GroundScene.model_validate(dict(payload=dict(supports=supports),
                                        robots=[dict(anchor=[0.3, 0], cable_length=1.0)]))


def test_cable_shorter_than_start_distance_rejected():
    with pytest.raises(ValidationError, match="shorter than the distance"):
        GroundScene.model_validate(dict(payload=dict(supports=SUPPORTS),
                                        robots=[dict(anchor=[0.4, 0], cable_length=1.0, start=[3, 0])]))


@settings(max_examples=25, deadline=None, derandomize=True)
@given(st.integers(1, 3), st.integers(0, 10_000))
def test_clarabel_step_matches_cvxpy_reference(m, seed):
    rng = np.random.default_rng(seed)
    B = support_matrices(np.array(SUPPORTS))
    w = 0.4 * normal_forces(np.array(SUPPORTS), 2.0, 9.81)
    ang = rng.uniform(-math.pi, math.pi, m)
    u = np.column_stack([np.cos(ang), np.sin(ang)])
    rho = rng.uniform(-0.5, 0.5, (m, 2))
    A = cable_rows(u, rho)
    b = rng.uniform(0.0, 0.5, m)
    fast, ref = solve_twist(A, b, B, w), solve_twist_cvxpy(A, b, B, w)
    assert fast.ok and ref.ok
    cost = lambda xi: sum(w[i] * np.linalg.norm(B[i] @ xi) for i in range(3))  # noqa: E731
    assert cost(fast.xi) == pytest.approx(cost(ref.xi), rel=1e-5, abs=1e-8)
    assert np.all(A @ fast.xi - b >= -1e-7)
    # the equilibrium (5.1.8) holds with the returned multipliers
    eq = sum(B[i].T @ fast.friction[i] for i in range(3)) + A.T @ fast.tensions
    assert np.linalg.norm(eq) < 1e-6


def test_pull_through_centre_translates_with_tension_mu_m_g():
    sc = one_robot(0.0, duration=5.0)
    trace, system = simulate_scene(sc)
    r = build_result(sc, system, trace)
    assert np.allclose(trace.poses[:, 2], 0.0, atol=1e-9)
    assert trace.poses[-1, 0] == pytest.approx(0.5 * 5.0, rel=1e-3)
    assert np.allclose(trace.tensions[1:-1, 0], 0.4 * 2.0 * 9.81, rtol=1e-5)
    assert r.verification.passed


def test_slack_cable_leaves_payload_at_rest():
    sc = one_robot(0.0, duration=1.0, v=(-0.3, 0.0))
    trace, _ = simulate_scene(sc)
    assert np.allclose(trace.poses, trace.poses[0])
    assert np.all(trace.tensions == 0.0)


@pytest.mark.parametrize("phi0", [-3.1, -2.0, -1.0, -0.3, 0.3, 1.0, 2.0, 3.1])
def test_theorem_5_1_1_phi_converges_to_zero(phi0):
    sc = one_robot(phi0, duration=40.0, pull=True)  # taut from the start, any phi0
    trace, system = simulate_scene(sc)
    r = build_result(sc, system, trace)
    phi = np.array(r.robots[0].phi)
    assert abs(phi[0] - phi0) < 1e-9
    assert abs(r.final.phi[0]) < 1e-3
    assert abs(r.final.theta_rate) < 1e-3
    assert r.verification.passed
    # while the cable pulls, the payload turns its anchor line towards the cable: theta_dot has
    # the sign of phi measured from the anchor line to the cable (the thesis's phi has the
    # opposite orientation, hence its theta_dot * phi < 0)
    taut = trace.tensions[:-1, 0] > 1e-6
    big = np.abs(phi[:-1]) > 0.05  # (below this a 0.05 s step may overshoot by one step)
    sel = taut & big
    assert sel.sum() > 10
    assert np.all(trace.xis[sel, 2] * phi[:-1][sel] > 0)


def test_theorem_5_1_2_two_robots_in_parallel_reach_eq_5_1_23():
    from pathlib import Path

    from topocli.tow.scene import load_scene

    sc = load_scene(Path(__file__).parents[2] / "maps/tow/two_robots_parallel.yaml", GroundScene)
    trace, system = simulate_scene(sc)
    r = build_result(sc, system, trace)
    from topocli.tow.simulate import eq_5_1_23_residual

    v = np.array([0.5, 0.0])
    start_res = eq_5_1_23_residual(system, trace.poses[0], trace.robots[0], v)
    assert start_res > 0.1  # the check can fail: it does at the initial configuration
    assert all(rt.taut[-1] for rt in r.robots)  # both cables pull at the end
    assert r.final.eq_5_1_23_residual < 5e-3
    assert abs(r.final.theta_rate) < 1e-4
    assert r.verification.passed


def test_plan_reaches_goal_around_obstacles():
    from pathlib import Path

    from topocli.tow.scene import load_scene

    sc = load_scene(Path(__file__).parents[2] / "maps/tow/plan_obstacles.yaml", GroundScene)
    r = plan_to_goal(sc, sc.goal)
    assert r.status == "ok", r.message
    end = np.array(r.payload[-1])
    assert np.hypot(*(end[:2] - np.array(sc.goal.pose[:2]))) <= sc.goal.tolerance_xy
    assert abs(end[2] - sc.goal.pose[2]) <= sc.goal.tolerance_theta
    assert r.plan.final_error_xy <= sc.goal.tolerance_xy
    assert r.verification.collision_free is True
    assert r.verification.passed


def test_plan_goal_inside_obstacle_is_input_error():
    from pathlib import Path

    from topocli.tow.scene import load_scene

    sc = load_scene(Path(__file__).parents[2] / "maps/tow/plan_obstacles.yaml", GroundScene)
    goal = sc.goal.model_copy(update={"pose": (2.5, 0.0, 0.0)})
    with pytest.raises(InputError, match="overlaps an obstacle"):
        plan_to_goal(sc, goal)


def test_robots_pulling_apart_is_an_infeasible_result():
    sc = GroundScene.model_validate(dict(
        payload=dict(supports=SUPPORTS),
        robots=[dict(id="e", anchor=[0.4, 0], cable_length=1.0,
                     motion=[dict(kind="line", velocity=[0.5, 0], duration=2)]),
                dict(id="w", anchor=[-0.3, 0], cable_length=1.0,
                     motion=[dict(kind="line", velocity=[-0.5, 0], duration=2)])],
        simulation=dict(dt=0.02)))
    trace, system = simulate_scene(sc)
    r = build_result(sc, system, trace)
    assert r.status == "infeasible" and ("incompatible" in r.message or "pull apart" in r.message)
    assert r.steps < 100


def test_three_robots_cables_go_slack_and_taut():
    from pathlib import Path

    from topocli.tow.scene import load_scene

    sc = load_scene(Path(__file__).parents[2] / "maps/tow/three_robots.yaml", GroundScene)
    trace, system = simulate_scene(sc)
    r = build_result(sc, system, trace)
    assert r.status == "ok" and r.verification.passed
    taut = np.array([rt.taut for rt in r.robots])
    assert np.any(taut.all(axis=0) == False)  # noqa: E712  some cable is slack at some time
    assert all(t.any() and not t.all() for t in taut[:2])  # front and left switch state
    assert r.verification.max_cable_stretch < 1e-3


def test_simulation_reports_collision_with_obstacle():
    from topocli.tow.planning import simulate_checked

    base = one_robot(0.0, duration=6.0).model_dump()
    base["obstacles"] = [dict(type="disk", center=[2.5, 0.0], radius=0.3)]
    r = simulate_checked(GroundScene.model_validate(base))
    assert r.status == "infeasible" and r.reason == "collision" and r.verification.collision_free is False
    base["obstacles"] = [dict(type="disk", center=[2.5, 2.0], radius=0.3)]
    r = simulate_checked(GroundScene.model_validate(base))
    assert r.status == "ok" and r.verification.collision_free is True and len(r.obstacles) == 1


def test_two_robot_formation_plan_reaches_goal():
    from pathlib import Path

    from topocli.tow.scene import load_scene

    sc = load_scene(Path(__file__).parents[2] / "maps/tow/plan_two_robots.yaml", GroundScene)
    r = plan_to_goal(sc, sc.goal)
    assert r.status == "ok", r.message
    assert r.plan.final_error_xy <= sc.goal.tolerance_xy
    assert r.plan.final_error_theta <= sc.goal.tolerance_theta
    assert r.verification.passed and r.verification.collision_free
    # the robots move together: every line starts and ends at the same time for both
    assert len(r.plan.robot_waypoints[0]) == len(r.plan.robot_waypoints[1])


def test_formation_equilibrium_matches_theorems():
    from topocli.tow.planning import formation
    from topocli.tow.simulate import TowSystem, eq_5_1_23_residual

    sc = one_robot(1.0)
    system = TowSystem.from_scene(sc)
    delta, w, _ = formation(sc, system, np.array([sc.robots[0].start]), 0.5)
    assert delta == pytest.approx(0.0) and np.allclose(w, [[1.4, 0.0]])  # alpha = 0, |rho| + L
    from pathlib import Path

    from topocli.tow.scene import load_scene

    sc2 = load_scene(Path(__file__).parents[2] / "maps/tow/plan_two_robots.yaml", GroundScene)
    s2 = TowSystem.from_scene(sc2)
    starts = np.array([r.start for r in sc2.robots])
    delta, w, rate = formation(sc2, s2, starts, 0.5)
    assert abs(rate) < 1e-4
    # rebuild the equilibrium for a new direction psi and check eq. 5.1.23 there
    psi = 1.1
    pose = np.array([0.0, 0.0, psi - delta])
    Rm = np.array([[math.cos(psi), -math.sin(psi)], [math.sin(psi), math.cos(psi)]])
    robots = w @ Rm.T
    v = 0.5 * np.array([math.cos(psi), math.sin(psi)])
    assert eq_5_1_23_residual(s2, pose, robots, v) < 5e-3
