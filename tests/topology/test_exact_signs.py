"""Exact signs and keys against Fractions: ``cross_sign`` (float signs, exact where the float
is not trusted) on random and collinear points; lateral keys (``d x p`` as an integer
over a power of two): equal values give equal keys, the sort keys order them."""

import math
from fractions import Fraction

import numpy as np
import pytest

from topocli.topology.exact import cross_sign, lateral_key, lateral_sort_keys
from topocli.topology.rays import RaySet


def test_lateral_keys_equal_the_fractions_and_order_them():
    rng = np.random.default_rng(3)
    dirs = [(0.0, 1.0), (1.0, 0.0), (math.cos(0.3), math.sin(0.3)), (-0.6, 0.8), (0.0, -1.0)]
    vals, keys = [], []
    for _ in range(4000):
        dx, dy = dirs[rng.integers(len(dirs))]
        x = float(rng.choice([rng.uniform(-100, 100), rng.integers(-50, 50) * 0.1, 0.0, 1e-300, 3e10]))
        y = float(rng.choice([rng.uniform(-100, 100), rng.integers(-50, 50) * 0.1, 0.0]))
        exact = Fraction(dx) * Fraction(y) - Fraction(dy) * Fraction(x)
        num, k = lateral_key(dx, dy, x, y)
        assert Fraction(num, 2 ** k) == exact
        vals.append(exact)
        keys.append((num, k))
    by_value: dict[Fraction, set] = {}
    for v, key in zip(vals, keys):
        by_value.setdefault(v, set()).add(key)
    assert all(len(s) == 1 for s in by_value.values())
    assert len(by_value) < len(vals), "no repeated value: the equality check proves little"
    sk = lateral_sort_keys(keys)
    assert [vals[i] for i in sorted(range(len(vals)), key=sk.__getitem__)] == sorted(vals)


def test_ray_order_is_the_exact_lateral_order():
    # 0.1 + 0.2 and 0.3 differ in the last bit: floats order them, rounding must not merge them.
    pts = np.array([[0.3, 0.0], [0.1 + 0.2, 1.0], [-2.0, 5.0], [7.5, -1.0]])
    rays = RaySet(pts, (0.0, 1.0))
    lat = [-Fraction(p[0]) for p in pts.tolist()]
    assert [lat[i] for i in rays._lateral_order] == sorted(lat)
    try:
        RaySet(np.array([[1.0, 0.0], [1.0, 3.0]]), (0.0, 1.0))
    except ValueError as e:
        assert "one line" in str(e)
    else:
        raise AssertionError("two rays on one line were accepted")


@pytest.mark.parametrize("n", [300, 5000])
def test_cross_signs_equal_the_fractions_including_collinear_points(n):
    rng = np.random.default_rng(0)
    zero = 0
    for t in range(24 if n < 1000 else 6):
        if t % 2:
            pts = [rng.integers(-20, 20, size=n) * 0.1 for _ in range(8)]   # decimal grid points
        else:
            pts = [rng.uniform(-5, 5, size=n) for _ in range(8)]
        if t % 3 == 0:
            # c on the line through a and b (up to rounding), d = a: the float value is noise.
            pts[4], pts[5] = pts[0] + (pts[0] - pts[2]) * 0.3, pts[1] + (pts[1] - pts[3]) * 0.3
            pts[6], pts[7] = pts[0], pts[1]
        got = cross_sign(*pts)
        for i in range(n):
            a = [Fraction(float(p[i])) for p in pts]
            v = (a[0] - a[2]) * (a[5] - a[7]) - (a[1] - a[3]) * (a[4] - a[6])
            assert got[i] == (v > 0) - (v < 0), (t, i)
            zero += v == 0
    assert zero > 20, "too few exactly collinear cases: the exact fallback is not exercised"
    # Broadcasting: a column against a row.
    out = cross_sign(0.0, 1.0, 0.0, 0.0, np.array([[1.0], [0.5]]), np.array([[1.0, 2.0, 3.0]]), 0.5, 0.5)
    assert out.tolist() == [[-1, -1, -1], [0, 0, 0]]
