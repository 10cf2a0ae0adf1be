"""The robots' occupancy map (4.3.1): log-odds per cell, thresholded into unknown/free/obstacle.

Every cell starts at probability 0.5 ('unknown'). Each beam lowers the log-odds of the
cells it passes and raises that of the cell it ends in; a cell becomes 'obstacle' above
``p_obs`` and 'free' below ``p_free`` and otherwise keeps its state (hysteresis, so that one
contradicting beam does not make a mapped cell unknown again).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from topocli.explore.raycast import integrate_beams

UNKNOWN, FREE, OBSTACLE = 0, 1, 2


def logit(p: float) -> float:
    """log(p / (1 - p))."""
    return math.log(p / (1.0 - p))


@dataclass(frozen=True)
class MapModel:
    """Inverse sensor model and thresholds (log-odds increments and clamping)."""

    l_free: float = -0.7
    l_occ: float = 0.85
    l_min: float = -4.0
    l_max: float = 4.0
    p_free: float = 0.35
    p_obs: float = 0.65

    @property
    def th_free(self) -> float:
        return logit(self.p_free)

    @property
    def th_obs(self) -> float:
        return logit(self.p_obs)


@dataclass
class OccupancyMap:
    """Log-odds and state per cell (row 0 at the bottom) on the world's grid."""

    shape: tuple[int, int]
    origin: tuple[float, float]
    resolution: float
    model: MapModel = field(default_factory=MapModel)
    logodds: np.ndarray = field(init=False)
    state: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        self.logodds = np.zeros(self.shape)
        self.state = np.zeros(self.shape, np.int8)

    def seed(self, known: np.ndarray, truth_blocked: np.ndarray) -> None:
        """Mark the initially known cells with their true state (saturated log-odds)."""
        m = self.model
        self.logodds[known] = np.where(truth_blocked[known], m.l_max, m.l_min)
        self.state[known] = np.where(truth_blocked[known], OBSTACLE, FREE)

    def integrate(self, x: float, y: float, angles: np.ndarray, ranges: np.ndarray,
                  outcome: np.ndarray) -> int:
        """Apply one scan taken at (x, y); returns how many cells changed state."""
        m = self.model
        return int(integrate_beams(self.logodds, self.state, self.origin[0], self.origin[1],
                                   self.resolution, x, y, angles, ranges, outcome, m.l_free, m.l_occ,
                                   m.l_min, m.l_max, m.th_free, m.th_obs))

    @property
    def known(self) -> np.ndarray:
        return self.state != UNKNOWN
