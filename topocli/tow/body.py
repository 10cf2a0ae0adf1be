"""The payload as a rigid body resting on three supports: normal forces (eq. 5.1.7) and footprint.

Pure numpy and shapely over plain arrays; the scene model validates with these, and the
simulator and planner use them, so they live below both.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


def normal_forces(supports: np.ndarray, mass: float, gravity: float) -> np.ndarray:
    """Support normal forces from eq. 5.1.7.

    Parameters
    ----------
    supports
        (3, 2) support points in the body frame (origin at the centre of mass).
    mass, gravity
        Payload mass and gravitational acceleration.

    Returns
    -------
    numpy.ndarray
        The three normal forces lambda_n,i (negative entries mean the centre of mass is outside
        the support triangle).

    Examples
    --------
    >>> normal_forces(np.array([[1.0, 0.0], [-1.0, 1.0], [-1.0, -1.0]]), 1.0, 10.0).round(6).tolist()
    [5.0, 2.5, 2.5]
    """
    s = np.asarray(supports, dtype=float)
    M = np.array([np.ones(3), s[:, 1], s[:, 0]])
    return np.linalg.solve(M, np.array([mass * gravity, 0.0, 0.0]))


def footprint(supports: Sequence[Sequence[float]], anchors: Sequence[Sequence[float]],
              outline: Sequence[Sequence[float]] | None = None) -> list[tuple[float, float]]:
    """The payload footprint in the body frame: ``outline`` when given, else the convex hull of
    the supports and the cable anchors (slightly thickened when they are collinear).

    Examples
    --------
    >>> footprint([[1, 0], [-1, 1], [-1, -1]], [[1, 0]])
    [(-1.0, -1.0), (-1.0, 1.0), (1.0, 0.0)]
    """
    if outline is not None:
        return [(float(p[0]), float(p[1])) for p in outline]
    from shapely.geometry import MultiPoint  # shapely is imported lazily for start-up speed

    hull = MultiPoint([tuple(p) for p in supports] + [tuple(a) for a in anchors]).convex_hull
    if hull.geom_type != "Polygon":
        hull = hull.buffer(0.02).convex_hull
    return [(float(c[0]), float(c[1])) for c in list(hull.exterior.coords)[:-1]]
