"""Aerial payloads (thesis section 5.2): relaxation tightness, uniqueness, equilibria, inverse."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pydantic import ValidationError

from topocli.tow.scene import load_scene
from topocli.tow.aerial import kkt_multipliers, solve_relaxation
from topocli.tow.aerial_model import AerialScene
from topocli.tow.aerial_solve import solve_aerial
from topocli.tow.equilibria import _anchors, four_bar_equilibria, pendulum_equilibria

MAPS = Path(__file__).parents[2] / "maps" / "tow"


def scene(name: str) -> AerialScene:
    return load_scene(MAPS / name, AerialScene)


@settings(max_examples=30, deadline=None, derandomize=True)
@given(st.floats(-2, 2), st.floats(-1, 1), st.floats(0.5, 1.5))
def test_proposition_5_2_1_tight_iff_robots_at_least_R_apart(dx, dy, R):
    dist = math.hypot(dx, dy)
    if abs(dist - R) < 0.05 or dist > R + 1.9:
        return
    q = np.array([[0.0, 2.0], [dx, 2.0 + dy]])
    sol = solve_relaxation(q, 1.0, R, 1.0, 9.81)
    assert sol.tight == (dist >= R)
    if not sol.tight:  # eq. 5.2.10: each anchor straight below its robot
        assert np.allclose(sol.anchors, q - [0.0, 1.0], atol=1e-4)
    # tensions from the solver agree with the multipliers recomputed from the geometry
    if sol.tight:
        tens, internal, res = kkt_multipliers(sol.anchors, sol.com, q, 1.0, 9.81)
        assert res < 1e-4
        assert np.allclose(tens, sol.tensions, atol=1e-3 * 9.81)  # near-singular cases are ill-conditioned
        assert np.all(tens > -1e-4) and internal[0] >= -1e-6


def test_tight_relaxation_is_the_lowest_stable_feasible_equilibrium():
    q = np.array([[0.0, 2.0], [1.6, 2.2]])
    sol = solve_relaxation(q, 1.0, 1.0, 1.0, 9.81)
    eqs = [e for e in four_bar_equilibria(q, 1.0, 1.0) if e.stable and e.feasible]
    assert sol.tight
    assert np.allclose(sol.anchors, eqs[0].anchors, atol=1e-5)
    assert np.allclose(sol.tensions, eqs[0].tensions, atol=1e-4)


def test_pendulum_has_one_stable_equilibrium_hanging_down():
    eqs = pendulum_equilibria(np.array([0.0, 2.0]), 1.0, 0.3)
    assert len(eqs) == 4
    stable = [e for e in eqs if e.stable]
    assert len(stable) == 1
    assert np.allclose(stable[0].com, [0.0, 2.0 - 1.3])
    assert stable[0].tensions[0] == pytest.approx(9.81)
    r = solve_aerial(scene("aerial_n1.yaml"))
    assert r.direct.relaxation_tight and np.allclose(r.direct.configuration.com, [0.0, 0.7], atol=1e-6)


def _along_curve(q, l, R, e, h):
    """Potential at crank angle theta +- h on the same assembly branch (independent of Newton)."""
    th0, ph0 = e.angles
    out = []
    for t in (th0 - h, th0 + h):
        p1 = q[0] + l * np.array([math.cos(t), math.sin(t)])
        w = p1 - q[1]
        nw = np.linalg.norm(w)
        cb = (nw * nw + l * l - R * R) / (2 * l * nw)
        if abs(cb) > 1:
            return None
        base, beta = math.atan2(w[1], w[0]), math.acos(cb)
        ph = min((base + beta, base - beta), key=lambda a: abs(math.remainder(a - ph0, 2 * math.pi)))
        a1, a2 = _anchors(q, l, np.array([t]), np.array([ph]))
        out.append(0.5 * (a1[1, 0] + a2[1, 0]))
    return out


def test_figure_5_6_twelve_equilibria_six_stable():
    sc = scene("aerial_fig56.yaml")
    r = solve_aerial(sc)
    assert r.equilibrium_counts["total"] == 12
    assert r.equilibrium_counts["stable"] == 6
    assert r.equilibrium_counts["unstable"] == 6
    # Fig. 5.7 (a)-(c): three of the stable ones are infeasible once tensions must be >= 0
    assert r.equilibrium_counts["stable_feasible"] == 3
    q = np.array(sc.robots)
    raw = four_bar_equilibria(q, sc.cable_length, sc.payload.size)
    checked = 0
    for e in raw:
        p1, p2 = e.anchors
        assert abs(np.linalg.norm(p1 - p2) - sc.payload.size) < 1e-8
        ys = _along_curve(q, sc.cable_length, sc.payload.size, e, 1e-3)
        if ys is None:
            continue
        y0 = e.com[1]
        if e.stable:
            assert min(ys) > y0
        else:
            assert max(ys) < y0
        checked += 1
    assert checked >= 10
    # the tension of each equilibrium balances the weight
    for e in raw:
        u = (q - e.anchors) / sc.cable_length
        assert np.allclose((e.tensions[:, None] * u).sum(axis=0), [0.0, 9.81], atol=1e-5)


def test_n3_cone_condition_and_tight_relaxation():
    r = solve_aerial(scene("aerial_n3.yaml"))
    assert r.direct.relaxation_tight and r.direct.uniqueness.holds
    assert r.verification.passed
    assert all(t > 0 for t in r.direct.configuration.tensions)
    assert sum(r.direct.configuration.tensions) > 1.5 * 9.81  # cables also spread the payload


def test_n3_close_robots_not_tight_uses_seeded_local_minima():
    sc = AerialScene(n=3, cable_length=1.0, robots=[[0, 0.2, 2], [-0.2, -0.1, 2], [0.2, -0.1, 2]])
    r = solve_aerial(sc, seed=3)
    assert not r.direct.relaxation_tight
    assert r.local_minima and r.direct.configuration is not None
    P = np.array(r.direct.configuration.anchors)
    for i, j in ((0, 1), (1, 2), (0, 2)):
        assert abs(np.linalg.norm(P[i] - P[j]) - 1.0) < 1e-5
    assert r.seed == 3 and r.verification.passed


@pytest.mark.parametrize("name", ["aerial_n2_path.yaml", "aerial_n3_pose.yaml"])
def test_inverse_problem_verified_by_direct_problem(name):
    r = solve_aerial(scene(name))
    assert r.status == "ok", r.message
    for s in r.inverse:
        assert s.direct_back_tight and s.uniqueness_holds
        assert s.direct_back_error < 1e-5
        assert s.direct_back_tension_error < 1e-4
        assert min(s.tensions) > 0


def test_n1_tilted_pose_would_need_pushing():
    with pytest.raises(ValidationError, match="pushing"):
        AerialScene(n=1, cable_length=1.0, pose=[0, 0, 0.3])


def test_cables_too_short_for_robot_distance():
    with pytest.raises(ValidationError, match="shorter than the anchor distance"):
        AerialScene(n=2, cable_length=0.5, payload={"size": 1.0}, robots=[[0, 0], [3, 0]])


@settings(max_examples=12, deadline=None, derandomize=True)
@given(st.floats(-1.2, 1.2), st.floats(0.05, 0.6), st.floats(0.5, 2.0))
def test_inverse_n2_any_tilt_meets_proposition_5_2_1(tilt, spread, l):
    r = solve_aerial(AerialScene(n=2, cable_length=l, pose=[0.3, -0.2, tilt], spread=spread))
    s = r.inverse[0]
    q = np.array(s.robots)
    assert np.linalg.norm(q[0] - q[1]) > 1.0  # R = 1: the condition of Prop. 5.2.1
    assert s.direct_back_tight and s.direct_back_error < 1e-4
    assert r.status == "ok"


@settings(max_examples=10, deadline=None, derandomize=True)
@given(st.floats(-0.3, 0.3), st.floats(-0.3, 0.3), st.floats(-3, 3), st.floats(0.1, 0.4))
def test_inverse_n3_cone_condition_gives_tight_relaxation(roll, pitch, yaw, spread):
    r = solve_aerial(AerialScene(n=3, cable_length=1.0, pose=[0, 0, 0, roll, pitch, yaw], spread=spread))
    s = r.inverse[0]
    assert s.uniqueness_holds and r.direct.uniqueness.value > 0
    assert s.direct_back_tight and s.direct_back_error < 1e-4
    assert np.all(np.array(r.direct.configuration.tensions) > 0)
