"""What a planning cycle of either strategy decides."""

from __future__ import annotations

from dataclasses import dataclass, field

from topocli.explore.routes import Route


@dataclass
class PlanOutcome:
    """What a planning cycle decided."""

    routes: dict[int, Route]
    planned: list[list[tuple[float, float]]]
    expanded: int
    classes: int
    events: list[dict]
    idle: list[int] = field(default_factory=list)
