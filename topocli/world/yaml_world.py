"""The YAML (or JSON) world format: a mapping validated by the pydantic ``World`` model."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pydantic import ValidationError

from topocli.errors import InputError, from_validation
from topocli.world.geometry import check_obstacles
from topocli.world.model import World


def world_from_mapping(path: Path, data: Any) -> World:
    """The World of a parsed YAML/JSON mapping (InputError naming the field on any problem)."""
    if data is None:
        raise InputError("the file is empty", file=str(path), hint="a world needs at least a workspace")
    if not isinstance(data, dict):
        raise InputError(f"expected a mapping of fields at the top level, got {type(data).__name__}",
                         file=str(path), hint="start with `workspace: {xmin: ..., ...}`")
    try:
        world = World.model_validate(data)
    except ValidationError as exc:
        raise from_validation(exc, file=str(path), what="world") from None
    check_obstacles(world, file=str(path))
    return world


