"""Team frames: the thesis works the team at the bottom of the field (its baskets at -y) and
rotates the coordinates for the others (6.6.1). A frame is a number of quarter turns."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Side of the field a team works from -> quarter turns (counter-clockwise) taking the world
#: into the team's frame, so that the side becomes the frame's bottom.
SIDES = {"bottom": 0, "right": 3, "top": 2, "left": 1}


@dataclass(frozen=True)
class Frame:
    """World <-> team frame by ``turns`` quarter turns counter-clockwise (exact for axis boxes)."""

    turns: int

    def to_frame(self, xy: np.ndarray) -> np.ndarray:
        """World points (..., 2) in the team's frame."""
        p = np.asarray(xy, dtype=float)
        x, y = p[..., 0], p[..., 1]
        for _ in range(self.turns % 4):
            x, y = -y, x
        return np.stack([x, y], axis=-1) + 0.0  # no -0.0 in plan.json

    def to_world(self, xy: np.ndarray) -> np.ndarray:
        """Frame points (..., 2) in world coordinates."""
        p = np.asarray(xy, dtype=float)
        x, y = p[..., 0], p[..., 1]
        for _ in range(self.turns % 4):
            x, y = y, -x
        return np.stack([x, y], axis=-1) + 0.0  # no -0.0 in plan.json

    def rect_to_frame(self, rect: tuple[float, float, float, float]) -> tuple[float, float, float, float]:
        """An axis-aligned world box (xmin, ymin, xmax, ymax) in the frame."""
        c = self.to_frame(np.array([[rect[0], rect[1]], [rect[2], rect[3]]]))
        return (float(c[:, 0].min()), float(c[:, 1].min()), float(c[:, 0].max()), float(c[:, 1].max()))

    def rect_to_world(self, rect: tuple[float, float, float, float]) -> tuple[float, float, float, float]:
        """An axis-aligned frame box in world coordinates."""
        c = self.to_world(np.array([[rect[0], rect[1]], [rect[2], rect[3]]]))
        return (float(c[:, 0].min()), float(c[:, 1].min()), float(c[:, 0].max()), float(c[:, 1].max()))

    @property
    def up(self) -> tuple[float, float]:
        """The frame's +y in world coordinates (the reference rays' direction)."""
        d = self.to_world(np.array([0.0, 1.0]))
        return (float(d[0]), float(d[1]))


def side_of(point: tuple[float, float], box: tuple[float, float, float, float]) -> str:
    """The side of ``box`` that ``point`` lies beyond most (by distance from the box's centre,
    scaled by its half sides); ties go to the first of bottom, right, top, left."""
    cx, cy = (box[0] + box[2]) / 2, (box[1] + box[3]) / 2
    hx, hy = max((box[2] - box[0]) / 2, 1e-12), max((box[3] - box[1]) / 2, 1e-12)
    u, v = (point[0] - cx) / hx, (point[1] - cy) / hy
    scores = {"bottom": -v, "right": u, "top": v, "left": -u}
    return max(SIDES, key=lambda s: scores[s])
