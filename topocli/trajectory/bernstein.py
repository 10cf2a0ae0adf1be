"""Bernstein (Bezier) basis on normalised time: evaluation, derivatives and cost matrices.

A segment of degree ``p`` and duration ``T`` is ``q(t) = sum_k P_k B_k^p(s)``, ``s = (t - t_j) / T``
with ``B_k^p(s) = C(p, k) s^k (1 - s)^(p - k)``. Its control points ``P_k`` bound it (convex-hull
property), so constraining every control point to a convex region keeps the whole segment in it.
The m-th time derivative is ``T^-m p!/(p-m)! sum_k (Delta^m P)_k B_k^(p-m)(s)``.
"""

from __future__ import annotations

from functools import lru_cache
from math import comb, factorial

import numpy as np


@lru_cache(maxsize=64)
def difference_matrix(p: int, m: int) -> np.ndarray:
    """The m-th forward-difference operator on ``p + 1`` control points.

    Parameters
    ----------
    p
        Degree (``p + 1`` control points).
    m
        Difference order, ``0 <= m <= p``.

    Returns
    -------
    numpy.ndarray
        ``(p + 1 - m, p + 1)`` matrix ``D`` with ``(D P)_k = sum_i (-1)^(m-i) C(m, i) P_(k+i)``.
    """
    if not 0 <= m <= p:
        raise ValueError(f"difference order {m} outside 0..{p}")
    D = np.zeros((p + 1 - m, p + 1))
    for k in range(p + 1 - m):
        for i in range(m + 1):
            D[k, k + i] = (-1) ** (m - i) * comb(m, i)
    D.setflags(write=False)
    return D


@lru_cache(maxsize=64)
def gram_matrix(n: int) -> np.ndarray:
    """Gram matrix ``G_ij = int_0^1 B_i^n(s) B_j^n(s) ds = C(n,i) C(n,j) / ((2n+1) C(2n, i+j))``."""
    i = np.arange(n + 1)
    G = np.array([[comb(n, a) * comb(n, b) / ((2 * n + 1) * comb(2 * n, a + b)) for b in i] for a in i])
    G.setflags(write=False)
    return G


def derivative_factor(p: int, m: int) -> float:
    """``p! / (p - m)!``, the constant in the m-th derivative of a degree-p Bezier curve."""
    return factorial(p) / factorial(p - m)


def cost_matrix(p: int, r: int, duration: float) -> np.ndarray:
    """Quadratic form of ``int_0^T ||d^r q/dt^r||^2 dt`` in one coordinate's control points.

    Parameters
    ----------
    p
        Degree of the segment.
    r
        Derivative order of the cost (2: minimum acceleration, 3: minimum jerk).
    duration
        Segment duration ``T > 0``.

    Returns
    -------
    numpy.ndarray
        Symmetric PSD ``(p + 1, p + 1)`` matrix ``Q`` with cost ``P^T Q P`` per coordinate.
    """
    if r > p:
        return np.zeros((p + 1, p + 1))
    D = difference_matrix(p, r)
    G = gram_matrix(p - r)
    c = derivative_factor(p, r)
    return (c * c) * duration ** (1 - 2 * r) * (D.T @ G @ D)


def basis(p: int, s: np.ndarray) -> np.ndarray:
    """Bernstein basis values: ``(len(s), p + 1)`` with entry ``B_k^p(s_i)``."""
    s = np.asarray(s, dtype=float).reshape(-1)
    k = np.arange(p + 1)
    binom = np.array([comb(p, int(a)) for a in k], dtype=float)
    with np.errstate(invalid="ignore"):
        out = binom[None, :] * s[:, None] ** k[None, :] * (1.0 - s[:, None]) ** (p - k)[None, :]
    return out


def evaluate(control: np.ndarray, duration: float, s: np.ndarray, m: int = 0) -> np.ndarray:
    """The m-th time derivative of a Bezier segment at normalised times ``s``.

    Parameters
    ----------
    control
        ``(p + 1, d)`` control points.
    duration
        Segment duration.
    s
        Normalised times in [0, 1].
    m
        Derivative order.

    Returns
    -------
    numpy.ndarray
        ``(len(s), d)`` values.
    """
    P = np.asarray(control, dtype=float)
    p = len(P) - 1
    if m > p:
        return np.zeros((len(np.atleast_1d(s)), P.shape[1]))
    dP = difference_matrix(p, m) @ P
    return derivative_factor(p, m) * duration ** (-m) * (basis(p - m, s) @ dP)


def end_derivative_rows(p: int, m: int, duration: float) -> tuple[np.ndarray, np.ndarray]:
    """Rows mapping control points to the m-th derivative at ``s = 0`` and at ``s = 1``.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        Two ``(p + 1,)`` vectors ``a0``, ``a1`` with ``q^(m)(0) = a0 @ P`` and ``q^(m)(T) = a1 @ P``.
    """
    D = difference_matrix(p, m)
    c = derivative_factor(p, m) * duration ** (-m)
    return c * D[0], c * D[-1]


def to_monomial(control: np.ndarray) -> np.ndarray:
    """Power-basis coefficients in normalised time: ``q(s) = sum_k a_k s^k``; ``(p + 1, d)``."""
    P = np.asarray(control, dtype=float)
    p = len(P) - 1
    M = np.zeros((p + 1, p + 1))
    for k in range(p + 1):  # B_k^p(s) = sum_{i>=k} C(p,i) C(i,k) (-1)^(i-k) s^i
        for i in range(k, p + 1):
            M[i, k] = comb(p, i) * comb(i, k) * (-1) ** (i - k)
    return M @ P
