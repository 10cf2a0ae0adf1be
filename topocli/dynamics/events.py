"""Cheap per-step detectors for the events that matter to the homotopy tracking and re-planning.

* ``float_word``: the cable's reduced word in floats (the same half-open rule and in-segment
  order as ``topology.rays``), compared step to step: the exact word (``topocli.topology``) is
  recomputed only when it (or the rays' order) changes, not every step.
* ``lateral_order``: the rays' order across their direction (x order for upward rays).
* ``path_blocked``: a disk centre within its radius of the rest of a planned path.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def float_word(w: np.ndarray, centres: np.ndarray, dx: float, dy: float, out: np.ndarray) -> int:
    """Write the reduced word of the polyline ``w`` into ``out`` (capacity n_segments * N);
    return its length. Letters ``+(j+1)`` / ``-(j+1)`` as in ``topology.rays``."""
    n = w.shape[0] - 1
    no = centres.shape[0]
    lat = np.empty(no)
    for j in range(no):
        lat[j] = dx * centres[j, 1] - dy * centres[j, 0]
    hits = np.empty(no, dtype=np.int64)
    length = 0
    for i in range(n):
        k = 0
        for j in range(no):
            ax = w[i, 0] - centres[j, 0]
            ay = w[i, 1] - centres[j, 1]
            bx = w[i + 1, 0] - centres[j, 0]
            by = w[i + 1, 1] - centres[j, 1]
            sa = dx * ay - dy * ax
            sb = dx * by - dy * bx
            la = sa >= 0.0
            if la == (sb >= 0.0):
                continue
            t = sa / (sa - sb)
            if (ax + t * (bx - ax)) * dx + (ay + t * (by - ay)) * dy >= 0.0:
                hits[k] = (j + 1) if la else -(j + 1)
                k += 1
        # Several rays on one segment: met in descending lateral order when going left to
        # right (positive letters), ascending otherwise (insertion sort; k is tiny).
        for a in range(1, k):
            h = hits[a]
            b = a - 1
            while b >= 0:
                hb = hits[b]
                h_first = lat[abs(hb) - 1] < lat[abs(h) - 1] if h > 0 else lat[abs(hb) - 1] > lat[abs(h) - 1]
                if not h_first:
                    break
                hits[b + 1] = hb
                b -= 1
            hits[b + 1] = h
        for a in range(k):
            x = hits[a]
            if length > 0 and out[length - 1] == -x:
                length -= 1
            else:
                out[length] = x
                length += 1
    return length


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
