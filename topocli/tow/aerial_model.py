"""The aerial-payload scene (section 5.2): n = 1, 2 (planar, vertical axis y) or 3 (3-D, axis z).

Direct problem: give ``robots`` (positions q_i). Inverse problem: give a payload ``pose`` or a
``path`` of poses. Planar poses are ``[x, y, theta]`` (centre of mass and tilt); 3-D poses are
``[x, y, z, roll, pitch, yaw]`` (centre of the anchor triangle and Z-Y-X Euler angles).
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from pydantic import Field, model_validator

from topocli.tow._base import Strict
from topocli.world.model import Finite


class AerialPayload(Strict):
    """The suspended payload."""

    mass: Finite = Field(1.0, gt=0)
    gravity: Finite = Field(9.81, gt=0)
    size: Finite = Field(1.0, gt=0, description="R: distance between anchor points (n = 2) or edge "
                        "of the equilateral anchor triangle (n = 3)")
    com_offset: Finite = Field(0.2, gt=0, description="r: anchor to centre of mass distance (n = 1)")


class AerialScene(Strict):
    """An aerial-payload scene file."""

    name: str = "tow-aerial"
    n: Literal[1, 2, 3] = Field(..., description="number of aerial robots / cables")
    cable_length: Finite = Field(..., gt=0, description="l, the same for every cable")
    payload: AerialPayload = Field(default_factory=AerialPayload)
    robots: list[list[Finite]] | None = Field(None, description="direct problem: robot positions q_i")
    pose: list[Finite] | None = Field(None, description="inverse problem: desired payload pose")
    path: list[list[Finite]] | None = Field(None, description="inverse problem: payload poses")
    spread: Finite = Field(0.3, ge=0, description="inverse problem: internal payload tension per "
                          "anchor pair as a fraction of m g (0 = cables meet above the payload)")

    @property
    def dim(self) -> int:
        """Spatial dimension (2 for n <= 2, 3 for n = 3)."""
        return 3 if self.n == 3 else 2

    @model_validator(mode="after")
    def _consistent(self) -> "AerialScene":
        given = [k for k in ("robots", "pose", "path") if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError("give exactly one of robots (direct problem), pose or path (inverse "
                             f"problem); got {given or 'none'}")
        d, pose_len = self.dim, (6 if self.n == 3 else 3)
        if self.robots is not None:
            if len(self.robots) != self.n:
                raise ValueError(f"n = {self.n} needs {self.n} robot positions, got {len(self.robots)}")
            for i, q in enumerate(self.robots):
                if len(q) != d:
                    raise ValueError(f"robots[{i}] needs {d} coordinates, got {len(q)}")
            q = np.asarray(self.robots, dtype=float)
            reach = 2 * self.cable_length + self.payload.size
            for i in range(self.n):
                for j in range(i + 1, self.n):
                    dist = float(np.linalg.norm(q[i] - q[j]))
                    if dist > reach:
                        raise ValueError(
                            f"robots {i} and {j} are {dist:.4g} apart but two cables of length "
                            f"{self.cable_length:g} and the payload span only {reach:.4g}: the cables "
                            "are shorter than the anchor distance needs; move the robots closer")
        poses = [self.pose] if self.pose is not None else (self.path or [])
        if self.path is not None and not self.path:
            raise ValueError("path needs at least one pose")
        for k, p in enumerate(poses):
            if len(p) != pose_len:
                raise ValueError(f"pose {k} needs {pose_len} numbers for n = {self.n}, got {len(p)}")
            if self.n == 1 and abs(math.remainder(p[2], 2 * math.pi)) > 1e-9:
                raise ValueError(f"pose {k}: one cable can hold the payload only with the centre of "
                                 "mass straight below the anchor (theta = 0); any other tilt needs "
                                 "a torque the robot cannot give without pushing")
            if self.n == 2 and abs(math.cos(p[2])) < 1e-3:
                raise ValueError(f"pose {k}: with the payload vertical both cables lie on one line "
                                 "and cannot balance it; tilt it less than 90 degrees")
        return self


class AerialRequest(Strict):
    """Options of `tow aerial`."""

    seed: int = Field(0, description="seed of the multi-start search (n = 3, relaxation not tight)")
