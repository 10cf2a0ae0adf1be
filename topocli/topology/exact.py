"""Exact signs of the small determinants the ray tests need.

A float evaluation is trusted when it is far from zero relative to the magnitudes of its
inputs (a relative bound, so nothing depends on the scene's scale); otherwise the sign is
recomputed exactly with rationals made from the same floats.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

# A generous multiple of the float64 unit roundoff for a 2x2 determinant of differences.
_REL_BOUND = 16 * np.finfo(float).eps


def _exact_cross_sign(ax: float, ay: float, bx: float, by: float, cx: float, cy: float,
                      dx: float, dy: float) -> int:
    """Exact sign of (a - b) x (c - d) = (ax-bx)(cy-dy) - (ay-by)(cx-dx).

    Every float is an integer over a power of two; over their common denominator the whole
    expression is an integer polynomial, evaluated exactly with Python ints (much faster than
    Fraction, which normalises after every operation).
    """
    ratios = [float(v).as_integer_ratio() for v in (ax, ay, bx, by, cx, cy, dx, dy)]
    den = max(d for _, d in ratios)
    n = [num * (den // d) for num, d in ratios]
    v = (n[0] - n[2]) * (n[5] - n[7]) - (n[1] - n[3]) * (n[4] - n[6])
    return (v > 0) - (v < 0)


def cross_sign(ax, ay, bx, by, cx, cy, dx, dy) -> np.ndarray:
    """Vectorised exact sign of the cross product (a - b) x (c - d).

    All arguments broadcast against each other; the result is an int8 array of -1, 0, 1.
    """
    args = [np.asarray(v, dtype=float) for v in (ax, ay, bx, by, cx, cy, dx, dy)]
    ax, ay, bx, by, cx, cy, dx, dy = args
    # numpy broadcasts the float filter itself; only the (rare) unsure entries need the
    # arguments broadcast to the result's shape, to be indexed one by one.
    value = (ax - bx) * (cy - dy) - (ay - by) * (cx - dx)
    bound = _REL_BOUND * ((np.abs(ax) + np.abs(bx)) * (np.abs(cy) + np.abs(dy))
                          + (np.abs(ay) + np.abs(by)) * (np.abs(cx) + np.abs(dx)))
    shape = np.shape(value)
    sign = np.atleast_1d(np.sign(value).astype(np.int8))
    unsure = np.nonzero(np.atleast_1d(np.abs(value) <= bound))
    if len(unsure[0]):
        full = [np.atleast_1d(a) for a in np.broadcast_arrays(*args)]
        for idx in zip(*unsure):
            sign[idx] = _exact_cross_sign(*(float(a[idx]) for a in full))
    return sign.reshape(shape)


@lru_cache(maxsize=1 << 16)
def lateral_key(dx: float, dy: float, x: float, y: float) -> tuple[int, int]:
    """The exact value of ``dx * y - dy * x`` as ``(numerator, k)`` meaning ``numerator / 2**k``,
    in lowest terms (so equal values give equal keys; ``lateral_sort_keys`` orders them).

    Every float is an integer over a power of two, so the value is one too, computed with
    Python ints (several times faster than ``fractions.Fraction``, which the key replaces);
    cached, as the explorer asks for the same reference points at every planning cycle.
    """
    (a, da), (b, db) = float(dx).as_integer_ratio(), float(y).as_integer_ratio()
    (c, dc), (d, dd) = float(dy).as_integer_ratio(), float(x).as_integer_ratio()
    k1, k2 = (da * db).bit_length() - 1, (dc * dd).bit_length() - 1
    k = max(k1, k2)
    num = (a * b << (k - k1)) - (c * d << (k - k2))
    if num == 0:
        return 0, 0
    tz = min((num & -num).bit_length() - 1, k)
    return num >> tz, k - tz


def lateral_sort_keys(keys: list[tuple[int, int]]) -> list[int]:
    """Integers ordered as the exact values of ``lateral_key`` results (one common denominator)."""
    k = max((e for _, e in keys), default=0)
    return [n << (k - e) for n, e in keys]
