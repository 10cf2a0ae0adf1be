"""JSON Schemas of the world format and of every result kind, generated from the models."""

from __future__ import annotations

import importlib
import json

from pydantic import BaseModel


def _models() -> dict[str, type[BaseModel]]:
    from topocli.search.classes import ClassesResult
    from topocli.topology.signature import SignatureReport
    from topocli.world.model import World

    models: dict[str, type[BaseModel]] = {"world": World, "classes-result": ClassesResult,
                                          "signature-result": SignatureReport}
    for name in ("trajectory", "explore", "tow", "separate"):
        try:
            module = importlib.import_module(f"topocli.commands.{name}")
        except ModuleNotFoundError as exc:
            if exc.name != f"topocli.commands.{name}":
                raise
            continue
        if hasattr(module, "schemas"):
            models.update(module.schemas())
    return models


def all_schemas() -> dict[str, str]:
    """File stem -> JSON Schema text, deterministic (sorted keys)."""
    return {name: json.dumps(model.model_json_schema(by_alias=True), indent=1, sort_keys=True) + "\n"
            for name, model in sorted(_models().items())}
