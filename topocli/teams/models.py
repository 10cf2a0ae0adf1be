"""Request and result of `topocli separate WORLD --teams` (plan.json ``topocli.separate-teams/1``)."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field

from topocli.result import ResultBase, measured
from topocli.teams.transport import SWEEP_MARGIN

Point = tuple[float, float]
SCHEMA = "topocli.separate-teams/1"


class TeamsRequest(BaseModel):
    """Options of `separate --teams` (the CLI flags map one to one)."""

    model_config = ConfigDict(extra="forbid")

    margin: float = Field(1.0, gt=0, description="delta of 6.6.1: margin around the objects' box, m")
    classes: int = Field(30, ge=1, le=1000, description="classes searched per robot and round (decoupled)")
    speed: float = Field(1.0, gt=0, description="the robots' speed, m/s")
    clearance: float = Field(0.1, ge=0, description="cable clearance from object disks on the coarse grid, m")
    max_rounds: int = Field(500, ge=1, description="rounds after which the run stops (status truncated)")
    dynamics: bool = Field(False, description="also simulate every transport with the LCP cable dynamics and "
                                              "verify its outcome")
    sweep_margin: float | None = Field(None, ge=0, description="m: a disk this close to the taut cable counts as "
                                       "swept by the pull (the LCP dynamics do not translate the loop rigidly); "
                                       "default 1.0 with dynamics (measured, transport.SWEEP_MARGIN), else 0")

    def effective_sweep_margin(self) -> float:
        """``sweep_margin``, or its default: ``SWEEP_MARGIN`` with ``dynamics``, else 0."""
        if self.sweep_margin is not None:
            return self.sweep_margin
        return SWEEP_MARGIN if self.dynamics else 0.0


class ObjectOutcome(BaseModel):
    """Where one object ended: ``basket`` is the id of the basket holding it, or None (left)."""

    id: str
    kind: str
    final: Point
    basket: str | None


class LeftObject(BaseModel):
    id: str
    kind: str
    reason: str


class TransportDynamics(BaseModel):
    """One transport simulated with the LCP cable dynamics (``--dynamics``)."""

    simulated: float = Field(..., description="simulated seconds until the robots arrived (or the time limit)")
    finished: bool = Field(..., description="the robots reached the ends of their transport paths")
    carried_out: list[str] = Field(..., description="enclosed objects that left the workspace with the cable")
    others_moved: list[str] = Field(..., description="other objects displaced by more than 0.1 m")
    delivered: dict[str, str] = Field(default_factory=dict, description="object id -> basket id: the objects this "
                                      "transport left in a basket (their centres inside it), enclosed or not")
    positions: dict[str, Point] = Field(default_factory=dict, description="where this transport left every object "
                                        "it moved (world, rounded as plan.json): the next round plans from them")
    lost: list[str] = Field(default_factory=list, description="objects this transport pushed out of the world's "
                                                              "workspace")


class RoundRecord(BaseModel):
    """One manipulation of one team: the 6.6.1 workspace, the chosen pair (eq. 6.6.2) and the
    transport, in world coordinates."""

    round: int
    workspace: tuple[float, float, float, float] = Field(..., description="xmin, ymin, xmax, ymax")
    window: tuple[float, float, float, float] | None = Field(
        None, description="the edge window of the workspace the round planned in (None: the whole workspace)")
    colour: str
    basket: str
    enclosed: list[str]
    cost_left: float = Field(..., description="c_l: the left robot's coarse-grid path cost, m")
    cost_right: float
    delta: float = Field(..., description="Delta: underestimated workspace-to-basket distance, m")
    efficiency: float = Field(..., description="eq. 6.6.2 of the chosen pair")
    left_path: list[Point]
    right_path: list[Point]
    cable: list[Point] = Field(..., description="the taut cable at g_l, g_r: -tau_l ⊔ tau_r pulled tight in its class")
    transit: list[list[Point]] = Field(..., description="both robots' way to the start cell s")
    transport: list[list[Point]] = Field(..., description="both robots' way from g_l, g_r to the basket")
    path_length: float = Field(..., description="both robots together, this round, m")
    time: float = Field(..., description="simulated seconds of this round for this team")
    dynamics: TransportDynamics | None = Field(None, description="the transport in the cable dynamics (--dynamics)")


class TeamOutcome(BaseModel):
    id: str
    side: str = Field(..., description="bottom | right | top | left: where its baskets are (the frame's -y)")
    rounds: int
    delivered: dict[str, int] = Field(..., description="basket id -> objects delivered")
    wrong_colour: int = Field(..., description="objects delivered to a basket of the other colour (must be 0)")
    path_length: float = Field(..., description="both robots, all rounds, m")
    time: float = Field(..., description="simulated seconds this team was busy")
    history: list[RoundRecord]


class Totals(BaseModel):
    objects: int
    delivered: int
    left: int
    wrong_colour: int
    rounds: int
    simulated_time: float = Field(..., description="sum over rounds of the slowest team's round, s")
    path_length: float


class TeamsStats(BaseModel):
    states_expanded: int = 0
    classes_found: int = 0
    pairs_evaluated: int = 0
    transport_model: str = "kinematic"
    round_planning_seconds: list[float] = measured(default_factory=list,
                                                   description="wall seconds of each round's planning")
    max_round_planning_seconds: float = measured(0.0, description="slowest round's planning")
    round_planning_cpu_seconds: list[float] = measured(default_factory=list,
                                                       description="CPU seconds (this process) of each round's planning")
    dynamics_cpu_seconds: float = measured(0.0, description="CPU seconds of simulating every transport (--dynamics)")


class TeamsResult(ResultBase):
    """plan.json of `separate --teams`."""

    world: str
    objects: list[ObjectOutcome]
    teams: list[TeamOutcome]
    totals: Totals
    left: list[LeftObject]
    stats: TeamsStats = Field(default_factory=TeamsStats)
