"""Exact signs of the small determinants the ray tests need.

A float evaluation is trusted when it is far from zero relative to the magnitudes of its
inputs (a relative bound, so nothing depends on the scene's scale); otherwise the sign is
recomputed exactly with rationals made from the same floats.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from numba import njit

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
    arrays = [np.asarray(v, dtype=float) for v in (ax, ay, bx, by, cx, cy, dx, dy)]
    shape = np.broadcast_shapes(*(a.shape for a in arrays))
    flat = [_flat(a, shape) for a in arrays]
    sign = _float_signs(*flat)
    unsure = np.flatnonzero(sign == 2)
    for i in unsure.tolist():
        sign[i] = _exact_cross_sign(*(float(a[i]) for a in flat))
    return sign.reshape(shape)


def _flat(a: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    """``a`` broadcast to ``shape`` and flattened, as a writeable C-contiguous array (the one
    layout the kernel is compiled for; arrays of the full shape are not copied)."""
    f = (a if a.shape == shape else np.broadcast_to(a, shape)).reshape(-1)
    return f if f.flags.c_contiguous and f.flags.writeable else np.array(f)


@njit(cache=True)
def _float_signs(ax, ay, bx, by, cx, cy, dx, dy):
    """The float sign of (a - b) x (c - d) per entry where it is trusted (its magnitude above
    the relative bound), else 2 (the caller decides those exactly)."""
    n = ax.shape[0]
    out = np.empty(n, np.int8)
    for i in range(n):
        u, v = ax[i] - bx[i], ay[i] - by[i]
        s, t = cx[i] - dx[i], cy[i] - dy[i]
        value = u * t - v * s
        bound = _REL_BOUND * ((abs(ax[i]) + abs(bx[i])) * (abs(cy[i]) + abs(dy[i]))
                              + (abs(ay[i]) + abs(by[i])) * (abs(cx[i]) + abs(dx[i])))
        if abs(value) <= bound:
            out[i] = 2
        elif value > 0:
            out[i] = 1
        else:
            out[i] = -1
    return out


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
