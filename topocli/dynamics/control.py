"""A PD controller per robot that tracks its planned path with a force limit.

The reference point moves along the path (arc length ``s_ref``) at the nominal speed, but waits
while the robot lags more than ``max_lag`` behind it (so a robot slowed by the cable is not
pulled off its path towards a far reference). The force is

``f = K_p (r_ref - r) + K_d (v_ref - r')``, clipped to ``|f| <= f_max``,

with ``v_ref`` the reference's velocity (zero while it waits or at the path's end).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit


@dataclass(frozen=True)
class Gains:
    """PD gains and limits of one robot."""

    kp: float
    kd: float
    f_max: float
    speed: float
    max_lag: float

    @staticmethod
    def critically_damped(mass: float, omega: float, f_max: float, speed: float, max_lag: float) -> "Gains":
        """Gains for natural frequency ``omega`` and damping ratio 1 on a point of ``mass``."""
        return Gains(kp=mass * omega * omega, kd=2.0 * mass * omega, f_max=f_max, speed=speed, max_lag=max_lag)


def arc_lengths(path: np.ndarray) -> np.ndarray:
    """Cumulative arc length at each vertex of a polyline."""
    p = np.asarray(path, dtype=float).reshape(-1, 2)
    return np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(p, axis=0).T))])


@njit(cache=True)
def point_at(path: np.ndarray, s_cum: np.ndarray, s: float) -> tuple[float, float, float, float]:
    """Point and unit tangent of a polyline at arc length ``s`` (clamped to the path)."""
    k = path.shape[0]
    if k == 1 or s_cum[-1] <= 0.0:
        return path[0, 0], path[0, 1], 0.0, 0.0
    s = min(max(s, 0.0), s_cum[-1])
    i = np.searchsorted(s_cum, s, side="right") - 1
    i = min(max(i, 0), k - 2)
    seg = s_cum[i + 1] - s_cum[i]
    while seg <= 0.0 and i < k - 2:
        i += 1
        seg = s_cum[i + 1] - s_cum[i]
    if seg <= 0.0:
        return path[-1, 0], path[-1, 1], 0.0, 0.0
    t = (s - s_cum[i]) / seg
    tx = (path[i + 1, 0] - path[i, 0]) / seg
    ty = (path[i + 1, 1] - path[i, 1]) / seg
    return path[i, 0] + t * (path[i + 1, 0] - path[i, 0]), path[i, 1] + t * (path[i + 1, 1] - path[i, 1]), tx, ty


@njit(cache=True)
def pd_force(path: np.ndarray, s_cum: np.ndarray, s_ref: float, px: float, py: float, vx: float, vy: float,
             kp: float, kd: float, f_max: float, speed: float, max_lag: float, dt: float):
    """One control update: returns ``(fx, fy, new s_ref)``."""
    rx, ry, tx, ty = point_at(path, s_cum, s_ref)
    lag = np.sqrt((rx - px) ** 2 + (ry - py) ** 2)
    moving = lag <= max_lag and s_ref < s_cum[-1]
    if moving:
        s_ref = min(s_ref + speed * dt, s_cum[-1])
        rx, ry, tx, ty = point_at(path, s_cum, s_ref)
        vrx, vry = speed * tx, speed * ty
        if s_ref >= s_cum[-1]:
            vrx, vry = 0.0, 0.0
    else:
        vrx, vry = 0.0, 0.0
    fx = kp * (rx - px) + kd * (vrx - vx)
    fy = kp * (ry - py) + kd * (vry - vy)
    norm = np.sqrt(fx * fx + fy * fy)
    if norm > f_max:
        fx *= f_max / norm
        fy *= f_max / norm
    return fx, fy, s_ref
