"""Request and result models of `topocli plan-trajectory` (schema ``topocli.trajectory/1``)."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, Field

from topocli.result import ResultBase, Status, measured
from topocli.world.model import Finite

Method = Literal["guided", "homotopy", "miqp"]
Vehicle = Literal["none", "unicycle", "car"]


class TrajectoryRequest(BaseModel):
    """Options of a trajectory plan (the CLI flags map one to one)."""

    class_spec: str = Field("all", description="'all', an H vector like [1,0] or an h-word like 'r1+ r2-'")
    method: Method = "guided"
    k: int | None = Field(None, ge=1, description="classes for --class all (default 2^n, at most 32)")
    segments: int | None = Field(None, ge=1, description="N_s; default max(6, the fewest the corridor needs)")
    degree: int = Field(8, ge=2, le=20, description="N_p: Bezier degree (N_p + 1 basis functions)")
    order: int = Field(2, ge=1, le=6, description="r: cost is int ||d^r q/dt^r||^2")
    continuity: int | None = Field(None, ge=0, description="junction smoothness C^k; default r")
    tf: Finite = Field(10.0, gt=0, description="final time t_f")
    qp_budget: int = Field(40, ge=2, description="guided/homotopy: QP evaluations per class (corridor QPs of "
                                                  "the time allocation); the result depends only on it, not on time")
    time_limit: Finite = Field(60.0, gt=0, description="miqp: SCIP's time limit per class in seconds (makes the "
                                                      "miqp result depend on the machine's speed)")
    start: tuple[Finite, Finite] | None = None
    goal: tuple[Finite, Finite] | None = None
    start_vel: tuple[Finite, Finite] = (0.0, 0.0)
    goal_vel: tuple[Finite, Finite] = (0.0, 0.0)
    invariant: Literal["homology", "homotopy"] = "homology"
    allow_loops: bool = Field(False, description="--class all: also classes whose path crosses a ray twice")
    resolution: Finite | None = Field(None, gt=0, description="grid resolution of the guide search")
    vehicle: Vehicle = "none"
    wheelbase: Finite = Field(0.5, gt=0, description="kinematic car wheelbase (for --vehicle car)")
    max_words: int = Field(40, ge=1, description="homotopy: most words of W_h tried")
    seed: int = 0


class SegmentOut(BaseModel):
    """One polynomial piece: Bezier control points and power-basis coefficients in s = (t - t0) / T."""

    index: int
    t0: float
    duration: float
    control_points: list[tuple[float, float]]
    coefficients_x: list[float]
    coefficients_y: list[float]
    region: dict | None = Field(None, description="the convex region {q: A q <= b} the control points satisfy")


class TrajectoryVerification(BaseModel):
    """Independent checks on a dense sampling of the returned polynomials."""

    method: str = ("H and h recomputed from a dense sampling with exact ray crossings; clearance to every "
                   "obstacle with shapely; derivative jumps at junctions; boundary errors")
    samples_checked: int
    H_recomputed: list[int]
    h_recomputed: list[int]
    signature_ok: bool
    clearance: float
    robot_radius: float
    collision_free: bool
    continuity_order: int
    continuity_max_jump: list[float]
    continuity_ok: bool
    boundary_error: float
    boundary_ok: bool
    ok: bool


class SolverInfo(BaseModel):
    """How the trajectory was computed."""

    name: str
    status: str
    solve_time: float | None = measured(None, description="miqp: wall seconds of SCIP")
    qp_solves: int = 0
    iterations: int = 0
    gap: float | None = None
    bound: float | None = None
    words_tried: int | None = None


class Feedforward(BaseModel):
    """Differentially-flat feedforward inputs along the samples."""

    vehicle: Vehicle
    wheelbase: float | None = None
    columns: list[str]
    samples: list[list[float | None]]


class TrajectoryOut(BaseModel):
    """The best trajectory found in one class."""

    rank: int
    requested: dict
    H: list[int]
    h: list[int]
    h_text: str
    cost: float
    cost_initial: float | None = Field(None, description="cost before the time-allocation refinement")
    guide_length: float | None = None
    method: str
    status: str
    durations: list[float]
    segments: list[SegmentOut]
    samples: list[list[float]] = Field(description="[[t, x, y, vx, vy, ax, ay], ...]")
    anytime: list[tuple[float, float]] = Field(
        default_factory=list, description="[[step, cost], ...]: guided/homotopy: step = QP evaluation number; "
                                          "miqp: SCIP's branch-and-bound node count when the incumbent was found (0: the warm start; "
                                          "nodes, not seconds, so that plan.json is reproducible)")
    solver: SolverInfo
    feedforward: Feedforward | None = None
    verification: TrajectoryVerification


class FailedClass(BaseModel):
    """A class for which no verified trajectory was found."""

    requested: dict
    reason: str


class TrajectoryResult(ResultBase):
    """Result of `topocli plan-trajectory` (schema topocli.trajectory/1).

    ``status``: ``ok`` (a verified trajectory for the class, or for at least one class with
    ``--class all``), ``optimal`` (miqp: SCIP proved every returned trajectory optimal for its
    model), ``feasible`` (miqp: SCIP failed or found nothing better, the verified warm start is
    returned; the notes say why), ``infeasible`` (no verified trajectory). ``verification``
    names one check per returned trajectory and property (signature, clearance, continuity,
    boundary).
    """

    schema_: Literal["topocli.trajectory/1"] = Field("topocli.trajectory/1", alias="schema")
    status: Status
    world: str
    method: Method
    start: tuple[float, float]
    goal: tuple[float, float]
    tf: float
    degree: int
    order: int
    continuity: int
    robot_radius: float
    ray_direction: tuple[float, float]
    reference_points: list[tuple[float, float]]
    request: TrajectoryRequest
    trajectories: list[TrajectoryOut]
    failed: list[FailedClass] = Field(default_factory=list)
