"""Laser beams: the simulator's walk and the verifier's sweep against brute-force clipping."""

from __future__ import annotations

import math

import numpy as np
import pytest

from topocli.explore.raycast import EDGE, HIT, MISS, cast_beams, integrate_beams
from topocli.explore.replay import replay_scan


def brute_cells(x0, y0, res, shape, px, py, angle, length):
    """(t_enter, t_exit, row, col) of every cell whose open interior the segment crosses,
    sorted by t_enter: Liang-Barsky clipping against every cell."""
    ny, nx = shape
    dx, dy = math.cos(angle), math.sin(angle)
    cols, rows = np.meshgrid(np.arange(nx), np.arange(ny))
    lo_x, lo_y = x0 + cols * res, y0 + rows * res
    t_lo = np.full(cols.shape, 0.0)
    t_hi = np.full(cols.shape, length)
    for p, d, lo in ((px, dx, lo_x), (py, dy, lo_y)):
        if d == 0:
            inside = (p > lo) & (p < lo + res)
            t_hi = np.where(inside, t_hi, -1.0)
        else:
            a, b = (lo - p) / d, (lo + res - p) / d
            t_lo = np.maximum(t_lo, np.minimum(a, b))
            t_hi = np.minimum(t_hi, np.maximum(a, b))
    crossed = t_lo < t_hi
    idx = np.nonzero(crossed)
    order = np.argsort(t_lo[idx])
    return [(t_lo[idx][k], t_hi[idx][k], idx[0][k], idx[1][k]) for k in order]


def brute_range(blocked, x0, y0, res, px, py, angle, max_range):
    cells = brute_cells(x0, y0, res, blocked.shape, px, py, angle, max_range)
    for t_in, _, r, c in cells:
        if blocked[r, c]:
            return t_in, HIT
    # Where the ray leaves the grid rectangle, if before max_range.
    ny, nx = blocked.shape
    dx, dy = math.cos(angle), math.sin(angle)
    t_out = max_range
    for p, d, lo, hi in ((px, dx, x0, x0 + nx * res), (py, dy, y0, y0 + ny * res)):
        if d > 0:
            t_out = min(t_out, (hi - p) / d)
        elif d < 0:
            t_out = min(t_out, (lo - p) / d)
    return (t_out, EDGE) if t_out < max_range else (max_range, MISS)


@pytest.fixture()
def scene():
    rng = np.random.default_rng(7)
    blocked = rng.random((23, 31)) < 0.12
    x0, y0, res = -1.3, 0.4, 0.25
    free = np.argwhere(~blocked)
    return rng, blocked, x0, y0, res, free


def test_ranges_match_brute_force(scene):
    rng, blocked, x0, y0, res, free = scene
    for _ in range(12):
        r, c = free[rng.integers(len(free))]
        px, py = x0 + (c + rng.random()) * res, y0 + (r + rng.random()) * res
        angles = rng.uniform(-math.pi, math.pi, 64)
        max_range = rng.uniform(0.5, 6.0)
        ranges = np.empty(64)
        outcome = np.empty(64, np.int8)
        cast_beams(blocked, x0, y0, res, px, py, angles, max_range, ranges, outcome)
        logodds = np.zeros(blocked.shape)
        state = np.zeros(blocked.shape, np.int8)
        tr = np.empty(64)
        to = np.empty(64, np.int8)
        replay_scan(blocked, logodds, state, x0, y0, res, px, py, angles, max_range, ranges,
                    outcome, tr, to, -0.7, 0.85, -4.0, 4.0, -0.6, 0.6, False)
        for b, a in enumerate(angles):
            want_r, want_o = brute_range(blocked, x0, y0, res, px, py, a, max_range)
            assert outcome[b] == want_o and to[b] == want_o
            assert ranges[b] == pytest.approx(want_r, abs=1e-9)
            assert tr[b] == pytest.approx(want_r, abs=1e-9)


def test_map_update_matches_brute_force_cells(scene):
    """Free updates on every cell crossed before the hit, one occupied update on the hit cell;
    the walk and the sweep produce the same map."""
    rng, blocked, x0, y0, res, free = scene
    lo_w = np.zeros(blocked.shape)
    st_w = np.zeros(blocked.shape, np.int8)
    lo_s = np.zeros(blocked.shape)
    st_s = np.zeros(blocked.shape, np.int8)
    expected = np.zeros(blocked.shape)
    for _ in range(8):
        r, c = free[rng.integers(len(free))]
        px, py = x0 + (c + rng.random()) * res, y0 + (r + rng.random()) * res
        angles = rng.uniform(-math.pi, math.pi, 40)
        ranges = np.empty(40)
        outcome = np.empty(40, np.int8)
        cast_beams(blocked, x0, y0, res, px, py, angles, 4.0, ranges, outcome)
        ranges[::7] = -1.0  # dropped returns change nothing
        integrate_beams(lo_w, st_w, x0, y0, res, px, py, angles, ranges, outcome, -0.7, 0.85,
                        -100.0, 100.0, -0.6, 0.6)
        tr = np.empty(40)
        to = np.empty(40, np.int8)
        replay_scan(blocked, lo_s, st_s, x0, y0, res, px, py, angles, 4.0, ranges, outcome, tr, to,
                    -0.7, 0.85, -100.0, 100.0, -0.6, 0.6, False)
        for b, a in enumerate(angles):
            if ranges[b] < 0:
                continue
            cells = brute_cells(x0, y0, res, blocked.shape, px, py, a, ranges[b] + 1e-6 * res)
            for k, (_, _, rr, cc) in enumerate(cells):
                last = k == len(cells) - 1
                expected[rr, cc] += 0.85 if (last and outcome[b] == HIT) else -0.7
    np.testing.assert_allclose(lo_w, expected, atol=1e-9)
    np.testing.assert_array_equal(lo_w, lo_s)
    np.testing.assert_array_equal(st_w, st_s)
    assert (st_w[blocked] != 1).all() and (st_w[~blocked] != 2).all()
    assert (st_w == 2).sum() > 5 and (st_w == 1).sum() > 50
