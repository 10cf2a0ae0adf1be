"""The result of `topocli tow ground`: trajectory, tensions, phi(t), plan, verification."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, Field

from topocli.result import ResultBase, Status, Verification
from topocli.tow._base import Point

Pose = tuple[float, float, float]


class RobotTrace(BaseModel):
    """One robot over time (samples aligned with ``GroundResult.times``)."""

    id: str
    anchor: Point
    cable_length: float
    positions: list[Point]
    tension: list[float] = Field(description="cable tension (N), the multiplier of A_j xi >= b_j")
    taut: list[bool]
    phi: list[float] = Field(description="angle from the centre-of-mass-to-anchor line to the "
                             "cable, radians in (-pi, pi] (the phi_j of eq. 5.1.22)")


class FinalState(BaseModel):
    """The state at the end of the simulation and the chapter's equilibrium conditions there."""

    pose: Pose
    theta_rate: float = Field(description="payload angular velocity at the last step, rad/s")
    phi: list[float]
    eq_5_1_23_residual: float | None = Field(
        None, description="two robots moving in parallel: |sin| of the angle between the cable "
        "force direction of eq. 5.1.22 and the robots' velocity (0 at the Theorem 5.1.2 equilibrium)")


class GroundVerification(Verification):
    """Checks of every step's solution against eq. 5.1.6-5.1.14, from primal and dual values
    (``checks`` names each condition; the worst values follow)."""

    steps: int
    solver_failures: int
    max_equilibrium_residual: float = Field(description="max ||B^T lt + A^T lc|| / (mu m g), eq. 5.1.8")
    max_friction_cone_excess: float = Field(description="max (||lt_i|| - mu ln_i)+ / (mu m g), eq. 5.1.12")
    max_dissipation_gap: float = Field(description="slipping supports: max ||lt_i + mu ln_i v_i/|v_i||| "
                                       "/ (mu m g), eq. 5.1.14")
    max_complementarity: float = Field(description="max lc_j (A xi - b)_j / (mu m g v), eq. 5.1.6")
    min_constraint_slack: float = Field(description="min (A xi - b) / v (>= 0 up to tolerance)")
    min_tension: float
    max_cable_stretch: float = Field(description="max (|R_j - P_j| - L_j) / L_j after integration")
    collision_free: bool | None = Field(None, description="payload footprints, robots and cables clear of "
                                        "the obstacles as given (null: no obstacles)")


class PlanInfo(BaseModel):
    """A towing plan made of straight-line primitives."""

    goal: Pose
    tolerance_xy: float
    tolerance_theta: float
    robot_waypoints: list[list[Point]] = Field(description="each robot's straight-line waypoints "
                                               "(all robots start each line together)")
    payload_route: list[Point] = Field(description="obstacle-free route of the centre of mass")
    final_error_xy: float
    final_error_theta: float
    iterations: int
    equilibrium_heading_offset: float = Field(description="delta: on a straight line the payload "
                                              "settles at heading psi - delta (alpha for one robot)")


Reason = Literal["goal_reached", "simulated", "not_converged", "collision", "solver_failed", "cable_stretched",
                 "step_budget"]


class GroundResult(ResultBase):
    """Result of `topocli tow ground` (``status`` from the shared set; ``reason`` the detail)."""

    schema_: Literal["topocli.tow-ground/1"] = Field("topocli.tow-ground/1", alias="schema")
    status: Status
    reason: Reason = Field(description="goal_reached | simulated (ok); not_converged (truncated: the "
                           "planning rounds ran out); collision, cable_stretched (infeasible); solver_failed "
                           "(error); step_budget (truncated: --max-steps ended the run)")
    message: str = ""
    mode: Literal["simulate", "plan"] = "simulate"
    scene: str
    dt: float
    steps: int
    mass: float
    mu: float
    supports: list[Point]
    normal_forces: list[float]
    outline: list[Point] = Field(description="payload footprint, body frame")
    obstacles: list[list[Point]] = Field(default_factory=list, description="obstacle outlines")
    times: list[float]
    payload: list[Pose]
    robots: list[RobotTrace]
    final: FinalState
    plan: PlanInfo | None = None
    verification: GroundVerification
