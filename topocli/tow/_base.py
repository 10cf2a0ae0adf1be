"""Shared pydantic base for the tow scene and result models."""

from __future__ import annotations

import warnings

from pydantic import BaseModel, ConfigDict

from topocli.world.model import Finite

# Result models carry a ``schema`` field (e.g. ``topocli.tow-ground/1``) as every topocli result
# does; pydantic warns that it shadows the deprecated ``BaseModel.schema`` method.
warnings.filterwarnings("ignore", message='Field name "schema"', category=UserWarning)

#: Coordinates in scene files refuse NaN and +-Inf (the world model's Finite float).
Point = tuple[Finite, Finite]
Point3 = tuple[Finite, Finite, Finite]
Pose = tuple[Finite, Finite, Finite]


class Strict(BaseModel):
    """A model that rejects unknown fields."""

    model_config = ConfigDict(extra="forbid")
