"""The ground-towing scene (section 5.1.1): payload, support points, robots, cables, motion.

Body-frame coordinates are relative to the payload's centre of mass (the origin of the
body frame in eq. 5.1.7); angles are radians; lengths metres; times seconds.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal, Union

import numpy as np
from pydantic import Field, model_validator

from topocli.tow._base import Point, Pose, Strict
from topocli.tow.body import footprint, normal_forces
from topocli.tow.scene import check_scene_obstacles
from topocli.world.model import Finite, Obstacle


class Payload(Strict):
    """A planar payload resting on three frictional support points."""

    pose: Pose = Field((0.0, 0.0, 0.0), description="initial X, Y, theta in the world frame")
    mass: Finite = Field(1.0, gt=0, description="kg")
    mu: Finite = Field(0.5, gt=0, description="Coulomb friction coefficient at the supports")
    gravity: Finite = Field(9.81, gt=0)
    supports: list[Point] = Field(..., min_length=3, max_length=3,
                                  description="three non-collinear support points, body frame")
    outline: list[Point] | None = Field(
        None, min_length=3, description="footprint polygon, body frame (default: hull of the "
        "supports and anchors)")

    @model_validator(mode="after")
    def _supports_carry_weight(self) -> "Payload":
        s = np.asarray(self.supports, dtype=float)
        area2 = (s[1, 0] - s[0, 0]) * (s[2, 1] - s[0, 1]) - (s[1, 1] - s[0, 1]) * (s[2, 0] - s[0, 0])
        scale = max(1e-9, float(np.max(np.abs(s))) ** 2)
        if abs(area2) < 1e-9 * scale:
            raise ValueError("the three support points are collinear, so eq. 5.1.7 has no unique "
                             "normal forces; move one of them off the line")
        lam = normal_forces(s, self.mass, self.gravity)
        if np.any(lam < -1e-12):
            raise ValueError("the centre of mass (body origin) lies outside the support triangle, "
                             f"so some normal force is negative ({np.round(lam, 4).tolist()}); "
                             "give support points around the origin")
        return self


class LineMotion(Strict):
    """Straight line at constant velocity (the stable primitive of Theorem 5.1.1)."""

    kind: Literal["line"] = "line"
    velocity: Point = Field(..., description="world-frame velocity, m/s")
    duration: Finite = Field(..., gt=0)


class GotoMotion(Strict):
    """Straight line to a point at constant speed (a timed waypoint)."""

    kind: Literal["goto"] = "goto"
    to: Point
    duration: Finite = Field(..., gt=0)


class ArcMotion(Strict):
    """Rotation about a fixed point by a signed angle (radians, counter-clockwise positive)."""

    kind: Literal["arc"] = "arc"
    center: Point
    angle: Finite
    duration: Finite = Field(..., gt=0)


class WaitMotion(Strict):
    """Stand still."""

    kind: Literal["wait"] = "wait"
    duration: Finite = Field(..., gt=0)


Motion = Annotated[Union[LineMotion, GotoMotion, ArcMotion, WaitMotion], Field(discriminator="kind")]


class GroundRobot(Strict):
    """A towing robot and its inextensible cable."""

    id: str = "robot"
    anchor: Point = Field(..., description="cable attachment point P_j on the payload, body frame")
    cable_length: Finite = Field(..., gt=0)
    start: Point | None = Field(
        None, description="world position R_j at t=0; default: cable taut along the line from the "
        "centre of mass through the anchor")
    motion: list[Motion] = Field(default_factory=list, description="primitives, run in order")


class Simulation(Strict):
    """Time stepping of the quasi-static model."""

    dt: Finite = Field(0.02, gt=0, le=1.0)
    duration: Finite | None = Field(None, gt=0, description="default: the longest robot motion")
    record_every: int = Field(1, ge=1, description="keep every k-th step in the result")
    max_steps: int = Field(20_000, ge=1, description="time steps all simulations of a run may take together; "
                           "a longer run ends with status truncated (700-1400 steps/s here)")


class Goal(Strict):
    """A goal pose for `tow ground --goal` planning."""

    pose: Pose
    tolerance_xy: Finite = Field(0.05, gt=0)
    tolerance_theta: Finite = Field(0.05, gt=0, description="radians")
    speed: Finite = Field(0.3, gt=0, description="robot speed along the planned lines, m/s")
    clearance: Finite = Field(0.05, ge=0, description="extra distance kept from obstacles")


class GroundScene(Strict):
    """A ground-towing scene file."""

    name: str = "tow-ground"
    payload: Payload
    robots: list[GroundRobot] = Field(..., min_length=1, max_length=3)
    simulation: Simulation = Field(default_factory=Simulation)
    goal: Goal | None = None
    obstacles: list[Obstacle] = Field(default_factory=list)

    @model_validator(mode="after")
    def _cables_reach(self) -> "GroundScene":
        check_scene_obstacles(self.obstacles)  # InputError: the world package's geometry validator
        ids = [r.id for r in self.robots]
        if len(set(ids)) != len(ids):
            raise ValueError(f"robot ids must be unique, got {ids}")
        x, y, th = self.payload.pose
        c, s = math.cos(th), math.sin(th)
        from shapely.geometry import Point as _P  # shapely: lazily, for start-up speed
        from shapely.geometry import Polygon

        body = Polygon(footprint(self.payload.supports, [r.anchor for r in self.robots], self.payload.outline))
        for j, r in enumerate(self.robots):
            if r.start is None:
                continue
            bx = c * (r.start[0] - x) + s * (r.start[1] - y)
            by = -s * (r.start[0] - x) + c * (r.start[1] - y)
            if body.buffer(-1e-9).contains(_P(bx, by)):
                raise ValueError(f"robots[{j}] ({r.id}) starts inside the payload's footprint: a "
                                 "cable can only pull, so the robot would have to push; start it "
                                 "outside the payload")
            px = x + c * r.anchor[0] - s * r.anchor[1]
            py = y + s * r.anchor[0] + c * r.anchor[1]
            d = math.hypot(r.start[0] - px, r.start[1] - py)
            if d > r.cable_length * (1 + 1e-6) + 1e-9:
                raise ValueError(
                    f"robots[{j}] ({r.id}): cable_length {r.cable_length:g} is shorter than the "
                    f"distance {d:.4g} from its start to its anchor; lengthen the cable or move "
                    "the start closer")
        return self


class GroundRequest(Strict):
    """Options of `tow ground` (the CLI flags map one to one; None keeps the scene's value)."""

    goal: Pose | None = Field(None, description="plan to this payload pose (overrides the scene's goal)")
    tolerance: Finite | None = Field(None, gt=0, description="goal position tolerance (m)")
    dt: Finite | None = Field(None, gt=0, le=1.0, description="time step (overrides the scene's)")
    max_steps: int | None = Field(None, ge=1, description="time steps all simulations may take together "
                                  "(default: the scene's simulation.max_steps)")
