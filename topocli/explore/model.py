"""The request and result models of `topocli explore` (schema topocli.explore/1)."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, Field

from topocli.result import ResultBase

Strategy = Literal["topological", "frontier"]


class ExploreRequest(BaseModel):
    """Options of an exploration run (the CLI flags map one to one)."""

    strategy: Literal["topological", "frontier", "both"] = "both"
    robots: int | None = Field(None, ge=1, description="team size when the world has no robots")
    start: tuple[float, float] | None = None
    radius: float = Field(0.2, ge=0, description="robot radius when the world gives none (m)")
    known_radius: float | None = Field(None, gt=0)
    range: float = Field(5.6, gt=0)
    fov: float = Field(240.0, gt=0, le=360)
    beams: int = Field(682, ge=1)
    range_noise: float = Field(0.0, ge=0)
    miss_rate: float = Field(0.0, ge=0, le=1)
    speed: float = Field(0.1, gt=0)
    seed: int = 0
    max_iterations: int = Field(5000, ge=1)
    coverage: float = Field(0.99, gt=0, le=1)
    replan_cells: int | None = Field(None, ge=1, description="re-plan when this many cells changed")
    replan_interval: int = Field(5, ge=1)
    resolution: float | None = Field(None, gt=0)
    min_obstacle_area: float | None = Field(None, ge=0)
    c: float = Field(1.5, gt=1)
    R: float = Field(5.0, gt=0)
    D: int = Field(2, ge=0)
    max_classes: int | None = Field(None, ge=1)
    min_frontier_size: float = Field(0.75, ge=0)
    potential_scale: float = Field(3.0, ge=0)
    gain_scale: float = Field(1.0, ge=0)
    coordinate: bool = True
    shared_frontier_target: bool = False
    snapshots: int = Field(6, ge=0)
    animate: bool = False
    frame_every: int = Field(10, ge=1)


class RobotTrack(BaseModel):
    id: str
    radius: float
    path: list[tuple[float, float]] = Field(description="one pose per iteration, the start first")
    distance: float


class Cycle(BaseModel):
    iteration: int
    trigger: str = Field(description="start, arrival, goal reached, move refused or map changed")
    groups: list[list[int]] = Field(default_factory=list, description="robot indices per group")
    classes: int
    expanded: int


class Dropped(BaseModel):
    iteration: int
    at: tuple[float, float]
    cells: int
    reason: str = "failed approach: the robot reached the goal cell and the unknown beside it stayed unknown"


class Remaining(BaseModel):
    cells: int = Field(description="reachable cells still unknown at the end")
    dropped: int = Field(description="of them, dropped after a failed approach")
    at_frontier: int = Field(0, description="of them (not dropped), in unknown areas beside known free cells (a "
                                            "frontier); when the run stalled, areas whose frontier no robot could "
                                            "reach: every way there passes within the robot's radius plus 0.75 "
                                            "cell of an unknown or obstacle cell")
    unseen: int = Field(description="of them (not dropped), in unknown areas beside no known free cell")


class StrategyResult(ResultBase):
    """One strategy's exploration run (schema topocli.explore/1)."""

    schema_: str = Field("topocli.explore/1", alias="schema")
    status: Literal["complete", "stalled", "truncated", "unverified"]
    strategy: Strategy
    world: str
    iterations: int
    coverage: list[tuple[int, float]] = Field(description="[iteration, known fraction of reachable cells]")
    reachable_cells: int
    robots: list[RobotTrack]
    groups: list[dict] = Field(default_factory=list, description="split/rejoin/redistribute events")
    cycles: list[Cycle] = Field(default_factory=list)
    dropped: list[Dropped] = Field(default_factory=list)
    remaining: Remaining
    sensor: dict
    grid: dict


class ExploreResult(ResultBase):
    """Both strategies on identical inputs (schema topocli.explore/1)."""

    schema_: str = Field("topocli.explore/1", alias="schema")
    status: Literal["complete", "stalled", "truncated", "unverified"]
    strategies: dict[str, StrategyResult]
    comparison: dict
