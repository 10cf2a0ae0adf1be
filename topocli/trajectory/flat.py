"""Feedforward inputs of differentially-flat vehicles whose flat output is the planar position.

Unicycle: speed ``v = ||q'||``, heading ``theta = atan2(y', x')``, turn rate
``omega = (x' y'' - y' x'') / v^2``. Kinematic car (rear axle on the trajectory, wheelbase L):
the same speed and heading, steering angle ``phi = atan(L * kappa)`` with curvature
``kappa = (x' y'' - y' x'') / v^3``. Where the speed vanishes (a rest-to-rest start or end)
heading, turn rate and steering are undefined and reported as ``None``.
"""

from __future__ import annotations

import math

import numpy as np


def feedforward(samples: np.ndarray, vehicle: str, wheelbase: float = 0.5,
                v_eps: float = 1e-6) -> tuple[list[str], list[list[float | None]]]:
    """Inputs along samples ``[t, x, y, vx, vy, ax, ay]``.

    Parameters
    ----------
    samples
        Trajectory samples.
    vehicle
        ``unicycle`` or ``car``.
    wheelbase
        Car wheelbase.
    v_eps
        Speeds below this count as rest.

    Returns
    -------
    (list of str, list of rows)
        Column names and rows (``None`` where undefined).
    """
    S = np.asarray(samples, dtype=float)
    t, vx, vy, ax, ay = S[:, 0], S[:, 3], S[:, 4], S[:, 5], S[:, 6]
    v = np.hypot(vx, vy)
    cross = vx * ay - vy * ax
    rows: list[list[float | None]] = []
    if vehicle not in ("unicycle", "car"):
        raise ValueError(f"unknown vehicle {vehicle!r}")
    cols = ["t", "speed", "heading", "turn_rate" if vehicle == "unicycle" else "steering"]
    for i in range(len(S)):
        if v[i] < v_eps:
            rows.append([float(t[i]), float(v[i]), None, None])
            continue
        if vehicle == "unicycle":
            last = float(cross[i] / v[i] ** 2)
        else:
            last = math.atan(wheelbase * cross[i] / v[i] ** 3)
        rows.append([float(t[i]), float(v[i]), math.atan2(vy[i], vx[i]), last])
    return cols, rows
