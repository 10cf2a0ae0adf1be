"""Request and result of `topocli separate` (schema ``topocli.separate/1``)."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, PrivateAttr

from topocli.result import Check, ResultBase, Status, Verification, measured

Planner = Literal["joint", "decoupled", "sequential"]


class SeparateRequest(BaseModel):
    """Options of one `separate` run (the CLI flags map one to one)."""

    model_config = ConfigDict(extra="forbid")

    planner: Planner = "decoupled"
    cost_order: Literal["sum", "max"] = "sum"
    enclose: Literal["red", "blue", "either"] = "either"
    resolution: float | None = Field(None, gt=0)
    max_states: int | None = Field(None, ge=1, description="expansion budget per search")
    max_words: int | None = Field(None, ge=1, description="sequential: budget of word prefixes enumerated")
    workers: Literal["processes", "threads", "serial"] = "processes"
    joint_heuristic: Literal["grid", "thesis"] = "grid"
    joint_reduce_order: bool = True


class RobotPlan(BaseModel):
    id: str
    path: list[tuple[float, float]]
    cost: float
    goal_edge: Literal["left", "right"]
    h: list[int]
    h_text: str


class CableResult(BaseModel):
    h: list[int] = Field(..., description="reduced word of the final cable, robot 1 to robot 2")
    h_text: str
    H: list[int] = Field(..., description="H-signature of the final cable")
    H_closed: list[int] = Field(..., description="H of the final cable closed by the boundary arc (Prop. 6.3.1)")
    initial_h: list[int]
    initial_H: list[int]
    polyline: list[tuple[float, float]] = Field(..., description="the final cable pulled tight")
    length: float
    loose_length: float


class SearchStat(BaseModel):
    name: str
    expanded: int
    truncated: bool = False
    exhausted: bool = False


class PairTried(BaseModel):
    """A class pair at the head of the sequential planner's queue, with its classes' costs then."""

    h1: str
    h2: str
    bound1: float
    bound2: float
    exact1: bool
    exact2: bool


class SeparateStats(BaseModel):
    seconds: float = measured(description="wall seconds of the planning")
    searches: list[SearchStat]
    states_expanded: int
    pairs_checked: int = 0
    classes_found: list[int] = Field(default_factory=list)
    pairs_tried: list[PairTried] = Field(default_factory=list)
    worker_peak_mib: list[float] = measured(default_factory=list, description="peak RSS of each search process")


class SeparateVerification(Verification):
    """The envelope's verification (``passed``, named ``checks``) plus what the checks measured."""

    winding: list[int] = Field(default_factory=list, description="winding number of the check loop about each object")
    separates: bool = False
    enclosed_colour: str | None = None
    enclosed_matches: bool = False
    H_matches: bool = False
    h_matches: bool = False
    tightened_h_matches: bool = False
    paths_collision_free: bool = False
    cable_collision_free: bool = False
    endpoints_ok: bool = False
    problems: list[str] = Field(default_factory=list)
    method: str = ("closed loop: final position of robot 1, its path reversed, the initial cable, robot 2's path, "
                   "the boundary arc; winding numbers about each object's own point (complex form, eq. 2.2.1); "
                   "h recomputed from the coordinates of -tau1.C.tau2 and of the tightened cable with exact ray "
                   "crossings; clearances measured with shapely")

    @classmethod
    def no_plan(cls) -> "SeparateVerification":
        """The verification of a result without a plan: nothing to check, so not passed."""
        return cls(passed=False, checks=[Check(name="plan", passed=False, detail="no plan to verify")],
                   problems=["no plan"])


class ReferencePointInfo(BaseModel):
    object: str
    kind: str
    point: tuple[float, float]


class SeparateResult(ResultBase):
    """Result of `topocli separate` (schema topocli.separate/1); status ``optimal``, ``feasible``
    (a budget stopped a search after a plan was found), ``truncated`` (a budget stopped the
    planner before any plan), ``infeasible`` (no plan exists) or ``unverified``."""

    model_config = ConfigDict(populate_by_name=True)

    schema_: str = Field("topocli.separate/1", alias="schema")
    status: Status
    world: str
    planner: Planner
    cost_order: Literal["sum", "max"]
    enclose: Literal["red", "blue", "either"]
    cost: float | None = Field(None, description="sum of the two path lengths (cost order sum) or the larger one (max)")
    robots: list[RobotPlan] = Field(default_factory=list)
    enclosed: list[str] = Field(default_factory=list, description="ids of the objects the cable encloses")
    enclosed_colour: str | None = None
    cable: CableResult | None = None
    grid: dict = Field(default_factory=dict)
    ray_direction: tuple[float, float] = (0.0, 1.0)
    reference_points: list[ReferencePointInfo] = Field(default_factory=list)
    initial_cable: list[tuple[float, float]] = Field(default_factory=list)
    stats: SeparateStats
    verification: SeparateVerification
    notes: list[str] = Field(default_factory=list)

    _cell_counts: list | None = PrivateAttr(default=None)
    _grid_shape: tuple[int, int] | None = PrivateAttr(default=None)
