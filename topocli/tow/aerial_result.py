"""The result of `topocli tow aerial`: configurations, tensions, uniqueness, equilibria, inverse."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, Field

import topocli.tow._base  # noqa: F401  (silences the `schema` field warning)
from topocli.result import ResultBase, Status, Verification, measured


class Configuration(BaseModel):
    """A payload configuration hanging from the robots."""

    anchors: list[list[float]] = Field(description="anchor points p_i")
    com: list[float] = Field(description="centre of mass")
    tensions: list[float] = Field(description="cable tensions (N); negative means pushing")
    potential: float = Field(description="m g times the height of the centre of mass")
    feasible: bool = Field(description="every cable taut with non-negative tension")


class EquilibriumInfo(BaseModel):
    """An equilibrium of the potential on the configuration manifold."""

    angles: list[float] = Field(description="n = 2: crank angles (theta, phi) of eq. 5.2.2; n = 1: "
                                "cable and payload angles from the downward vertical")
    configuration: Configuration
    second_derivative: float = Field(description="d2V along the curve (eq. 5.2.22); > 0 stable")
    stable: bool


class Uniqueness(BaseModel):
    """The sufficient condition for a unique solution of the direct problem."""

    condition: str
    holds: bool
    value: float | None = Field(None, description="n = 2: ||q1 - q2|| - R; n = 3: the smallest "
                                "cone coefficient (Proposition 5.2.2)")


class DirectInfo(BaseModel):
    """Solution of the direct problem for one set of robot positions."""

    robots: list[list[float]]
    relaxation: Configuration
    relaxation_status: str
    relaxation_tight: bool = Field(description="the payload distances hold with equality, so the "
                                   "relaxed optimum solves the non-convex problem (5.2.5 / 5.2.12)")
    payload_gaps: list[float] = Field(description="R - ||p_i - p_j|| (r - ||c - p|| for n = 1)")
    internal_forces: list[float] = Field(description="multipliers of the payload distance constraints")
    uniqueness: Uniqueness
    configuration: Configuration | None = Field(None, description="the payload's configuration: "
                                                 "the relaxed optimum when tight, else the lowest "
                                                 "stable feasible equilibrium / local minimum")
    solve_time_s: float = measured(description="wall seconds of the solve")


class InverseSample(BaseModel):
    """One pose of the inverse problem, solved back by the direct problem."""

    pose: list[float]
    anchors: list[list[float]] = Field(description="desired anchor points p_i")
    com: list[float]
    robots: list[list[float]]
    tensions: list[float]
    direct_back_error: float = Field(description="max distance between desired and direct-problem anchors")
    direct_back_tension_error: float = Field(description="max |inverse tension - direct-problem "
                                             "multiplier| / (m g)")
    direct_back_tight: bool
    uniqueness_holds: bool


class AerialVerification(Verification):
    """Checks made by code independent of the solver (``checks`` names each; values follow)."""

    kkt_residual: float = Field(description="force balance residual / (m g) of the configuration, "
                                "with multipliers recomputed by least squares")
    tension_gap: float = Field(description="max |solver tension - least-squares tension| / (m g)")
    cable_excess: float = Field(description="max (||p_i - q_i|| - l) / l (<= 0 up to tolerance)")
    min_tension: float
    inverse_max_error: float | None = None


class AerialResult(ResultBase):
    """Result of `topocli tow aerial` (``status`` from the shared set; ``reason`` the detail)."""

    schema_: Literal["topocli.tow-aerial/1"] = Field("topocli.tow-aerial/1", alias="schema")
    status: Status
    reason: Literal["solved", "no_stable_configuration", "not_recovered", "solver_failed"] = Field(
        description="solved (ok); no_stable_configuration, not_recovered (infeasible); solver_failed (error)")
    message: str = ""
    mode: Literal["direct", "inverse"]
    scene: str
    n: int
    dim: int
    cable_length: float
    size: float
    com_offset: float
    mass: float
    direct: DirectInfo | None = None
    equilibria: list[EquilibriumInfo] = Field(default_factory=list)
    equilibrium_counts: dict[str, int] = Field(default_factory=dict)
    local_minima: list[Configuration] = Field(default_factory=list,
                                              description="n = 3, relaxation not tight: local minima "
                                              "of (5.2.12) from seeded starts")
    inverse: list[InverseSample] = Field(default_factory=list)
    coupler_curve: list[list[list[float]]] = Field(default_factory=list,
                                                   description="n = 2: sampled pieces of the curve")
    seed: int | None = None
    verification: AerialVerification
