"""Compiled (numba) geometry of the coarse grid: the cable point of every cell and which moves
pass too close to a disk. Numpy over (cells x 25 candidates x disks) arrays cost about a second per
grid at 100+ objects; these loops look, per cell, only at the disks that can matter.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

#: Offsets (fractions of the cell's width and height) of the 25 candidate points of a cell.
FRACTIONS = np.linspace(-0.4, 0.4, 5)


@njit(cache=True)
def cell_points(cx, cy, widths, heights, disks, reach, frac):  # pragma: no cover - compiled
    """Per cell (centres ``cx``, ``cy`` and sizes), of the candidate points centre + (fx W, fy H)
    the one farthest from every disk (gap = distance - reach; the first candidate wins ties by
    more than 1e-12), and that gap.

    A candidate lies within e = 0.4 |(W, H)| of the centre, so only disks whose gap at the
    centre is at most the centre's gap + 2e can be the nearest to one: the others are skipped.
    """
    n, m = len(cx), len(disks)
    px, py, best_gap = np.empty(n), np.empty(n), np.empty(n)
    g0 = np.empty(m)
    for v in range(n):
        low = np.inf
        for i in range(m):
            dx, dy = cx[v] - disks[i, 0], cy[v] - disks[i, 1]
            g = math.sqrt(dx * dx + dy * dy) - reach[i]
            g0[i] = g
            if g < low:
                low = g
        e = 0.4 * math.hypot(widths[v], heights[v])
        cut = low + 2.0 * e
        best = -np.inf
        bx, by = cx[v], cy[v]
        for fx in frac:
            for fy in frac:
                x, y = cx[v] + widths[v] * fx, cy[v] + heights[v] * fy
                gap = np.inf
                for i in range(m):
                    if g0[i] <= cut:
                        dx, dy = x - disks[i, 0], y - disks[i, 1]
                        g = math.sqrt(dx * dx + dy * dy) - reach[i]
                        if g < gap:
                            gap = g
                if gap > best + 1e-12:
                    best, bx, by = gap, x, y
        px[v], py[v], best_gap[v] = bx, by, best
    return px, py, best_gap


@njit(cache=True)
def segments_clear(p, q, disks, reach):  # pragma: no cover - compiled
    """Whether each segment p_k q_k keeps at least ``reach_i`` from every disk centre c_i."""
    out = np.ones(len(p), dtype=np.bool_)
    for k in range(len(p)):
        dx, dy = q[k, 0] - p[k, 0], q[k, 1] - p[k, 1]
        L2 = max(dx * dx + dy * dy, 1e-300)
        xlo, xhi = min(p[k, 0], q[k, 0]), max(p[k, 0], q[k, 0])
        ylo, yhi = min(p[k, 1], q[k, 1]), max(p[k, 1], q[k, 1])
        for i in range(len(disks)):
            ri = reach[i]
            cx, cy = disks[i, 0], disks[i, 1]
            if cx < xlo - ri or cx > xhi + ri or cy < ylo - ri or cy > yhi + ri:
                continue  # outside the segment's box grown by the reach
            t = ((cx - p[k, 0]) * dx + (cy - p[k, 1]) * dy) / L2
            t = min(max(t, 0.0), 1.0)
            ex, ey = p[k, 0] + t * dx - cx, p[k, 1] + t * dy - cy
            if ex * ex + ey * ey < ri * ri:
                out[k] = False
                break
    return out
