"""The PD path tracker: force limit, waiting reference, arrival."""

from __future__ import annotations

import numpy as np

from topocli.dynamics.control import Gains, arc_lengths, pd_force, point_at


def test_point_at_walks_the_polyline():
    path = np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 4.0]])
    s = arc_lengths(path)
    assert s.tolist() == [0.0, 3.0, 7.0]
    assert np.allclose(point_at(path, s, 5.0), (3.0, 2.0, 0.0, 1.0))
    assert np.allclose(point_at(path, s, 99.0)[:2], (3.0, 4.0))  # clamped


def test_pd_force_is_limited_and_the_reference_waits_for_a_lagging_robot():
    path = np.array([[0.0, 0.0], [100.0, 0.0]])
    s = arc_lengths(path)
    g = Gains.critically_damped(10.0, 2.0, 25.0, 1.0, 2.0)
    # Robot far behind: force clipped to f_max, reference does not advance.
    fx, fy, s_ref = pd_force(path, s, 10.0, 0.0, 5.0, 0.0, 0.0, g.kp, g.kd, g.f_max, g.speed, g.max_lag, 0.01)
    assert np.hypot(fx, fy) <= 25.0 + 1e-12 and np.hypot(fx, fy) > 24.9
    assert s_ref == 10.0
    # Robot on the reference: it advances by speed * dt and the force feeds the reference velocity.
    fx, fy, s_ref = pd_force(path, s, 10.0, 10.0, 0.0, 0.0, 0.0, g.kp, g.kd, g.f_max, g.speed, g.max_lag, 0.01)
    assert s_ref == 10.0 + 0.01
    assert fx > 0 and abs(fy) < 1e-12


def test_point_mass_tracks_to_the_end_and_stops():
    path = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 3.0]])
    s = arc_lengths(path)
    g = Gains.critically_damped(5.0, 3.0, 40.0, 1.0, 1.0)
    p, v, s_ref, dt = np.zeros(2), np.zeros(2), 0.0, 1e-3
    peak = 0.0
    for _ in range(15000):
        fx, fy, s_ref = pd_force(path, s, s_ref, p[0], p[1], v[0], v[1], g.kp, g.kd, g.f_max, g.speed, g.max_lag, dt)
        peak = max(peak, np.hypot(fx, fy))
        v = v + dt * np.array([fx, fy]) / 5.0
        p = p + dt * v
    assert peak <= 40.0 + 1e-9
    assert np.hypot(*(p - path[-1])) < 1e-3 and np.hypot(*v) < 1e-3
