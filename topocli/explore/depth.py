"""Exact squared Euclidean depth of a region's cells (the candidate points' measure, 4.3.1).

The squared distance from each cell of a mask to the nearest cell outside it, the grid's
outside counting as outside the mask, in integers: the two-pass lower-envelope transform of
Felzenszwalb and Huttenlocher with exact rational comparisons. The same distances as
``scipy.ndimage.distance_transform_edt`` of the mask padded by one empty cell (squared; a
test checks it), several times faster on the explorer's map, where it runs every cycle.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def _column_pass(mask):
    """Per cell, the distance along its column to the nearest cell outside the mask (rows -1
    and ny count as outside)."""
    ny, nx = mask.shape
    g = np.empty((ny, nx), np.int64)
    for c in range(nx):
        d = 0
        for r in range(ny):
            d = d + 1 if mask[r, c] else 0
            g[r, c] = d
        d = 0
        for r in range(ny - 1, -1, -1):
            d = d + 1 if mask[r, c] else 0
            if d < g[r, c]:
                g[r, c] = d
    return g


@njit(cache=True)
def _row_pass(g):
    """Per cell, min over the row's columns q (and the outside columns -1 and nx, at 0) of
    (c - q)^2 + g[r, q]^2: the lower envelope of the parabolas, with each breakpoint kept as
    an exact fraction num / den (den > 0)."""
    ny, nx = g.shape
    m = nx + 2
    out = np.empty((ny, nx), np.int64)
    pos = np.empty(m, np.int64)        # the envelope's parabolas (their columns)
    fval = np.empty(m, np.int64)
    znum = np.empty(m + 1, np.int64)   # breakpoint k: where parabola k takes over (z[0] = -inf)
    zden = np.empty(m + 1, np.int64)
    for r in range(ny):
        k = -1
        for i in range(m):
            q = i - 1
            fq = 0 if (q < 0 or q >= nx) else g[r, q] * g[r, q]
            while True:
                if k < 0:
                    k = 0
                    pos[0], fval[0] = q, fq
                    break
                v, fv = pos[k], fval[k]
                num = (fq + q * q) - (fv + v * v)
                den = 2 * (q - v)
                # Parabola k is hidden when the intersection with q comes at or before z[k].
                if k > 0 and num * zden[k] <= znum[k] * den:
                    k -= 1
                    continue
                k += 1
                pos[k], fval[k] = q, fq
                znum[k], zden[k] = num, den
                break
        j = 0
        for c in range(nx):
            while j < k and znum[j + 1] <= c * zden[j + 1]:
                j += 1
            d = c - pos[j]
            out[r, c] = d * d + fval[j]
    return out


def squared_depth(mask: np.ndarray) -> np.ndarray:
    """Squared distance (in cells, int64) from every cell of ``mask`` to the nearest cell
    outside it or outside the grid; 0 outside the mask."""
    mask = np.ascontiguousarray(mask, dtype=np.bool_)
    if mask.size == 0:
        return np.zeros(mask.shape, np.int64)
    out = _row_pass(_column_pass(mask))
    out[~mask] = 0
    return out
