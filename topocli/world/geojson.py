"""GeoJSON worlds: a FeatureCollection whose features carry a ``role`` (workspace, obstacle,
start, goal, cable, basket); world settings sit in the collection's (or the workspace's) properties,
and so do the cable-robot ``teams`` of `separate --teams` (same form as in a YAML world)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from topocli.errors import InputError, from_validation
from topocli.world.geometry import check_obstacles
from topocli.world.model import Basket, DiskObstacle, Grid, PolygonObstacle, Robot, World, Workspace
from topocli.world.reading import position, positions

Point = tuple[float, float]

_GEOJSON_WORLD_KEYS = ("ray_direction", "resolution", "connectivity", "name", "teams")


def _feature_props(feat: dict[str, Any]) -> dict[str, Any]:
    """Properties of a feature: RFC 7946 ``properties`` plus the feature's ``id`` member."""
    props = feat.get("properties")
    props = dict(props) if isinstance(props, dict) else {}
    if "id" in feat and "id" not in props:
        props["id"] = feat["id"]
    return props


def load_geojson(path: Path, data: Any) -> World:
    """The World of a parsed GeoJSON FeatureCollection."""
    file = str(path)
    if not isinstance(data, dict) or data.get("type") != "FeatureCollection":
        got = data.get("type") if isinstance(data, dict) else type(data).__name__
        raise InputError(f"expected a GeoJSON FeatureCollection, got {got!r}", file=file, field="type",
                         hint="wrap the features in {\"type\": \"FeatureCollection\", \"features\": [...]}")
    feats = data.get("features")
    if not isinstance(feats, list):
        raise InputError("a FeatureCollection needs a list of features", file=file, field="features")

    settings: dict[str, Any] = {}
    top_props = data.get("properties") if isinstance(data.get("properties"), dict) else {}
    for key in _GEOJSON_WORLD_KEYS:
        if key in data:
            settings[key] = (data[key], key)
        elif key in top_props:
            settings[key] = (top_props[key], f"properties.{key}")

    workspace: Workspace | None = None
    obstacles: list[PolygonObstacle | DiskObstacle] = []
    ob_fields: list[list[str]] = []
    robots: dict[str, dict[str, Any]] = {}
    robot_fields: dict[str, str] = {}
    cable: list[Point] | None = None
    baskets: list[Basket] = []

    for i, feat in enumerate(feats):
        fp = f"features.{i}"
        if not isinstance(feat, dict) or feat.get("type") != "Feature":
            raise InputError("expected a GeoJSON Feature", file=file, field=f"{fp}.type",
                             hint="each entry of features is {\"type\": \"Feature\", \"geometry\": ..., "
                                  "\"properties\": ...}")
        geom = feat.get("geometry")
        props = _feature_props(feat)
        role = props.get("role")
        gtype = geom.get("type") if isinstance(geom, dict) else None
        if role is None:
            raise InputError("feature has no role", file=file, field=f"{fp}.properties.role",
                             hint="set role to workspace, obstacle, start, goal or cable")
        if gtype is None:
            raise InputError("feature has no geometry", file=file, field=f"{fp}.geometry")
        coords = geom.get("coordinates")
        cfield = f"{fp}.geometry.coordinates"

        if role == "workspace":
            if gtype != "Polygon":
                raise InputError(f"the workspace must be a Polygon, got {gtype}", file=file,
                                 field=f"{fp}.geometry.type", hint="give the workspace rectangle")
            if workspace is not None:
                raise InputError("a second workspace", file=file, field=fp,
                                 hint="give exactly one feature with role workspace")
            ring = _ring(coords, path, cfield)
            if len(coords) > 1:
                raise InputError("the workspace has interior rings", file=file, field=f"{cfield}.1",
                                 hint="give the workspace as a plain rectangle; put enclosed areas in "
                                      "obstacles")
            workspace = _rectangle(ring, path, cfield)
            for key in _GEOJSON_WORLD_KEYS:
                if key in props and key not in settings:
                    settings[key] = (props[key], f"{fp}.properties.{key}")
        elif role == "obstacle":
            common = {k: props[k] for k in ("id", "kind", "ref_point") if k in props}
            if "id" in common and common["id"] is not None:
                common["id"] = str(common["id"])
            try:
                if gtype == "Polygon":
                    ring = _ring(coords, path, cfield)
                    inner = [_ring(coords, path, cfield, k)[:-1] for k in range(1, len(coords))]
                    ob: PolygonObstacle | DiskObstacle = PolygonObstacle(points=ring[:-1], holes=inner,
                                                                         **common)
                elif gtype == "Point":
                    if "radius" not in props:
                        raise InputError("a Point obstacle needs a radius", file=file,
                                         field=f"{fp}.properties.radius",
                                         hint="add \"radius\": r (metres) to its properties")
                    ob = DiskObstacle(center=position(coords, path, cfield), radius=props["radius"],
                                      **common)
                else:
                    raise InputError(f"an obstacle must be a Polygon or a Point, got {gtype}", file=file,
                                     field=f"{fp}.geometry.type",
                                     hint="split a MultiPolygon into one Polygon feature per part")
            except ValidationError as exc:
                raise from_validation(exc, file=str(path), what="world", prefix=f"{fp}.properties") from None
            obstacles.append(ob)
            ob_fields.append([f"{cfield}.{k}" for k in range(len(coords))] if gtype == "Polygon" else [cfield])
        elif role in ("start", "goal"):
            if gtype != "Point":
                raise InputError(f"a {role} must be a Point, got {gtype}", file=file,
                                 field=f"{fp}.geometry.type")
            rid = str(props.get("robot", "robot"))
            rec = robots.setdefault(rid, {"id": rid})
            robot_fields.setdefault(rid, fp)
            if role in rec:
                raise InputError(f"robot {rid!r} has a second {role}", file=file, field=fp,
                                 hint="give each robot one start and one goal; set \"robot\" to tell "
                                      "robots apart")
            rec[role] = position(coords, path, cfield)
            if "radius" in props:
                if "radius" in rec and rec["radius"] != props["radius"]:
                    raise InputError(f"robot {rid!r} is given two radii", file=file,
                                     field=f"{fp}.properties.radius", hint="give the radius once, on its start")
                rec["radius"] = props["radius"]
        elif role == "basket":
            if gtype != "Polygon":
                raise InputError(f"a basket must be a Polygon, got {gtype}", file=file,
                                 field=f"{fp}.geometry.type", hint="give the basket's outline as a Polygon")
            ring = _ring(coords, path, cfield)
            try:
                baskets.append(Basket(id=str(props.get("id", f"basket{len(baskets) + 1}")),
                                      kind=props.get("kind"), polygon=ring[:-1]))
            except ValidationError as exc:
                raise from_validation(exc, file=str(path), what="world", prefix=f"{fp}.properties") from None
        elif role == "cable":
            if gtype != "LineString":
                raise InputError(f"a cable must be a LineString, got {gtype}", file=file,
                                 field=f"{fp}.geometry.type")
            if cable is not None:
                raise InputError("a second cable", file=file, field=fp, hint="give at most one cable")
            cable = positions(coords, path, cfield, min_count=2)
        else:
            raise InputError(f"unknown role {role!r}", file=file, field=f"{fp}.properties.role",
                             hint="role is one of workspace, obstacle, start, goal, cable, basket")

    if workspace is None:
        raise InputError("no workspace", file=file, field="features",
                         hint="add a Polygon feature with \"role\": \"workspace\" (the rectangle)")

    robot_models = []
    for rid, rec in robots.items():
        try:
            robot_models.append(Robot(**rec))
        except ValidationError as exc:
            raise from_validation(exc, file=str(path), what="world",
                                  prefix=f"{robot_fields[rid]}.properties") from None

    kwargs: dict[str, Any] = {"workspace": workspace, "obstacles": obstacles, "robots": robot_models,
                              "cable": cable, "name": path.stem, "baskets": baskets}
    grid: dict[str, Any] = {}
    where: dict[str, str] = {}
    for key, (value, field) in settings.items():
        where[key] = field
        if key in ("resolution", "connectivity"):
            grid[key] = value
        else:
            kwargs[key] = value
    try:
        if grid:
            kwargs["grid"] = Grid(**grid)
        world = World(**kwargs)
    except ValidationError as exc:
        # Name the GeoJSON member the bad setting came from (e.g. properties.connectivity).
        loc = exc.errors(include_url=False)[0]["loc"]
        key = str(loc[0]) if loc else ""
        if key in where:
            parent = where[key].rpartition(".")[0]
            raise from_validation(exc, file=str(path), what="world", prefix=parent) from None
        raise from_validation(exc, file=str(path), what="world") from None
    check_obstacles(world, file=str(path), fields=ob_fields)
    return world


def _ring(coords: Any, path: Path, field: str, k: int = 0) -> list[Point]:
    """Ring ``k`` (0: the exterior) of a GeoJSON Polygon's coordinates, closed, as given."""
    if not isinstance(coords, list) or not coords:
        raise InputError("a Polygon needs a list of rings", file=str(path), field=field,
                         hint="coordinates: [[[x, y], ...]] with the first ring the exterior")
    ring = positions(coords[k], path, f"{field}.{k}", min_count=4)
    if ring[0] != ring[-1]:
        raise InputError("the ring is not closed", file=str(path), field=f"{field}.{k}",
                         hint="repeat the first position at the end, as RFC 7946 section 3.1.6 requires")
    return ring


def _rectangle(ring: list[Point], path: Path, field: str) -> Workspace:
    xs = [p[0] for p in ring]
    ys = [p[1] for p in ring]
    xmin, xmax, ymin, ymax = min(xs), max(xs), min(ys), max(ys)
    on_edge = all((x in (xmin, xmax)) or (y in (ymin, ymax)) for x, y in ring)
    area = 0.5 * abs(sum(ring[k][0] * ring[k + 1][1] - ring[k + 1][0] * ring[k][1]
                         for k in range(len(ring) - 1)))
    box = (xmax - xmin) * (ymax - ymin)
    if box <= 0 or not on_edge or not math.isclose(area, box, rel_tol=1e-9):
        raise InputError("the workspace is not an axis-aligned rectangle", file=str(path),
                         field=f"{field}.0",
                         hint="give its four corners, e.g. [[0,0],[10,0],[10,5],[0,5],[0,0]]")
    return Workspace(xmin=xmin, ymin=ymin, xmax=xmax, ymax=ymax)


