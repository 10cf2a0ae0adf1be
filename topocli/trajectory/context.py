"""What one class's solve works with: the planner's per-request context and a method's output.

Shared by the planner and its methods (``guided`` in planner.py, ``homotopy`` in
homotopy_words.py, ``miqp`` in miqp.py), so that the methods need nothing from the planner.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from topocli.topology.rays import RaySet
from topocli.trajectory.cells import build_arrangement
from topocli.trajectory.model import SolverInfo, TrajectoryRequest
from topocli.trajectory.obstacles import ConvexObstacle
from topocli.trajectory.qp import Boundary, Region
from topocli.world.model import World


@dataclass
class Context:
    """Everything one class's solve needs (built once per request)."""

    world: World
    req: TrajectoryRequest
    obstacles: list[ConvexObstacle]
    rays: RaySet
    bc: Boundary
    radius: float
    pad: float
    step: float
    eps: float
    continuity: int
    _normals: list[np.ndarray] | None = None

    def face_normals(self) -> list[np.ndarray]:
        """Per obstacle the outward normals of its faces (disks: the circumscribed octagon's)."""
        if self._normals is None:
            arr = build_arrangement(self.obstacles, self.world.workspace, self.radius + self.pad)
            self._normals = [arr.U[arr.owner == i] for i in range(arr.n_obstacles)]
        return self._normals


@dataclass
class ClassSolution:
    """A method's output for one class, before verification."""

    control: np.ndarray
    durations: np.ndarray
    cost: float
    cost_initial: float | None
    status: str
    solver: SolverInfo
    anytime: list[tuple[int, float]]
    regions: list[Region] | None
