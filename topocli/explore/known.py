"""Reading an exploration world: the ground truth (any format the core reads) plus the
initially known region.

The world model accepts an ``explore`` section (so `validate` reads these worlds) but leaves it
untyped beyond points; the region is validated here, from the raw file:
``explore: {known: [[x, y], ...]}`` at the top level of a YAML world or a map_server YAML,
or a GeoJSON Polygon feature with ``"role": "known"``. The rest of the file goes to the
core's loader unchanged (through a temporary copy without those parts, so that its
messages and checks stay the core's).
"""

from __future__ import annotations

import json
import math
import tempfile
from pathlib import Path
from typing import Any

from topocli.errors import InputError
from topocli.world.load import load_world
from topocli.world.model import World

Point = tuple[float, float]


Region = tuple[list[Point], list[list[Point]]]


def _region(raw: Any, file: str, field: str) -> Region:
    """A polygon ``[[x, y], ...]``, or rings ``[[[x, y], ...], [[x, y], ...], ...]``: the outer
    ring then holes (unknown islands inside the known region), as GeoJSON writes them."""
    import shapely

    if isinstance(raw, list) and raw and isinstance(raw[0], list) and raw[0] and isinstance(raw[0][0], list):
        rings = [_points(r, file, f"{field}.{i}") for i, r in enumerate(raw)]
    else:
        rings = [_points(raw, file, field)]
    poly = shapely.Polygon(rings[0], rings[1:])
    if not poly.is_valid:
        raise InputError(f"the known region is not a valid polygon ({shapely.is_valid_reason(poly)})",
                         file=file, field=field, hint="holes must lie inside the outer ring and not touch")
    return rings[0], rings[1:]


def _points(raw: Any, file: str, field: str) -> list[Point]:
    if not isinstance(raw, list) or len(raw) < 3:
        raise InputError("expected a polygon: a list of at least three [x, y] points", file=file, field=field,
                         hint="e.g. known: [[0, 0], [4, 0], [4, 3]]")
    pts = []
    for i, p in enumerate(raw):
        if not (isinstance(p, (list, tuple)) and len(p) in (2, 3)
                and all(isinstance(c, (int, float)) and not isinstance(c, bool) and math.isfinite(c) for c in p)):
            raise InputError(f"expected a point [x, y], got {json.dumps(p)[:40]}", file=file, field=f"{field}.{i}")
        pts.append((float(p[0]), float(p[1])))
    if pts[0] == pts[-1]:
        pts = pts[:-1]
    import shapely

    poly = shapely.Polygon(pts)
    if len(pts) < 3 or not poly.is_valid or poly.area <= 0:
        raise InputError("the known region is not a simple polygon", file=file, field=field,
                         hint="list the vertices of a simple polygon in order")
    return pts


def load_explore_world(path: Path, min_obstacle_area: float | None = None) -> tuple[World, Region | None]:
    """The world and its initially known region (outer ring and holes; None when the file
    gives none).

    Raises
    ------
    InputError
        On anything wrong with the file (the core's messages) or with its known region.
    """
    path = Path(path)
    file = str(path)
    suffix = path.suffix.lower()
    if suffix not in (".yaml", ".yml", ".json", ".geojson") or not path.is_file():
        return load_world(path, min_obstacle_area=min_obstacle_area), None
    text = path.read_text(encoding="utf-8", errors="replace")
    try:
        if suffix in (".json", ".geojson"):
            data = json.loads(text)
        else:
            import yaml

            data = yaml.safe_load(text)
    except Exception:  # noqa: BLE001 - the core's loader gives the syntax error its message
        return load_world(path, min_obstacle_area=min_obstacle_area), None
    if not isinstance(data, dict):
        return load_world(path, min_obstacle_area=min_obstacle_area), None
    known: Region | None = None
    if data.get("type") == "FeatureCollection" and isinstance(data.get("features"), list):
        keep = []
        for i, feat in enumerate(data["features"]):
            props = feat.get("properties") if isinstance(feat, dict) else None
            if isinstance(props, dict) and props.get("role") == "known":
                geom = feat.get("geometry") or {}
                field = f"features.{i}.geometry"
                if geom.get("type") != "Polygon" or not isinstance(geom.get("coordinates"), list) \
                        or not geom["coordinates"]:
                    raise InputError("the known region must be a Polygon", file=file, field=f"{field}.type")
                if known is not None:
                    raise InputError("a second known region", file=file, field=f"features.{i}",
                                     hint="give one Polygon with role known")
                known = _region(geom["coordinates"], file, f"{field}.coordinates")
            else:
                keep.append(feat)
        if known is None:
            return load_world(path, min_obstacle_area=min_obstacle_area), None
        data = dict(data, features=keep)
        stripped = json.dumps(data)
    else:
        if "explore" not in data:
            return load_world(path, min_obstacle_area=min_obstacle_area), None
        section = data.pop("explore")
        if not isinstance(section, dict):
            raise InputError("expected a mapping", file=file, field="explore", hint="explore: {known: [[x, y], ...]}")
        unknown = sorted(set(section) - {"known"})
        if unknown:
            raise InputError(f"unknown field {unknown[0]!r}", file=file, field=f"explore.{unknown[0]}",
                             hint="explore has one field: known")
        if "known" in section:
            known = _region(section["known"], file, "explore.known")
        import yaml

        stripped = json.dumps(data) if suffix == ".json" else yaml.safe_dump(data, sort_keys=False)
    with tempfile.TemporaryDirectory(prefix="topocli-explore-") as tmp:
        copy = Path(tmp) / path.name
        copy.write_text(stripped, encoding="utf-8")
        image = data.get("image") if isinstance(data.get("image"), str) else None
        if image and not Path(image).is_absolute():
            (Path(tmp) / image).parent.mkdir(parents=True, exist_ok=True)
            src = path.parent / image
            if src.is_file():
                (Path(tmp) / image).symlink_to(src.resolve())
        try:
            world = load_world(copy, min_obstacle_area=min_obstacle_area)
        except InputError as err:
            raise InputError(err.message, file=file, field=err.field, hint=err.hint) from None
    if world.name == copy.stem:
        world.name = path.stem
    return world, known
