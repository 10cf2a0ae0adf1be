"""Cheap per-step detectors for the events that matter to the homotopy tracking and re-planning.

* ``crossing_key``: for every (segment, ray) pair, +1 / -1 when the segment crosses the ray
  left-to-right / right-to-left, else 0 (floats, the half-open rule of ``topology.rays``). The
  cable's reduced word is a function of this key and of the rays' lateral order, so the exact
  word (``topocli.topology``) needs recomputing only when one of them changes.
* ``lateral_order``: the rays' order across their direction (x order for upward rays).
* ``path_blocked``: a disk centre within its radius of the rest of a planned path.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def crossing_key(w: np.ndarray, centres: np.ndarray, dx: float, dy: float, key: np.ndarray) -> None:
    """Fill ``key`` (n_segments, N) int8 with the signed crossings of the polyline ``w``."""
    n = w.shape[0] - 1
    no = centres.shape[0]
    for j in range(no):
        zx = centres[j, 0]
        zy = centres[j, 1]
        for i in range(n):
            ax = w[i, 0] - zx
            ay = w[i, 1] - zy
            bx = w[i + 1, 0] - zx
            by = w[i + 1, 1] - zy
            sa = dx * ay - dy * ax
            sb = dx * by - dy * bx
            la = sa >= 0.0
            lb = sb >= 0.0
            if la == lb:
                key[i, j] = 0
                continue
            # Crossing point of the segment with the ray's line, along the ray from zeta.
            t = sa / (sa - sb)
            px = ax + t * (bx - ax)
            py = ay + t * (by - ay)
            if px * dx + py * dy >= 0.0:
                key[i, j] = 1 if la else -1
            else:
                key[i, j] = 0


@njit(cache=True)
def lateral_order(centres: np.ndarray, dx: float, dy: float) -> np.ndarray:
    """Indices of the rays sorted by ``d x zeta`` (ascending; x order, reversed, for upward rays)."""
    lat = dx * centres[:, 1] - dy * centres[:, 0]
    return np.argsort(lat, kind="mergesort")


@njit(cache=True)
def path_blocked(path: np.ndarray, s_cum: np.ndarray, s_from: float, centres: np.ndarray,
                 radii: np.ndarray) -> int:
    """Index of a disk whose centre lies within its radius of the path beyond arc length
    ``s_from`` (the part still to be driven), or -1."""
    k = path.shape[0]
    for i in range(k - 1):
        if s_cum[i + 1] < s_from:
            continue
        ax, ay = path[i, 0], path[i, 1]
        ex, ey = path[i + 1, 0] - ax, path[i + 1, 1] - ay
        ll = ex * ex + ey * ey
        for j in range(centres.shape[0]):
            cx = centres[j, 0] - ax
            cy = centres[j, 1] - ay
            t = 0.0 if ll <= 0.0 else min(1.0, max(0.0, (cx * ex + cy * ey) / ll))
            dxp = cx - t * ex
            dyp = cy - t * ey
            if dxp * dxp + dyp * dyp < radii[j] * radii[j]:
                return j
    return -1
