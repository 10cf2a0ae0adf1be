"""Frictionless contact distances and their gradients (eq. 6.5.14-6.5.19), plus the walls.

Every distance ``f_p(q)`` below ``delta`` becomes a row of the LCP (6.5.21-6.5.24): its value and
its gradient ``grad f_p`` (a row over q). 0-based: segment i runs from joint ``w_i`` to
``w_{i+1}``; object j's coordinates sit at columns ``n + 2 + j`` (x) and ``n + 2 + N + j`` (y).

* segment i - disk j (6.5.14-6.5.17), when the centre lies in the strip over the segment
  (``0 <= u_i . (o_j - w_i) <= L_i``): ``|u_i x (o_j - w_i)| - R_j``;
* joint i - disk j (6.5.18): ``|w_i - o_j| - R_j``, for an interior joint when the centre lies
  beyond both adjacent strips (where no segment row covers it), for the two ends (the robots,
  disks of radius ``r_end``) always, with ``R_j + r_end``;
* disk - disk (6.5.19): ``|o_a - o_b| - R_a - R_b``;
* the workspace walls: every disk (``o_x - R_j - x_min`` etc.) and every joint (ends: minus
  ``r_end``).

The cable is thin (thickness 0, as in the thesis) and does not collide with itself.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from topocli.dynamics.chain import point_jacobian_row

KIND_SEGMENT, KIND_JOINT, KIND_DISKS, KIND_WALL_DISK, KIND_WALL_JOINT = 0, 1, 2, 3, 4
KIND_NAMES = ("segment-disk", "joint-disk", "disk-disk", "disk-wall", "cable-wall")


@njit(cache=True)
def contact_capacity(n: int, no: int) -> int:
    """Upper bound on the number of distance functions."""
    return n * no + (n + 1) * no + no * (no - 1) // 2 + 4 * no + 4 * (n + 1)


@njit(cache=True)
def contacts(q: np.ndarray, cs: np.ndarray, sn: np.ndarray, L: np.ndarray, radii: np.ndarray, r_end: float,
             bounds: np.ndarray, delta: float, f: np.ndarray, G: np.ndarray, kind: np.ndarray) -> tuple[int, float]:
    """Stack every distance below ``delta`` into ``f``, ``G`` (rows over q) and ``kind``.

    Parameters
    ----------
    q
        Generalised coordinates.
    cs, sn
        Cosines and sines of the angles.
    L
        Segment lengths (n,).
    radii
        Disk radii (N,).
    r_end
        Radius of the robots at the cable's ends.
    bounds
        ``[xmin, ymin, xmax, ymax]`` of the workspace.
    delta
        Threshold: only distances below it are stacked.
    f, G, kind
        Output buffers with at least ``contact_capacity(n, N)`` rows; G is zeroed row by row.

    Returns
    -------
    m : int
        Rows written.
    min_distance : float
        The smallest of *all* distance functions (negative: interpenetration).
    """
    n = L.shape[0]
    no = radii.shape[0]
    ox0 = n + 2
    oy0 = n + 2 + no
    w = np.empty((n + 1, 2))
    w[0, 0] = q[0]
    w[0, 1] = q[1]
    for i in range(n):
        w[i + 1, 0] = w[i, 0] + L[i] * cs[i]
        w[i + 1, 1] = w[i, 1] + L[i] * sn[i]
    m = 0
    dmin = np.inf
    for j in range(no):
        ox = q[ox0 + j]
        oy = q[oy0 + j]
        R = radii[j]
        for i in range(n):
            dx = ox - w[i, 0]
            dy = oy - w[i, 1]
            a = cs[i] * dx + sn[i] * dy
            if a < 0.0 or a > L[i]:
                continue
            c = cs[i] * dy - sn[i] * dx
            D = abs(c) - R
            dmin = min(dmin, D)
            if D < delta:
                sg = 1.0 if c >= 0.0 else -1.0
                G[m, :] = 0.0
                # d c / d w_i = -u'_i ; d c / d o = u'_i ; d c / d theta_i = -(u_i . (o - w_i)).
                point_jacobian_row(cs, sn, L, i, sg * sn[i], -sg * cs[i], G[m])
                G[m, ox0 + j] += -sg * sn[i]
                G[m, oy0 + j] += sg * cs[i]
                G[m, 2 + i] += -sg * a
                f[m] = D
                kind[m] = KIND_SEGMENT
                m += 1
        for i in range(n + 1):
            dx = w[i, 0] - ox
            dy = w[i, 1] - oy
            end = i == 0 or i == n
            if not end:
                before = cs[i - 1] * (-dx) + sn[i - 1] * (-dy) > 0.0  # beyond segment i-1's strip
                after = cs[i] * (-dx) + sn[i] * (-dy) < 0.0  # before segment i's strip
                if not (before and after):
                    continue
            dist = np.sqrt(dx * dx + dy * dy)
            Rr = R + (r_end if end else 0.0)
            D = dist - Rr
            dmin = min(dmin, D)
            if D < delta and dist > 0.0:
                nx = dx / dist
                ny = dy / dist
                G[m, :] = 0.0
                point_jacobian_row(cs, sn, L, i, nx, ny, G[m])
                G[m, ox0 + j] -= nx
                G[m, oy0 + j] -= ny
                f[m] = D
                kind[m] = KIND_JOINT
                m += 1
        for k in range(j):
            dx = ox - q[ox0 + k]
            dy = oy - q[oy0 + k]
            dist = np.sqrt(dx * dx + dy * dy)
            D = dist - R - radii[k]
            dmin = min(dmin, D)
            if D < delta and dist > 0.0:
                G[m, :] = 0.0
                G[m, ox0 + j] = dx / dist
                G[m, oy0 + j] = dy / dist
                G[m, ox0 + k] = -dx / dist
                G[m, oy0 + k] = -dy / dist
                f[m] = D
                kind[m] = KIND_DISKS
                m += 1
        # Walls: x_min, y_min, x_max, y_max.
        for side in range(4):
            axis = side % 2
            col = ox0 + j if axis == 0 else oy0 + j
            val = q[col]
            sgn = 1.0 if side < 2 else -1.0
            D = sgn * (val - bounds[side]) - R
            dmin = min(dmin, D)
            if D < delta:
                G[m, :] = 0.0
                G[m, col] = sgn
                f[m] = D
                kind[m] = KIND_WALL_DISK
                m += 1
    for i in range(n + 1):
        r = r_end if (i == 0 or i == n) else 0.0
        for side in range(4):
            axis = side % 2
            sgn = 1.0 if side < 2 else -1.0
            D = sgn * (w[i, axis] - bounds[side]) - r
            dmin = min(dmin, D)
            if D < delta:
                G[m, :] = 0.0
                point_jacobian_row(cs, sn, L, i, sgn if axis == 0 else 0.0, sgn if axis == 1 else 0.0, G[m])
                f[m] = D
                kind[m] = KIND_WALL_JOINT
                m += 1
    return m, dmin
