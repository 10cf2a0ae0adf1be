"""The verifier's own beam walk: the same geometry as ``raycast``, by another method.

``raycast`` walks a beam event by event; this module sweeps it column by column (or row by
row for steep beams): inside each column band it emits the rows the beam crosses before it
leaves the band. The line crossings use the same formula, ``t = (x0 + k * res - p) / d``,
so both give identical floats, but a slip in either walk (a skipped cell, a corner taken
the wrong way, an off-by-one at the range's end) shows up as a disagreement. The tests
check both against brute-force clipping of every cell.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

MISS, HIT, EDGE = 0, 1, 2


@njit(cache=True)
def _beam_cells(x0, y0, res, px, py, dx, dy, stop, nx, ny, out_cols, out_rows, out_tout):
    """Cells the open segment p -> p + stop * d enters, in order, with each cell's exit t.

    Returns the count written (cells outside the grid end the sweep)."""
    steep = abs(dy) > abs(dx)
    # Work in (u, v) = (x, y) for shallow beams, (y, x) for steep ones: u is swept.
    if steep:
        pu, pv, du, dv, u0, v0, nu, nv = py, px, dy, dx, y0, x0, ny, nx
    else:
        pu, pv, du, dv, u0, v0, nu, nv = px, py, dx, dy, x0, y0, nx, ny
    su = 1 if du > 0 else -1
    sv = 1 if dv > 0 else (-1 if dv < 0 else 0)
    cu = int(math.floor((pu - u0) / res))
    cv = int(math.floor((pv - v0) / res))
    n = 0
    t_in = 0.0
    while True:
        # The band of column cu ends where the beam crosses its far line.
        t_band = (u0 + (cu + 1) * res - pu) / du if su > 0 else (u0 + cu * res - pu) / du
        while True:
            if sv > 0:
                t_v = (v0 + (cv + 1) * res - pv) / dv
            elif sv < 0:
                t_v = (v0 + cv * res - pv) / dv
            else:
                t_v = np.inf
            if cu < 0 or cu >= nu or cv < 0 or cv >= nv:
                return n
            t_out = t_band if t_band <= t_v else t_v
            if steep:
                out_cols[n] = cv
                out_rows[n] = cu
            else:
                out_cols[n] = cu
                out_rows[n] = cv
            out_tout[n] = t_out
            n += 1
            if t_out >= stop:
                return n
            if t_v < t_band:
                cv += sv
                t_in = t_v
                continue
            # Leaving the band: through its far line, or exactly through a corner.
            if t_v == t_band:
                cv += sv
            cu += su
            t_in = t_band
            break
        if t_in >= stop:
            return n


@njit(cache=True)
def replay_scan(blocked, logodds, state, x0, y0, res, px, py, angles, max_range, ranges,
                outcome, true_ranges, true_outcome, l_free, l_occ, l_min, l_max, th_free, th_obs,
                use_truth):
    """Recompute the true range of every beam (into ``true_ranges``/``true_outcome``) and apply
    the recorded ``ranges``/``outcome`` to the map, or the true ones when ``use_truth`` (a
    noise-free scan). Returns the number of state changes."""
    ny, nx = blocked.shape
    cap = 2 * (int(max_range / res) + 4) + 4
    cols = np.empty(cap, np.int64)
    rows = np.empty(cap, np.int64)
    touts = np.empty(cap, np.float64)
    changed = 0
    eps = 1e-6 * res
    for b in range(angles.shape[0]):
        dx = math.cos(angles[b])
        dy = math.sin(angles[b])
        # Truth: the first blocked cell entered before max_range.
        m = _beam_cells(x0, y0, res, px, py, dx, dy, max_range, nx, ny, cols, rows, touts)
        tr = max_range
        to = MISS
        for i in range(1, m):
            if blocked[rows[i], cols[i]]:
                tr = touts[i - 1]
                to = HIT
                break
        if to == MISS and touts[m - 1] < max_range:
            tr = touts[m - 1]
            to = EDGE
        true_ranges[b] = tr
        true_outcome[b] = to
        if use_truth:
            rng = tr
            hit = to == HIT
        else:
            rng = ranges[b]
            hit = outcome[b] == HIT
        if rng < 0:
            continue
        stop = rng + eps if hit else rng
        if use_truth:
            # The walk to ``stop`` is the walk to max_range cut after its first cell leaving at
            # or beyond ``stop`` (the cells do not depend on where the walk ends): reuse it.
            k = 0
            while k < m and touts[k] < stop:
                k += 1
            m = min(k + 1, m)
        else:
            m = _beam_cells(x0, y0, res, px, py, dx, dy, stop, nx, ny, cols, rows, touts)
        for i in range(m):
            last = touts[i] >= stop
            v = logodds[rows[i], cols[i]] + (l_occ if (last and hit) else l_free)
            v = min(max(v, l_min), l_max)
            logodds[rows[i], cols[i]] = v
            s = state[rows[i], cols[i]]
            ns = 2 if v > th_obs else (1 if v < th_free else s)
            if ns != s:
                state[rows[i], cols[i]] = ns
                changed += 1
    return changed
