"""What every world reader shares: reading and parsing the file, and turning malformed positions
into one ``InputError`` naming the file and the field (pydantic's errors go through
``topocli.errors.from_validation``)."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import yaml

from topocli.errors import InputError
from topocli.world.geometry import check_point

Point = tuple[float, float]


def read_text(path: Path) -> str:
    if not path.exists():
        raise InputError("file not found", file=str(path), hint="check the path")
    if path.is_dir():
        raise InputError("is a directory, not a file", file=str(path), hint="give a world file")
    try:
        return path.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise InputError("not a text file", file=str(path),
                         hint="give a YAML, GeoJSON, map_server YAML or MovingAI .map file") from None
    except OSError as exc:
        raise InputError(f"cannot read: {exc.strerror}", file=str(path)) from None


def parse_json(path: Path, text: str) -> Any:
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputError(f"JSON syntax error at line {exc.lineno}, column {exc.colno}: {exc.msg}",
                         file=str(path), hint="fix the JSON syntax") from None


def yaml_data(text: str) -> Any:
    """``yaml.safe_load(text)``, parsed by libyaml when PyYAML has it (the same constructor, so
    the same objects, 5-10x faster on a world of many vertices). On a syntax error the pure
    Python parser runs again, so that messages (line, column, problem) are the same either way."""
    loader = getattr(yaml, "CSafeLoader", None)
    if loader is not None:
        try:
            return yaml.load(text, Loader=loader)  # noqa: S506 - CSafeLoader is the safe loader
        except yaml.YAMLError:
            pass
    return yaml.safe_load(text)


def parse_yaml(path: Path, text: str) -> Any:
    try:
        return yaml_data(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or str(exc)
        raise InputError(f"YAML syntax error{where}: {problem}", file=str(path),
                         hint="fix the YAML syntax: indentation, colons, quotes") from None


def is_number(v: Any) -> bool:
    """A finite int or float (not a bool)."""
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def position(v: Any, path: Path, field: str | None) -> Point:
    """A GeoJSON-style position ``[x, y]`` or ``[x, y, z]`` (z dropped), finite."""
    if isinstance(v, (list, tuple)) and len(v) == 3 and is_number(v[2]) and math.isfinite(v[2]):
        v = v[:2]
    return check_point(v, file=str(path), field=field or "position")


def positions(v: Any, path: Path, field: str | None, min_count: int) -> list[Point]:
    if not isinstance(v, list):
        raise InputError("expected a list of positions [[x, y], ...]", file=str(path), field=field)
    if len(v) < min_count:
        raise InputError(f"expected at least {min_count} positions, got {len(v)}", file=str(path),
                         field=field)
    return [position(p, path, f"{field}.{i}" if field else str(i)) for i, p in enumerate(v)]


