"""Robot motion made of timed primitives: straight lines, timed waypoints, arcs, waits."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from topocli.tow.ground_model import ArcMotion, GotoMotion, LineMotion, Motion, WaitMotion


@dataclass(frozen=True)
class _Piece:
    t0: float
    t1: float
    start: np.ndarray
    kind: str
    velocity: np.ndarray  # line pieces
    center: np.ndarray  # arc pieces
    rate: float  # arc pieces, rad/s


class Trajectory:
    """A robot's position as a piecewise function of time.

    Parameters
    ----------
    start
        Position at t = 0.
    motion
        Primitives run one after the other; after the last one the robot stands still.
    """

    def __init__(self, start: Sequence[float], motion: Sequence[Motion]) -> None:
        p = np.asarray(start, dtype=float)
        t = 0.0
        zero = np.zeros(2)
        pieces: list[_Piece] = []
        for m in motion:
            t1 = t + m.duration
            if isinstance(m, LineMotion):
                v = np.asarray(m.velocity, dtype=float)
                pieces.append(_Piece(t, t1, p, "line", v, zero, 0.0))
                p = p + v * m.duration
            elif isinstance(m, GotoMotion):
                v = (np.asarray(m.to, dtype=float) - p) / m.duration
                pieces.append(_Piece(t, t1, p, "line", v, zero, 0.0))
                p = np.asarray(m.to, dtype=float)
            elif isinstance(m, ArcMotion):
                c = np.asarray(m.center, dtype=float)
                rate = m.angle / m.duration
                pieces.append(_Piece(t, t1, p, "arc", zero, c, rate))
                p = _rotate_about(p, c, m.angle)
            elif isinstance(m, WaitMotion):
                pieces.append(_Piece(t, t1, p, "line", zero, zero, 0.0))
            t = t1
        self.pieces = pieces
        self.end = p
        self.duration = t
        self.start = np.asarray(start, dtype=float)

    def position(self, t: float) -> np.ndarray:
        """Position at time ``t`` (clamped to the motion's time span)."""
        if t <= 0.0 or not self.pieces:
            return self.start.copy() if t <= 0.0 else self.end.copy()
        for pc in self.pieces:
            if t <= pc.t1:
                tau = t - pc.t0
                if pc.kind == "line":
                    return pc.start + pc.velocity * tau
                return _rotate_about(pc.start, pc.center, pc.rate * tau)
        return self.end.copy()

    def positions(self, times: np.ndarray) -> np.ndarray:
        """Positions at many times, shape (len(times), 2)."""
        return np.array([self.position(float(t)) for t in times]).reshape(-1, 2)


def _rotate_about(p: np.ndarray, c: np.ndarray, angle: float) -> np.ndarray:
    ca, sa = math.cos(angle), math.sin(angle)
    d = p - c
    return c + np.array([ca * d[0] - sa * d[1], sa * d[0] + ca * d[1]])
