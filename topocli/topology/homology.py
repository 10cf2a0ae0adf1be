"""H-signatures (thesis section 2.2.1): signed ray-crossing counts (eq. 2.2.4-2.2.5) and the
complex-analytic form (eq. 2.2.1), an independent computation.

Sign conventions: the ray form counts left-to-right crossings as +1 (the thesis's). On a
closed loop the complex form gives the winding numbers (counter-clockwise +1), and the ray
form gives their negatives: a counter-clockwise loop crosses an upward ray right to left.
"""

from __future__ import annotations

import numpy as np

from topocli.topology.homotopy import hurewicz
from topocli.topology.rays import RaySet


def h_signature_rays(points: np.ndarray, rays: RaySet) -> tuple[int, ...]:
    """H-signature of a polyline as signed ray-crossing counts (eq. 2.2.4)."""
    return hurewicz(rays.polyline_letters(points), rays.n)


def h_signature_complex(points: np.ndarray, ref_points: np.ndarray) -> np.ndarray:
    """H-signature of a polyline from the complex integral (eq. 2.2.1).

    For each straight segment a -> b the integral of dz / (z - zeta) is
    ln|b - zeta| - ln|a - zeta| + i * (the angle swept, in (-pi, pi)).

    Returns
    -------
    numpy.ndarray
        Complex vector, one entry per reference point; its real part is the swept angle
        over 2 pi (the winding number on a closed loop).
    """
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    z = pts[:, 0] + 1j * pts[:, 1]
    zeta = np.asarray(ref_points, dtype=float).reshape(-1, 2)
    zeta = zeta[:, 0] + 1j * zeta[:, 1]
    if len(z) < 2 or len(zeta) == 0:
        return np.zeros(len(zeta), dtype=complex)
    a = z[:-1, None] - zeta[None, :]
    b = z[1:, None] - zeta[None, :]
    ratio = b / a
    integral = (np.log(np.abs(b)) - np.log(np.abs(a))) + 1j * np.angle(ratio)
    return integral.sum(axis=0) / (2j * np.pi)


def winding_numbers(loop: np.ndarray, ref_points: np.ndarray) -> tuple[int, ...]:
    """Winding number of a closed polyline about each reference point (counter-clockwise +1)."""
    H = h_signature_complex(loop, ref_points)
    return tuple(int(round(v)) for v in H.real)
