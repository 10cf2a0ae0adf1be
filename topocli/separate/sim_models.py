"""Options and result of `topocli separate --simulate` (the ``simulation`` block of plan.json)."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field

from topocli.result import Verification, measured
from topocli.separate.models import SeparateResult


class SimulateOptions(BaseModel):
    """Physical and numerical parameters of the simulation (SI units; the CLI flags map one to one)."""

    model_config = ConfigDict(extra="forbid")

    segments: int = Field(40, ge=1, le=400, description="rigid segments of the cable")
    dt: float = Field(1e-3, gt=0, le=0.05, description="time step, s")
    t_max: float | None = Field(None, gt=0, description="simulated seconds (default: 3 x planned time + 30 s)")
    cable_density: float = Field(0.3, gt=0, description="cable mass per length, kg/m")
    robot_mass: float = Field(50.0, gt=0, description="kg, each robot (the cable's ends)")
    object_density: float = Field(5.0, gt=0, description="object mass per area of its disk, kg/m^2")
    c_v: float = Field(0.5, gt=0, description="cable drag along a segment, N s/m^2 (6.5.8)")
    c_s: float = Field(5.0, gt=0, description="cable drag across a segment, N s/m^2 (6.5.8)")
    mu: float = Field(1.07e-3, gt=0, description="fluid viscosity for the objects' Stokes drag, kg/(m s) (6.5.12)")
    speed: float = Field(1.0, gt=0, description="robots' nominal speed along their paths, m/s")
    f_max: float = Field(150.0, gt=0, description="robots' force limit, N")
    omega: float = Field(1.5, gt=0, description="PD natural frequency, rad/s (critically damped)")
    delta: float = Field(0.05, gt=0, description="contact threshold, m (distances below it enter the LCP)")
    frame_every: float = Field(0.1, gt=0, description="seconds between recorded frames")
    cooldown: float = Field(1.0, ge=0, description="minimum seconds between two path-blocked re-plans")
    replan_states: int = Field(200_000, ge=1, description="expansion budget of each re-plan class search")
    replan_searches: int = Field(40, ge=1, description="class searches after which a re-plan takes the best pair "
                                 "found so far")


class ReplanInfo(BaseModel):
    time: float
    trigger: str = Field(..., description="order (two reference points swapped x order) or path (an object on a path)")
    cable_h: list[int] = Field(..., description="the tracked cable word at the trigger")
    target_h: list[int] = Field(..., description="the separating configuration's word after letter swaps")
    h1: list[int] | None = None
    h2: list[int] | None = None
    cost: float | None = None
    seconds: float = measured(description="wall seconds of the re-plan")
    candidates: int = 0
    note: str = ""


class FinalState(BaseModel):
    objects: dict[str, tuple[float, float]]
    cable: list[tuple[float, float]] = Field(..., description="final cable polyline, robot 1 to robot 2")
    robots: list[tuple[float, float]]
    cable_h: list[int]


class LCPStats(BaseModel):
    steps_with_contacts: int
    max_size: int
    mean_size: float
    mean_pivots: float
    max_pivots: int
    failures: int


class SimulationResult(BaseModel):
    """What the dynamic simulation did and how it ended (verified from coordinates)."""

    dt: float
    steps: int
    simulated_seconds: float
    wall_seconds: float = measured(description="wall seconds of the simulation")
    real_time_factor: float = measured(description="simulated seconds per wall second")
    finished: bool = Field(..., description="both robots reached their paths' ends and stopped before t_max")
    model: str
    options: SimulateOptions
    replans: list[ReplanInfo]
    final: FinalState
    separated: bool
    enclosed: list[str]
    enclosed_colour: str | None = None
    winding: list[int]
    max_penetration: float
    max_complementarity_residual: float
    lcp: LCPStats
    notes: list[str] = Field(default_factory=list)
    verification: Verification


class SimulatedSeparateResult(SeparateResult):
    """`separate --simulate`: the static result unchanged (same schema, same fields) plus the
    ``simulation`` block. The run's verification gains a ``simulation`` check (the block's own
    verification passed), so a simulation that fails makes the result ``unverified``."""

    simulation: SimulationResult | None = None
