"""The planar laser: range, field of view, beam count, and optional noise."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from topocli.explore.raycast import HIT, cast_beams


@dataclass(frozen=True)
class Laser:
    """A 2-D lidar. Defaults are those of a Hokuyo URG-04LX (5.6 m, 240 degrees, 682 beams).

    Parameters
    ----------
    range
        Maximum range in metres.
    fov
        Field of view in degrees, centred on the robot's heading (360: all around).
    beams
        Number of beams spread evenly over the field of view.
    range_noise
        Standard deviation (m) of Gaussian noise on the range of returns that hit something.
    miss_rate
        Probability that a beam returns nothing (the scan then has no reading for it).
    """

    range: float = 5.6
    fov: float = 240.0
    beams: int = 682
    range_noise: float = 0.0
    miss_rate: float = 0.0

    def angles(self, heading: float) -> np.ndarray:
        """World-frame angle of every beam for a robot facing ``heading`` (radians)."""
        if self.fov >= 360.0:
            return heading + np.arange(self.beams) * (2.0 * math.pi / self.beams)
        half = math.radians(self.fov) / 2.0
        return heading + np.linspace(-half, half, self.beams)

    @property
    def noisy(self) -> bool:
        return self.range_noise > 0 or self.miss_rate > 0

    def scan(self, blocked: np.ndarray, origin: tuple[float, float], res: float,
             pose: tuple[float, float, float], rng: np.random.Generator | None = None
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """One scan from ``pose`` (x, y, heading) against the true blocked cells.

        Returns
        -------
        angles, ranges, outcome
            Per beam: its angle, the measured range (-1 for a dropped return) and the outcome
            (``raycast.MISS``, ``HIT`` or ``EDGE``).
        """
        angles = self.angles(pose[2])
        ranges = np.empty(len(angles))
        outcome = np.empty(len(angles), np.int8)
        cast_beams(blocked, origin[0], origin[1], res, pose[0], pose[1], angles, self.range, ranges,
                   outcome)
        if self.noisy and rng is not None:
            noise = rng.normal(0.0, self.range_noise, len(angles)) if self.range_noise > 0 else 0.0
            drop = rng.random(len(angles)) < self.miss_rate if self.miss_rate > 0 else None
            hit = outcome == HIT
            ranges = np.where(hit, np.clip(ranges + noise, 0.0, self.range), ranges)
            if drop is not None:
                ranges[drop] = -1.0
        return angles, ranges, outcome
