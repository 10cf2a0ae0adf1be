"""JSON Schemas of the world format and of every result kind, generated from the models.

The models come from ``schemas()`` of every module in ``topocli.commands.COMMAND_MODULES``.
"""

from __future__ import annotations

import json

from pydantic import BaseModel

from topocli.cli import command_module
from topocli.commands import COMMAND_MODULES
from topocli.result import ResultBase


def models() -> dict[str, type[BaseModel]]:
    """Schema file stem -> pydantic model, over every command module."""
    found: dict[str, type[BaseModel]] = {}
    for name in COMMAND_MODULES:
        module = command_module(name)
        if module is not None:
            found.update(module.schemas())
    return found


def all_schemas() -> dict[str, str]:
    """File stem -> JSON Schema text, deterministic (sorted keys)."""
    return {name: json.dumps(_schema(model), indent=1, sort_keys=True) + "\n"
            for name, model in sorted(models().items())}


def _schema(model: type[BaseModel]) -> dict:
    """A result's schema describes plan.json as written (measured fields left out); an input
    model's describes what is read."""
    mode = "serialization" if issubclass(model, ResultBase) else "validation"
    return model.model_json_schema(by_alias=True, mode=mode)
