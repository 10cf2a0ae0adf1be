"""Plain-data description of the simulated system and its initial state.

``Scene`` holds everything constant over a run (segment lengths and masses, robot and disk
properties, drag constants, the workspace box); ``chain_from_polyline`` turns a world's cable
polyline into the chain's generalised coordinates.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from topocli.dynamics.drag import SEAWATER_MU, stokes_coefficients


@dataclass(frozen=True)
class Scene:
    """Constant parameters of one simulation (SI units).

    Attributes
    ----------
    L, m
        Segment lengths and masses (n,).
    m_left, m_right
        Robot masses at the cable's ends.
    r_end
        Robot radius.
    radii, m_obj
        Disk radii and masses (N,).
    c_v, c_s
        Drag per unit length along / across a segment (N s / m^2).
    mu
        Fluid viscosity for the disks' Stokes drag.
    bounds
        ``[xmin, ymin, xmax, ymax]``.
    delta
        Contact threshold (distances below it enter the LCP).
    """

    L: np.ndarray
    m: np.ndarray
    m_left: float
    m_right: float
    r_end: float
    radii: np.ndarray
    m_obj: np.ndarray
    c_v: float
    c_s: float
    mu: float = SEAWATER_MU
    bounds: np.ndarray = field(default_factory=lambda: np.array([-1e12, -1e12, 1e12, 1e12]))
    delta: float = 0.05

    @property
    def n(self) -> int:
        return len(self.L)

    @property
    def n_obj(self) -> int:
        return len(self.radii)

    @property
    def dof(self) -> int:
        return self.n + 2 + 2 * self.n_obj

    @property
    def c_obj(self) -> np.ndarray:
        return stokes_coefficients(self.radii, self.mu)

    def objects(self, q: np.ndarray) -> np.ndarray:
        """Disk centres (N, 2) from q."""
        n, no = self.n, self.n_obj
        return np.stack([q[n + 2:n + 2 + no], q[n + 2 + no:n + 2 + 2 * no]], axis=1)


def resample_polyline(points: np.ndarray, n: int) -> np.ndarray:
    """``n + 1`` points at equal arc length along a polyline (its two ends included)."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    seg = np.hypot(*np.diff(pts, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    t = np.linspace(0.0, s[-1], n + 1)
    return np.stack([np.interp(t, s, pts[:, 0]), np.interp(t, s, pts[:, 1])], axis=1)


def chain_from_polyline(points: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Joints of an n-segment chain laid along a polyline: ``(w0 + angles, lengths)``.

    The joints are at equal arc length along the polyline; the segment lengths are the chords
    between them (so the joints lie exactly on the polyline, and the total length is at most
    the polyline's).
    """
    w = resample_polyline(points, n)
    d = np.diff(w, axis=0)
    L = np.hypot(d[:, 0], d[:, 1])
    theta = np.arctan2(d[:, 1], d[:, 0])
    return np.concatenate([w[0], theta]), L


def pack_state(chain_q: np.ndarray, centres: np.ndarray) -> np.ndarray:
    """Full q from the chain part ``[x_L, y_L, theta...]`` and the disk centres (N, 2)."""
    c = np.asarray(centres, dtype=float).reshape(-1, 2)
    return np.concatenate([chain_q, c[:, 0], c[:, 1]])
