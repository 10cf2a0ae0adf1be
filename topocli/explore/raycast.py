"""The simulator's laser kernels: beams walked cell by cell through a grid (compiled).

A beam from ``(px, py)`` along angle ``a`` visits, in order, every cell whose open interior
it crosses (a grid walk in the manner of Amanatides and Woo). The crossing of grid line
``x = x0 + k * res`` is at ``t = (x0 + k * res - px) / cos(a)``, computed afresh for every
line (no accumulated sums), so the same beam gives the same floats wherever it is walked.
A beam through an exact cell corner steps diagonally (the two side cells are only touched).

This is the one hand-written hot loop of the explorer: hundreds of beams per robot per
iteration, each crossing up to range / res cells. ``topocli.explore.replay`` walks beams
by another method for verification, and the tests check both against a brute-force
clipping of every cell.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

#: Beam outcomes: nothing within range, a blocked cell, the grid's edge.
MISS, HIT, EDGE = 0, 1, 2


@njit(cache=True, inline="always")
def _first_line(c, step, origin, res, p, d):
    """t of the first grid line crossed from cell index c when moving by ``step``."""
    if step > 0:
        return (origin + (c + 1) * res - p) / d
    if step < 0:
        return (origin + c * res - p) / d
    return np.inf


@njit(cache=True)
def cast_beams(blocked, x0, y0, res, px, py, angles, max_range, ranges, outcome):
    """Exact first-hit range of every beam against ``blocked`` (row 0 at the bottom).

    Fills ``ranges`` (distance to where the beam enters the first blocked cell, or to the
    grid's edge, or ``max_range``) and ``outcome`` (MISS, HIT, EDGE).
    """
    ny, nx = blocked.shape
    c0 = int(math.floor((px - x0) / res))
    r0 = int(math.floor((py - y0) / res))
    for b in range(angles.shape[0]):
        dx = math.cos(angles[b])
        dy = math.sin(angles[b])
        sx = 1 if dx > 0 else (-1 if dx < 0 else 0)
        sy = 1 if dy > 0 else (-1 if dy < 0 else 0)
        col, row = c0, r0
        tx = _first_line(col, sx, x0, res, px, dx)
        ty = _first_line(row, sy, y0, res, py, dy)
        r = max_range
        out = MISS
        while True:
            if tx < ty:
                t = tx
                col += sx
                tx = _first_line(col, sx, x0, res, px, dx)
            elif ty < tx:
                t = ty
                row += sy
                ty = _first_line(row, sy, y0, res, py, dy)
            else:
                t = tx
                col += sx
                row += sy
                tx = _first_line(col, sx, x0, res, px, dx)
                ty = _first_line(row, sy, y0, res, py, dy)
            if t >= max_range:
                break
            if col < 0 or col >= nx or row < 0 or row >= ny:
                r = t
                out = EDGE
                break
            if blocked[row, col]:
                r = t
                out = HIT
                break
        ranges[b] = r
        outcome[b] = out


@njit(cache=True)
def integrate_beams(logodds, state, x0, y0, res, px, py, angles, ranges, outcome, l_free, l_occ,
                    l_min, l_max, th_free, th_obs):
    """Log-odds update of every cell the beams pass (free) or end in (occupied, on a HIT).

    A beam passes the cells it enters before ``ranges[b]``; on a HIT the cell just beyond
    ``ranges[b]`` (by 1e-6 of a cell) is the endpoint. ``state`` (0 unknown, 1 free,
    2 obstacle) follows the thresholds with hysteresis: a cell turns obstacle above
    ``th_obs`` and free below ``th_free``, and otherwise keeps its state. Returns the number
    of cells whose state changed. Beams with a negative range (dropped returns) are skipped.
    """
    ny, nx = state.shape
    c0 = int(math.floor((px - x0) / res))
    r0 = int(math.floor((py - y0) / res))
    changed = 0
    eps = 1e-6 * res
    for b in range(angles.shape[0]):
        rng = ranges[b]
        if rng < 0:
            continue
        dx = math.cos(angles[b])
        dy = math.sin(angles[b])
        sx = 1 if dx > 0 else (-1 if dx < 0 else 0)
        sy = 1 if dy > 0 else (-1 if dy < 0 else 0)
        hit = outcome[b] == HIT
        stop = rng + eps if hit else rng
        col, row = c0, r0
        tx = _first_line(col, sx, x0, res, px, dx)
        ty = _first_line(row, sy, y0, res, py, dy)
        t_in = 0.0
        while True:
            if col < 0 or col >= nx or row < 0 or row >= ny:
                break
            t_out = min(tx, ty)
            last = t_out >= stop
            if last and hit:
                v = logodds[row, col] + l_occ
            else:
                v = logodds[row, col] + l_free
            v = min(max(v, l_min), l_max)
            logodds[row, col] = v
            s = state[row, col]
            if v > th_obs:
                ns = 2
            elif v < th_free:
                ns = 1
            else:
                ns = s
            if ns != s:
                state[row, col] = ns
                changed += 1
            if last:
                break
            t_in = t_out
            if tx < ty:
                col += sx
                tx = _first_line(col, sx, x0, res, px, dx)
            elif ty < tx:
                row += sy
                ty = _first_line(row, sy, y0, res, py, dy)
            else:
                col += sx
                row += sy
                tx = _first_line(col, sx, x0, res, px, dx)
                ty = _first_line(row, sy, y0, res, py, dy)
            if t_in >= stop:
                break
    return changed
