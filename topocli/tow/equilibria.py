"""Equilibria of hanging payloads (section 5.2.5): n = 1 pendulum and the n = 2 four-bar linkage.

For n = 2 the robots q1, q2 are the ground pivots, the cables the cranks (angles theta, phi from
the horizontal) and the payload the coupler of length R; its midpoint traces the coupler curve.
Equilibria are the stationary points of the potential V = m g y_C on the curve f(theta, phi) = 0
(eq. 5.2.2), i.e. the horizontal tangents of the coupler curve (eq. 5.2.19-5.2.21), at most twelve.
They are found as the common roots of f and of g = V_theta f_phi - V_phi f_theta by Newton's
method from a dense grid of starts on the torus, and classified by the second derivative of V
along the curve (eq. 5.2.22, computed as the constrained Hessian of the Lagrangian, which does
not depend on the parametrisation); feasibility is the sign of the cable tensions of each
configuration.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from topocli.tow.aerial import kkt_multipliers

__all__ = ["Equilibrium", "four_bar_equilibria", "pendulum_equilibria", "coupler_curve"]


@dataclass
class Equilibrium:
    """One equilibrium configuration."""

    angles: tuple[float, ...]  # (theta, phi) crank angles for n = 2; (psi, theta) for n = 1
    anchors: np.ndarray
    com: np.ndarray
    potential: float
    second_derivative: float
    stable: bool
    tensions: np.ndarray
    feasible: bool


def _anchors(q: np.ndarray, l: float, th: np.ndarray, ph: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    p1 = q[0][:, None] + l * np.array([np.cos(th), np.sin(th)])
    p2 = q[1][:, None] + l * np.array([np.cos(ph), np.sin(ph)])
    return p1, p2


def _fg(q: np.ndarray, l: float, R: float, th: np.ndarray, ph: np.ndarray) -> tuple[np.ndarray, ...]:
    """f, g and the gradient of f (vectorised over angle arrays)."""
    p1, p2 = _anchors(q, l, th, ph)
    d = p1 - p2
    f = (d * d).sum(0) - R * R
    f_th = 2 * l * (-d[0] * np.sin(th) + d[1] * np.cos(th))
    f_ph = -2 * l * (-d[0] * np.sin(ph) + d[1] * np.cos(ph))
    v_th = 0.5 * l * np.cos(th)
    v_ph = 0.5 * l * np.cos(ph)
    g = v_th * f_ph - v_ph * f_th
    return f, g, f_th, f_ph


def _newton(q: np.ndarray, l: float, R: float, th: np.ndarray, ph: np.ndarray,
            iters: int = 40) -> tuple[np.ndarray, np.ndarray]:
    h = 1e-7
    for _ in range(iters):
        f, g, *_ = _fg(q, l, R, th, ph)
        f1, g1, *_ = _fg(q, l, R, th + h, ph)
        f2, g2, *_ = _fg(q, l, R, th, ph + h)
        a, b, c, d = (f1 - f) / h, (f2 - f) / h, (g1 - g) / h, (g2 - g) / h
        det = a * d - b * c
        det = np.where(np.abs(det) < 1e-14, 1e-14, det)
        dth = (d * f - b * g) / det
        dph = (-c * f + a * g) / det
        step = np.sqrt(dth ** 2 + dph ** 2)
        scale = np.minimum(1.0, 0.5 / np.maximum(step, 1e-300))
        th = th - scale * dth
        ph = ph - scale * dph
    return th, ph


def four_bar_equilibria(q: np.ndarray, l: float, R: float, mass: float = 1.0, gravity: float = 9.81,
                        grid: int = 48, tol: float = 1e-8) -> list[Equilibrium]:
    """All equilibria of the two-cable payload (ignoring tension signs), with stability and feasibility.

    Parameters
    ----------
    q
        (2, 2) robot positions (y vertical).
    l, R
        Cable length and payload length.
    mass, gravity
        Payload weight.
    grid
        Newton starts per angle (grid x grid on the torus).
    tol
        Residual below which a Newton limit counts as a root.

    Returns
    -------
    list of Equilibrium
        Sorted by potential energy.
    """
    q = np.asarray(q, dtype=float)
    a = np.linspace(-math.pi, math.pi, grid, endpoint=False) + math.pi / grid
    TH, PH = np.meshgrid(a, a)
    th, ph = _newton(q, l, R, TH.ravel(), PH.ravel())
    f, g, f_th, f_ph = _fg(q, l, R, th, ph)
    scale = l * max(l, R)
    ok = (np.abs(f) < tol * scale) & (np.abs(g) < tol * scale * l) & \
         (np.hypot(f_th, f_ph) > 1e-6 * scale)
    roots: list[tuple[float, float]] = []
    for t, p in zip(th[ok], ph[ok]):
        t, p = math.remainder(t, 2 * math.pi), math.remainder(p, 2 * math.pi)
        if all(math.hypot(math.remainder(t - t2, 2 * math.pi), math.remainder(p - p2, 2 * math.pi)) > 1e-5
               for t2, p2 in roots):
            roots.append((t, p))
    out = [_classify(q, l, R, mass, gravity, t, p) for t, p in roots]
    return sorted(out, key=lambda e: e.potential)


def _classify(q: np.ndarray, l: float, R: float, mass: float, gravity: float, t: float,
              p: float) -> Equilibrium:
    mg = mass * gravity
    th, ph = np.array([t]), np.array([p])
    _, _, f_th, f_ph = _fg(q, l, R, th, ph)
    grad_f = np.array([f_th[0], f_ph[0]])
    grad_v = 0.5 * mg * l * np.array([math.cos(t), math.cos(p)])
    lam = float(grad_v @ grad_f) / float(grad_f @ grad_f)
    hv = np.diag([-0.5 * mg * l * math.sin(t), -0.5 * mg * l * math.sin(p)])
    h = 1e-6
    _, _, a1, b1 = _fg(q, l, R, th + h, ph)
    _, _, a0, b0 = _fg(q, l, R, th - h, ph)
    _, _, a2, b2 = _fg(q, l, R, th, ph + h)
    _, _, a3, b3 = _fg(q, l, R, th, ph - h)
    hf = np.array([[(a1 - a0)[0], (a2 - a3)[0]], [(b1 - b0)[0], (b2 - b3)[0]]]) / (2 * h)
    hf = 0.5 * (hf + hf.T)
    tan = np.array([grad_f[1], -grad_f[0]]) / np.linalg.norm(grad_f)
    second = float(tan @ (hv - lam * hf) @ tan)
    p1, p2 = _anchors(q, l, th, ph)
    anchors = np.array([p1[:, 0], p2[:, 0]])
    com = anchors.mean(axis=0)
    tens, _, _ = kkt_multipliers(anchors, com, q, mass, gravity)
    return Equilibrium((t, p), anchors, com, mg * float(com[1]), second, second > 0, tens,
                       bool(np.all(tens >= -1e-9 * mg)))


def pendulum_equilibria(q: np.ndarray, l: float, r: float, mass: float = 1.0,
                        gravity: float = 9.81) -> list[Equilibrium]:
    """The four equilibria of the one-cable payload (eq. 5.2.17-5.2.18), with stability.

    Coordinates: cable angle psi and payload angle theta from the downward vertical, so
    c = q + l (sin psi, -cos psi) + r (sin theta, -cos theta) and V = m g c_y; the Hessian is
    diag(m g l cos psi, m g r cos theta) at an equilibrium (sin psi = sin theta = 0).
    """
    q = np.asarray(q, dtype=float).reshape(-1)
    mg = mass * gravity
    out = []
    for psi in (0.0, math.pi):
        for th in (0.0, math.pi):
            p = q + l * np.array([math.sin(psi), -math.cos(psi)])
            c = p + r * np.array([math.sin(th), -math.cos(th)])
            hess = np.array([mg * l * math.cos(psi), mg * r * math.cos(th)])
            tens, _, _ = kkt_multipliers(p[None, :], c, q[None, :], mass, gravity)
            out.append(Equilibrium((psi, th), p[None, :], c, mg * float(c[1]), float(hess.min()),
                                   bool(np.all(hess > 0)), tens, bool(np.all(tens >= -1e-9 * mg))))
    return sorted(out, key=lambda e: e.potential)


def coupler_curve(q: np.ndarray, l: float, R: float, samples: int = 720) -> list[np.ndarray]:
    """Points of the coupler curve (payload midpoint), one array per assembly branch.

    For each crank angle theta the other crank angle phi solves f = 0 in closed form
    (a cos phi + b sin phi = c), giving up to two branches; the same is done with the cranks'
    roles swapped so that the pieces also cover the curve near the first crank's turning points.
    Points where no assembly exists are NaN.
    """
    q = np.asarray(q, dtype=float)
    th = np.linspace(-math.pi, math.pi, samples)
    branches = []
    for qa, qb in ((q[0], q[1]), (q[1], q[0])):
        p1 = qa[:, None] + l * np.array([np.cos(th), np.sin(th)])
        w = p1 - qb[:, None]  # need |w - l e(phi)| = R
        nw = np.linalg.norm(w, axis=0)
        cosb = (nw ** 2 + l * l - R * R) / (2 * l * np.maximum(nw, 1e-12))
        valid = np.abs(cosb) <= 1
        base = np.arctan2(w[1], w[0])
        beta = np.arccos(np.clip(cosb, -1, 1))
        for sign in (1, -1):
            ph = base + sign * beta
            p2 = qb[:, None] + l * np.array([np.cos(ph), np.sin(ph)])
            mid = 0.5 * (p1 + p2)
            branches.append(np.where(valid, mid, np.nan).T)
    return branches
