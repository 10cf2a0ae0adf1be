"""The World: the single source of the world format (its JSON Schema is generated from here).

Coordinates are planar metres, x then y. Obstacles are simple polygons (either ring
orientation) or disks; each may carry an ``id``, a ``kind`` (e.g. ``red``/``blue`` for
``separate``) and a representative point through which its reference ray passes.
Worlds read from occupancy grids also carry a raster (see ``Raster``), which is not
part of the file format.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Annotated, Literal, Union

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, PrivateAttr, field_validator, model_validator

#: Largest magnitude of any coordinate, bound or radius, in metres: far beyond any real map,
#: and small enough that areas, squared distances and grid indices cannot overflow.
MAX_COORD = 1e9

#: A float that refuses NaN, +-Inf and magnitudes above MAX_COORD (every coordinate, bound and
#: radius of a world).
Finite = Annotated[float, Field(allow_inf_nan=False, ge=-MAX_COORD, le=MAX_COORD)]
Point = tuple[Finite, Finite]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=False)


class Workspace(_Strict):
    """Axis-aligned workspace rectangle."""

    xmin: Finite
    ymin: Finite
    xmax: Finite
    ymax: Finite

    @model_validator(mode="after")
    def _positive_area(self) -> "Workspace":
        if not (self.xmax > self.xmin and self.ymax > self.ymin):
            raise ValueError("workspace needs xmax > xmin and ymax > ymin")
        if not (math.isfinite(self.xmax - self.xmin) and math.isfinite(self.ymax - self.ymin)):
            raise ValueError("workspace is too large: its width or height overflows")
        return self

    @property
    def width(self) -> float:
        return self.xmax - self.xmin

    @property
    def height(self) -> float:
        return self.ymax - self.ymin

    def contains(self, p: Point) -> bool:
        return self.xmin <= p[0] <= self.xmax and self.ymin <= p[1] <= self.ymax


class PolygonObstacle(_Strict):
    """A simple polygon obstacle; the ring may be given in either orientation, open or closed."""

    type: Literal["polygon"] = "polygon"
    id: str | None = None
    kind: str | None = Field(None, description="free label, e.g. red or blue for `separate`")
    points: list[Point] = Field(..., min_length=3)
    holes: list[list[Point]] = Field(default_factory=list,
                                     description="interior rings: free space enclosed by the obstacle")
    ref_point: Point | None = Field(None, description="representative point inside the obstacle")

    @field_validator("points")
    @classmethod
    def _drop_closing_point(cls, pts: list[Point]) -> list[Point]:
        if len(pts) > 3 and tuple(pts[0]) == tuple(pts[-1]):
            pts = pts[:-1]
        if len(pts) < 3:
            raise ValueError("a polygon needs at least three distinct points")
        return pts


class DiskObstacle(_Strict):
    """A disk obstacle."""

    type: Literal["disk"] = "disk"
    id: str | None = None
    kind: str | None = Field(None, description="free label, e.g. red or blue for `separate`")
    center: Point
    radius: Finite = Field(..., gt=0)
    ref_point: Point | None = None


Obstacle = Annotated[Union[PolygonObstacle, DiskObstacle], Field(discriminator="type")]


class Robot(_Strict):
    """A robot: a disk of ``radius`` with a start and an optional goal."""

    id: str = "robot"
    start: Point | None = None
    goal: Point | None = None
    radius: Finite = Field(0.0, ge=0)


class Grid(_Strict):
    """Grid graph settings: cell size (metres) and 4- or 8-connectivity."""

    resolution: Finite | None = Field(None, gt=0, description="cell size; default: longer side / 100")
    connectivity: Literal[4, 8] = 8


@dataclass(frozen=True)
class Raster:
    """An occupancy raster: ``occupied[row, col]`` with row 0 at the *bottom* (y = origin y).

    Cell (row, col) covers ``[x0 + col*res, x0 + (col+1)*res] x [y0 + row*res, y0 + (row+1)*res]``.
    """

    occupied: np.ndarray
    origin: Point
    resolution: float
    #: The free cells the holes were taken around (the start's free component), if known.
    reachable: np.ndarray | None = None

    @property
    def shape(self) -> tuple[int, int]:
        return self.occupied.shape  # type: ignore[return-value]


class ExploreSection(_Strict):
    """What `explore` reads beside the ground truth (topocli/explore/known.py validates it)."""

    known: list[Point] | list[list[Point]] | None = Field(
        None, description="initially known region: a polygon [[x, y], ...], or rings (outer, then holes)")


class Basket(_Strict):
    """A basket of `separate --teams` (thesis 6.6): a simple polygon that collects one colour."""

    id: str
    kind: Literal["red", "blue"]
    polygon: list[Point] = Field(..., min_length=3, description="the basket's outline, either orientation")

    @field_validator("polygon")
    @classmethod
    def _drop_closing_point(cls, pts: list[Point]) -> list[Point]:
        if len(pts) > 3 and tuple(pts[0]) == tuple(pts[-1]):
            pts = pts[:-1]
        if len(pts) < 3:
            raise ValueError("a basket polygon needs at least three distinct points")
        return pts


class Team(_Strict):
    """A cable-robot team of `separate --teams`: two robots, the cable between them and the pair
    of baskets it serves (red first, then blue)."""

    id: str
    robots: tuple[Point, Point] = Field(..., description="start positions of the team's two robots")
    cable_length: Finite = Field(..., gt=0, description="length of the cable between the robots, m")
    baskets: tuple[str, str] = Field(..., description="[red basket id, blue basket id]")


class World(_Strict):
    """A planning world."""

    name: str = "world"
    workspace: Workspace
    obstacles: list[Obstacle] = Field(default_factory=list)
    robots: list[Robot] = Field(default_factory=list)
    ray_direction: Point = Field((0.0, 1.0), description="direction of every reference ray")
    grid: Grid = Field(default_factory=Grid)
    cable: list[Point] | None = Field(None, description="initial cable polyline (for `separate`)")
    explore: ExploreSection | None = Field(None, description="settings for `explore` (ignored by the other commands)")
    baskets: list[Basket] = Field(default_factory=list, description="baskets of `separate --teams`")
    teams: list[Team] = Field(default_factory=list, description="cable-robot teams of `separate --teams`")

    _raster: Raster | None = PrivateAttr(default=None)
    _notes: list[str] = PrivateAttr(default_factory=list)

    @field_validator("ray_direction")
    @classmethod
    def _unit(cls, d: Point) -> Point:
        n = math.hypot(d[0], d[1])
        if n == 0 or not math.isfinite(n):
            raise ValueError("ray_direction must be a non-zero vector")
        return (d[0] / n, d[1] / n)

    @model_validator(mode="after")
    def _ids(self) -> "World":
        seen: set[str] = set()
        for i, ob in enumerate(self.obstacles):
            if ob.id is None:
                ob.id = f"O{i + 1}"
            if ob.id in seen:
                raise ValueError(f"obstacle id {ob.id!r} is used twice")
            seen.add(ob.id)
        self._team_ids()
        return self

    def _team_ids(self) -> None:
        """Basket and team ids are unique and every team's baskets resolve, red then blue, one
        team per basket (the thesis assigns each team its own pair)."""
        kinds: dict[str, str] = {}
        for b in self.baskets:
            if b.id in kinds:
                raise ValueError(f"basket id {b.id!r} is used twice")
            kinds[b.id] = b.kind
        pairs = min(sum(k == "red" for k in kinds.values()), sum(k == "blue" for k in kinds.values()))
        if len(self.teams) > pairs:
            raise ValueError(f"{len(self.teams)} teams but {pairs} red/blue basket pair(s): add baskets or "
                             f"remove teams")
        owner: dict[str, str] = {}
        team_ids: set[str] = set()
        for t in self.teams:
            if t.id in team_ids:
                raise ValueError(f"team id {t.id!r} is used twice")
            team_ids.add(t.id)
            for want, bid in zip(("red", "blue"), t.baskets):
                if bid not in kinds:
                    raise ValueError(f"team {t.id!r}: basket {bid!r} does not exist (baskets: "
                                     f"{', '.join(sorted(kinds)) or 'none'})")
                if kinds[bid] != want:
                    raise ValueError(f"team {t.id!r}: basket {bid!r} is {kinds[bid]}, but a team's baskets "
                                     f"are [red basket, blue basket]")
                if bid in owner:
                    raise ValueError(f"basket {bid!r} is used by teams {owner[bid]!r} and {t.id!r}: give each "
                                     f"team its own pair")
                owner[bid] = t.id

    @property
    def raster(self) -> Raster | None:
        """The occupancy raster the world was read from, if any."""
        return self._raster

    @property
    def notes(self) -> list[str]:
        """Things the loader did that the user should know (ignored specks, moved points)."""
        return self._notes

    def with_raster(self, raster: Raster, notes: list[str] | None = None) -> "World":
        """Attach a raster (used by the grid-map readers)."""
        self._raster = raster
        self._notes = list(notes or [])
        return self

    def default_resolution(self) -> float:
        """Grid resolution to use: the world's, the raster's, or the longer side / 100."""
        if self.grid.resolution is not None:
            return self.grid.resolution
        if self._raster is not None:
            return self._raster.resolution
        return max(self.workspace.width, self.workspace.height) / 100.0
