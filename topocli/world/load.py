"""World readers: the YAML world format, GeoJSON, ROS map_server YAML+PGM and MovingAI ``.map``.

``load_world`` picks the reader from the file's extension and content and returns a
validated ``World``. Every problem with the input becomes one ``InputError`` that names
the file and the field (exit code 2).

Grid maps (map_server, MovingAI) become a world whose workspace is the map's extent and
whose obstacles are the *holes* of the map: the 8-connected components of blocked cells
that do not touch the map border, each as a polygon (the exterior ring of the union of
its cells) with a reference point at the centre of one of its cells. The blocked cells
themselves are attached as a ``Raster`` (row 0 at the bottom), together with notes that
say how many holes were found and how many small components were ignored.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from pydantic import BaseModel, ValidationError

from topocli.errors import InputError
from topocli.world.geometry import check_obstacles
from topocli.world.model import (
    DiskObstacle,
    Grid,
    PolygonObstacle,
    Raster,
    Robot,
    World,
    Workspace,
)

Point = tuple[float, float]

#: Default minimum hole area, in cells (multiplied by resolution squared).
DEFAULT_MIN_HOLE_CELLS = 4

_CROSS = np.array([[0, 1, 0], [1, 1, 1], [0, 1, 0]], dtype=bool)
_MOVINGAI_FREE = frozenset(".GS")
_MOVINGAI_BLOCKED = frozenset("@OTW")


# --------------------------------------------------------------------------- dispatch


def load_world(path: Path, *, min_obstacle_area: float | None = None,
               start: tuple[float, float] | None = None) -> World:
    """Read a world file of any supported format.

    Parameters
    ----------
    path
        A YAML world (``.yaml``/``.yml``/``.json``), a GeoJSON FeatureCollection
        (``.geojson``, or ``.json`` whose top-level type is ``FeatureCollection``), a ROS
        map_server YAML (a YAML mapping with an ``image`` key) or a MovingAI ``.map``.
    min_obstacle_area
        Grid maps only: obstacle components whose area (cells times resolution squared) is
        below this are ignored for topology (they stay blocked in the raster). Default:
        the area of 4 cells.
    start
        Grid maps only: the start whose free component defines the holes (default: the
        world's first robot's start, else the largest free component).

    Returns
    -------
    World
        The validated world; grid maps also carry ``world.raster`` and ``world.notes``.

    Raises
    ------
    InputError
        On a missing or unreadable file, a syntax error, an unknown or invalid field, or
        degenerate geometry; the error names the file and the field.
    """
    path = Path(path)
    if min_obstacle_area is not None and not (min_obstacle_area >= 0 and math.isfinite(min_obstacle_area)):
        raise InputError("must be a finite number >= 0", field="--min-obstacle-area",
                         hint="give an area in square metres, e.g. 0.04")
    suffix = path.suffix.lower()
    if suffix in (".pgm", ".png", ".bmp") and path.is_file():
        raise InputError("an image alone is not a world", file=str(path),
                         hint="give the map_server YAML that names this image")
    text = _read_text(path)
    if suffix == ".map" or text.lstrip().startswith("type "):
        return _load_movingai(path, text, min_obstacle_area)
    if suffix in (".geojson", ".json"):
        data = _parse_json(path, text)
        if suffix == ".geojson" or (isinstance(data, dict) and data.get("type") == "FeatureCollection"):
            return _load_geojson(path, data)
        return _world_from_mapping(path, data)
    data = _parse_yaml(path, text)
    if isinstance(data, dict) and "image" in data:
        return _load_map_server(path, data, min_obstacle_area)
    if isinstance(data, dict) and data.get("type") == "FeatureCollection":
        return _load_geojson(path, data)
    return _world_from_mapping(path, data)


def load_path(path: Path) -> list[Point]:
    """Read a polyline for ``topocli signature --path FILE``.

    Parameters
    ----------
    path
        A JSON file holding either a list of ``[x, y]`` pairs or a GeoJSON LineString: a
        bare geometry, a Feature, or a FeatureCollection with exactly one LineString.

    Returns
    -------
    list of (float, float)
        The vertices of the polyline, at least two.

    Raises
    ------
    InputError
        When the file is missing, is not JSON, or holds anything else.
    """
    path = Path(path)
    data = _parse_json(path, _read_text(path))
    field = None
    if isinstance(data, dict):
        kind = data.get("type")
        if kind == "FeatureCollection":
            feats = data.get("features")
            if not isinstance(feats, list):
                raise InputError("a FeatureCollection needs a list of features", file=str(path),
                                 field="features")
            lines = [i for i, f in enumerate(feats) if isinstance(f, dict)
                     and isinstance(f.get("geometry"), dict) and f["geometry"].get("type") == "LineString"]
            if len(lines) != 1:
                raise InputError(f"expected exactly one LineString feature, found {len(lines)}",
                                 file=str(path), field="features",
                                 hint="keep only the path's LineString in the file")
            field = f"features.{lines[0]}.geometry.coordinates"
            coords = feats[lines[0]]["geometry"].get("coordinates")
        elif kind == "Feature":
            geom = data.get("geometry")
            if not isinstance(geom, dict) or geom.get("type") != "LineString":
                raise InputError("the Feature's geometry is not a LineString", file=str(path),
                                 field="geometry", hint="a path is a GeoJSON LineString")
            field = "geometry.coordinates"
            coords = geom.get("coordinates")
        elif kind == "LineString":
            field = "coordinates"
            coords = data.get("coordinates")
        else:
            raise InputError(f"unsupported JSON object of type {kind!r}", file=str(path), field="type",
                             hint="give a list of [x, y] pairs or a GeoJSON LineString")
    elif isinstance(data, list):
        coords = data
    else:
        raise InputError("not a path", file=str(path),
                         hint="give a list of [x, y] pairs or a GeoJSON LineString")
    pts = _positions(coords, path, field, min_count=2)
    return pts


# --------------------------------------------------------------------------- helpers


def _read_text(path: Path) -> str:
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


def _parse_json(path: Path, text: str) -> Any:
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputError(f"JSON syntax error at line {exc.lineno}, column {exc.colno}: {exc.msg}",
                         file=str(path), hint="fix the JSON syntax") from None


def _parse_yaml(path: Path, text: str) -> Any:
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or str(exc)
        raise InputError(f"YAML syntax error{where}: {problem}", file=str(path),
                         hint="fix the YAML syntax: indentation, colons, quotes") from None


def _loc_to_field(loc: tuple[Any, ...], prefix: str = "") -> str:
    """Dotted field path of a pydantic error location, without discriminator tags."""
    parts: list[str] = []
    for i, p in enumerate(loc):
        # A discriminated union adds its tag ('polygon', 'disk') after the list index.
        if i > 0 and isinstance(loc[i - 1], int) and p in ("polygon", "disk") and i + 1 < len(loc):
            continue
        parts.append(str(p))
    dotted = ".".join(parts)
    if prefix:
        return f"{prefix}.{dotted}" if dotted else prefix
    return dotted


def _validation_error(exc: ValidationError, path: Path, prefix: str = "",
                      model: type[BaseModel] | None = None) -> InputError:
    """Turn a pydantic ValidationError into one InputError (the first problem, and a count)."""
    errs = exc.errors(include_url=False)
    err = errs[0]
    field = _loc_to_field(tuple(err["loc"]), prefix) or None
    kind = err["type"]
    msg = err["msg"]
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, "):]
    hint: str | None
    if kind == "extra_forbidden":
        name = str(err["loc"][-1]) if err["loc"] else "?"
        msg = f"unknown field {name!r}"
        hint = "remove it or fix its spelling; `topocli schema` lists the allowed fields"
    elif kind == "missing":
        hint = "add this field"
    elif kind == "union_tag_not_found":
        msg = "obstacle has no 'type'"
        hint = "add `type: polygon` with points, or `type: disk` with center and radius"
    elif kind == "union_tag_invalid":
        hint = "type must be polygon or disk"
    elif kind in ("greater_than", "greater_than_equal", "less_than", "less_than_equal"):
        hint = f"got {err.get('input')!r}"
    else:
        hint = "see `topocli schema` for the world format"
    if len(errs) > 1:
        msg += f" (and {len(errs) - 1} more problem{'s' if len(errs) > 2 else ''})"
    return InputError(msg, file=str(path), field=field, hint=hint)


def _world_from_mapping(path: Path, data: Any) -> World:
    if data is None:
        raise InputError("the file is empty", file=str(path), hint="a world needs at least a workspace")
    if not isinstance(data, dict):
        raise InputError(f"expected a mapping of fields at the top level, got {type(data).__name__}",
                         file=str(path), hint="start with `workspace: {xmin: ..., ...}`")
    try:
        world = World.model_validate(data)
    except ValidationError as exc:
        raise _validation_error(exc, path) from None
    check_obstacles(world, file=str(path))
    return world


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _position(v: Any, path: Path, field: str | None) -> Point:
    if not (isinstance(v, (list, tuple)) and len(v) in (2, 3) and all(_is_number(c) for c in v)):
        raise InputError(f"expected a position [x, y], got {json.dumps(v)[:60]}", file=str(path),
                         field=field, hint="positions are [x, y] in metres")
    return (float(v[0]), float(v[1]))


def _positions(v: Any, path: Path, field: str | None, min_count: int) -> list[Point]:
    if not isinstance(v, list):
        raise InputError("expected a list of positions [[x, y], ...]", file=str(path), field=field)
    if len(v) < min_count:
        raise InputError(f"expected at least {min_count} positions, got {len(v)}", file=str(path),
                         field=field)
    return [_position(p, path, f"{field}.{i}" if field else str(i)) for i, p in enumerate(v)]


# --------------------------------------------------------------------------- GeoJSON

_GEOJSON_WORLD_KEYS = ("ray_direction", "resolution", "connectivity", "name")


def _feature_props(feat: dict[str, Any]) -> dict[str, Any]:
    """Properties of a feature: RFC 7946 ``properties`` plus the feature's ``id`` member."""
    props = feat.get("properties")
    props = dict(props) if isinstance(props, dict) else {}
    if "id" in feat and "id" not in props:
        props["id"] = feat["id"]
    return props


def _load_geojson(path: Path, data: Any) -> World:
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
    ob_fields: list[str] = []
    robots: dict[str, dict[str, Any]] = {}
    robot_fields: dict[str, str] = {}
    cable: list[Point] | None = None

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
                    ob: PolygonObstacle | DiskObstacle = PolygonObstacle(points=ring[:-1], **common)
                elif gtype == "Point":
                    if "radius" not in props:
                        raise InputError("a Point obstacle needs a radius", file=file,
                                         field=f"{fp}.properties.radius",
                                         hint="add \"radius\": r (metres) to its properties")
                    ob = DiskObstacle(center=_position(coords, path, cfield), radius=props["radius"],
                                      **common)
                else:
                    raise InputError(f"an obstacle must be a Polygon or a Point, got {gtype}", file=file,
                                     field=f"{fp}.geometry.type",
                                     hint="split a MultiPolygon into one Polygon feature per part")
            except ValidationError as exc:
                raise _validation_error(exc, path, prefix=f"{fp}.properties") from None
            obstacles.append(ob)
            ob_fields.append(cfield)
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
            rec[role] = _position(coords, path, cfield)
            if "radius" in props:
                if "radius" in rec and rec["radius"] != props["radius"]:
                    raise InputError(f"robot {rid!r} is given two radii", file=file,
                                     field=f"{fp}.properties.radius", hint="give the radius once, on its start")
                rec["radius"] = props["radius"]
        elif role == "cable":
            if gtype != "LineString":
                raise InputError(f"a cable must be a LineString, got {gtype}", file=file,
                                 field=f"{fp}.geometry.type")
            if cable is not None:
                raise InputError("a second cable", file=file, field=fp, hint="give at most one cable")
            cable = _positions(coords, path, cfield, min_count=2)
        else:
            raise InputError(f"unknown role {role!r}", file=file, field=f"{fp}.properties.role",
                             hint="role is one of workspace, obstacle, start, goal, cable")

    if workspace is None:
        raise InputError("no workspace", file=file, field="features",
                         hint="add a Polygon feature with \"role\": \"workspace\" (the rectangle)")

    robot_models = []
    for rid, rec in robots.items():
        try:
            robot_models.append(Robot(**rec))
        except ValidationError as exc:
            raise _validation_error(exc, path, prefix=f"{robot_fields[rid]}.properties") from None

    kwargs: dict[str, Any] = {"workspace": workspace, "obstacles": obstacles, "robots": robot_models,
                              "cable": cable, "name": path.stem}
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
            raise _validation_error(exc, path, prefix=parent) from None
        raise _validation_error(exc, path) from None
    check_obstacles(world, file=str(path), fields=ob_fields)
    return world


def _ring(coords: Any, path: Path, field: str) -> list[Point]:
    """The exterior ring of a GeoJSON Polygon's coordinates, closed, as given."""
    if not isinstance(coords, list) or not coords:
        raise InputError("a Polygon needs a list of rings", file=str(path), field=field,
                         hint="coordinates: [[[x, y], ...]] with the first ring the exterior")
    ring = _positions(coords[0], path, f"{field}.0", min_count=4)
    if ring[0] != ring[-1]:
        raise InputError("the ring is not closed", file=str(path), field=f"{field}.0",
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


# --------------------------------------------------------------------------- grid maps


def _read_pgm(path: Path) -> tuple[np.ndarray, int]:
    """Read a binary (P5) or ASCII (P2) PGM, 8- or 16-bit: (integer pixel values, maxval)."""
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise InputError(f"cannot read the image: {exc.strerror}", file=str(path)) from None
    magic = raw[:2]
    if magic not in (b"P5", b"P2"):
        return _read_image_pillow(path)
    # Header: magic, width, height, maxval, separated by whitespace and '#' comments.
    pos = 2
    fields: list[int] = []
    n = len(raw)
    while len(fields) < 3:
        while pos < n and raw[pos:pos + 1].isspace():
            pos += 1
        if pos < n and raw[pos:pos + 1] == b"#":
            while pos < n and raw[pos:pos + 1] not in (b"\n", b"\r"):
                pos += 1
            continue
        m = re.match(rb"\d+", raw[pos:pos + 20])
        if m is None:
            raise InputError("bad PGM header", file=str(path), field="header",
                             hint="expected width, height and maxval after P5/P2")
        fields.append(int(m.group()))
        pos += m.end()
    width, height, maxval = fields
    if width <= 0 or height <= 0 or not (0 < maxval < 65536):
        raise InputError(f"bad PGM header: width {width}, height {height}, maxval {maxval}",
                         file=str(path), field="header")
    if magic == b"P5":
        pos += 1  # exactly one whitespace byte before the raster
        dtype = np.dtype(">u2") if maxval > 255 else np.dtype("u1")
        count = width * height
        if n - pos < count * dtype.itemsize:
            raise InputError(f"PGM data is truncated: expected {width}x{height} pixels",
                             file=str(path), field="data")
        img = np.frombuffer(raw, dtype=dtype, count=count, offset=pos).reshape(height, width)
    else:
        body = re.sub(rb"#[^\n\r]*", b" ", raw[pos:])
        try:
            vals = np.array(body.split(), dtype=np.int64)
        except ValueError:
            raise InputError("PGM (P2) data has a non-number", file=str(path), field="data") from None
        if vals.size < width * height:
            raise InputError(f"PGM data is truncated: expected {width}x{height} pixels",
                             file=str(path), field="data")
        img = vals[: width * height].reshape(height, width)
    if img.max(initial=0) > maxval:
        raise InputError(f"PGM pixel values exceed maxval {maxval}", file=str(path), field="data")
    return img.astype(np.int64), maxval


def _read_image_pillow(path: Path) -> tuple[np.ndarray, int]:
    try:
        from PIL import Image

        with Image.open(path) as im:
            mode = im.mode
            if mode.startswith("I;16"):
                return np.asarray(im, dtype=np.int64), 65535
            return np.asarray(im.convert("L"), dtype=np.int64), 255
    except Exception as exc:  # noqa: BLE001 - any decoder failure is the user's file
        raise InputError(f"cannot read the image ({exc.__class__.__name__}: {exc})", file=str(path),
                         hint="map_server images here are PGM (P5 or P2), PNG or BMP") from None


def _num(data: dict[str, Any], key: str, path: Path, default: float | None = None) -> float:
    if key not in data:
        if default is None:
            raise InputError(f"missing '{key}'", file=str(path), field=key, hint="add it to the map YAML")
        return default
    v = data[key]
    if not _is_number(v):
        raise InputError(f"expected a number, got {v!r}", file=str(path), field=key)
    return float(v)


_MAP_SERVER_KEYS = {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode"}


def _load_map_server(path: Path, data: dict[str, Any], min_obstacle_area: float | None) -> World:
    file = str(path)
    # map_server itself ignores other keys, and real map files carry some: so do we, and say so.
    unknown = sorted(str(k) for k in data if k not in _MAP_SERVER_KEYS)
    image = data["image"]
    if not isinstance(image, str) or not image:
        raise InputError("expected an image file name", file=file, field="image")
    res = _num(data, "resolution", path)
    if res <= 0:
        raise InputError("must be > 0", file=file, field="resolution", hint="metres per pixel")
    origin = data.get("origin", [0.0, 0.0, 0.0])
    if not (isinstance(origin, list) and len(origin) in (2, 3) and all(_is_number(v) for v in origin)):
        raise InputError(f"expected [x, y, yaw], got {origin!r}", file=file, field="origin")
    if len(origin) == 3 and origin[2] != 0:
        raise InputError(f"a rotated map (yaw {origin[2]}) is not supported", file=file, field="origin.2",
                         hint="set yaw to 0 (rotate the image instead)")
    negate = data.get("negate", 0)
    if negate not in (0, 1, True, False):
        raise InputError(f"expected 0 or 1, got {negate!r}", file=file, field="negate")
    occ_t = _num(data, "occupied_thresh", path, 0.65)
    free_t = _num(data, "free_thresh", path, 0.196)
    if not (0 <= free_t <= occ_t <= 1):
        raise InputError(f"need 0 <= free_thresh ({free_t}) <= occupied_thresh ({occ_t}) <= 1", file=file,
                         field="free_thresh")
    mode = data.get("mode", "trinary")
    if mode not in ("trinary", "scale", "raw"):
        raise InputError(f"unknown mode {mode!r}", file=file, field="mode",
                         hint="mode is trinary, scale or raw")

    img_path = Path(image) if Path(image).is_absolute() else path.parent / image
    if not img_path.is_file():
        raise InputError(f"image {image!r} not found next to the YAML", file=file, field="image",
                         hint=f"expected it at {img_path}")
    value, maxval = _read_pgm(img_path)
    if mode == "raw":
        # Raw: the pixel value is the occupancy in percent (0 free, 100 occupied, 255 unknown).
        free = value < free_t * 100.0
    else:
        # As ROS 1 computes it: p = (maxval - v) / maxval, or v / maxval when negated.
        p = value / float(maxval) if negate else (maxval - value) / float(maxval)
        # ROS 1 map_server: strict comparisons; anything neither free nor occupied is unknown
        # (trinary) or an intermediate cost (scale). Both count as blocked.
        free = p < free_t
    blocked = ~free[::-1]  # image row 0 is the top; raster row 0 is the bottom
    h, w = blocked.shape
    name = path.stem
    desc = (f"map_server {path.name}: {w}x{h} cells at {res:g} m, origin ({origin[0]:g}, {origin[1]:g}), "
            f"mode {mode}; unknown counts as blocked")
    world = _grid_world(name, blocked, (float(origin[0]), float(origin[1])), res, min_obstacle_area, desc)
    if unknown:
        world.notes.append(f"unused map_server fields: {', '.join(unknown)}")
    return world


def _load_movingai(path: Path, text: str, min_obstacle_area: float | None) -> World:
    file = str(path)
    lines = text.splitlines()
    header: dict[str, str] = {}
    k = 0
    while k < len(lines):
        line = lines[k].strip()
        k += 1
        if not line:
            continue
        if line == "map":
            break
        key, _, value = line.partition(" ")
        if key not in ("type", "height", "width"):
            raise InputError(f"unexpected header line {line[:40]!r}", file=file, field=f"line {k}",
                             hint="a MovingAI map starts with type, height, width and map")
        header[key] = value.strip()
    else:
        raise InputError("no 'map' line", file=file, field="header",
                         hint="the header ends with a line `map`")
    for key in ("type", "height", "width"):
        if key not in header:
            raise InputError(f"missing '{key}' in the header", file=file, field=key)
    if header["type"] != "octile":
        raise InputError(f"unsupported map type {header['type']!r}", file=file, field="type",
                         hint="only `type octile` maps are read")
    try:
        height, width = int(header["height"]), int(header["width"])
    except ValueError:
        raise InputError("height and width must be integers", file=file, field="height") from None
    if height <= 0 or width <= 0:
        raise InputError("height and width must be positive", file=file, field="height")
    rows = [ln.rstrip() for ln in lines[k:]]
    while rows and not rows[-1]:
        rows.pop()
    if len(rows) != height:
        raise InputError(f"expected {height} rows, found {len(rows)}", file=file, field="map",
                         hint="the height in the header must match the rows")
    for r, row in enumerate(rows):
        if len(row) != width:
            raise InputError(f"row {r} has {len(row)} cells, expected {width}", file=file,
                             field=f"map.row {r}")
    chars = np.frombuffer("".join(rows).encode("latin-1", "replace"), dtype="S1").reshape(height, width)
    blocked_img = np.isin(chars, [c.encode() for c in _MOVINGAI_BLOCKED])
    free_img = np.isin(chars, [c.encode() for c in _MOVINGAI_FREE])
    bad = ~(blocked_img | free_img)
    if bad.any():
        r, c = map(int, np.argwhere(bad)[0])
        raise InputError(f"unknown cell character {rows[r][c]!r} at column {c}", file=file,
                         field=f"map.row {r}", hint="cells are . G S (free) or @ O T W (blocked)")
    blocked = blocked_img[::-1]  # benchmark row 0 is the top
    desc = (f"MovingAI {path.name}: {width}x{height} cells; cell (col, row) has its centre at "
            f"(col + 0.5, {height} - row - 0.5)")
    return _grid_world(path.stem, blocked, (0.0, 0.0), 1.0, min_obstacle_area, desc)


def _grid_world(name: str, blocked: np.ndarray, origin: Point, res: float,
                min_obstacle_area: float | None, desc: str) -> World:
    """Build the World of an occupancy grid (``blocked`` with row 0 at the bottom)."""
    blocked = np.ascontiguousarray(blocked, dtype=bool)
    h, w = blocked.shape
    min_area = DEFAULT_MIN_HOLE_CELLS * res * res if min_obstacle_area is None else min_obstacle_area
    holes, n_small = grid_holes(blocked, origin, res, min_area)
    x0, y0 = origin
    world = World(
        name=name,
        workspace=Workspace(xmin=x0, ymin=y0, xmax=x0 + w * res, ymax=y0 + h * res),
        obstacles=holes,
        grid=Grid(resolution=res, connectivity=8),
    )
    notes = [
        desc,
        f"holes: {len(holes)} obstacle components do not touch the border and got reference points"
        + (f" ({holes[0].id}..{holes[-1].id})" if holes else ""),
        f"ignored: {n_small} components below {min_area:g} m^2 (they stay blocked)",
    ]
    return world.with_raster(Raster(occupied=blocked, origin=(x0, y0), resolution=res), notes)


def grid_holes(blocked: np.ndarray, origin: Point, res: float,
               min_area: float) -> tuple[list[PolygonObstacle], int]:
    """Obstacle polygons for the holes of an occupancy grid.

    Parameters
    ----------
    blocked
        Boolean array, ``blocked[row, col]``, row 0 at the bottom (y = origin y).
    origin
        World coordinates of the lower-left corner of cell (0, 0).
    res
        Cell size in metres.
    min_area
        Components with an area (cells times ``res**2``) below this are skipped.

    Returns
    -------
    holes : list of PolygonObstacle
        One per 8-connected blocked component that does not touch the grid border, in order
        of its lowest (row, col) cell, with ids ``H1``, ``H2``, ...; ``points`` is the exterior
        ring of the union of its cells (of its largest polygon when parts meet only at
        corners), without collinear vertices; ``ref_point`` is the centre of the component's
        cell nearest the component's centroid among the cells inside that ring.
    n_small : int
        How many such components were skipped for being smaller than ``min_area``.
    """
    from scipy import ndimage

    labels, n = ndimage.label(blocked, structure=np.ones((3, 3), dtype=int))
    if n == 0:
        return [], 0
    border = np.zeros(n + 1, dtype=bool)
    for edge in (labels[0], labels[-1], labels[:, 0], labels[:, -1]):
        border[edge] = True
    sizes = np.bincount(labels.ravel(), minlength=n + 1)
    interior = ~border
    interior[0] = False
    min_cells = min_area / (res * res)
    big = interior & (sizes >= min_cells - 1e-9)
    n_small = int(np.count_nonzero(interior & ~big))
    x0, y0 = origin
    slices = ndimage.find_objects(labels)
    holes: list[PolygonObstacle] = []
    for lab in np.flatnonzero(big):
        sl = slices[lab - 1]
        r_off, c_off = sl[0].start, sl[1].start
        mask = labels[sl] == lab
        ring, inside = _outer_ring(mask)
        cr, cc = np.nonzero(mask)
        cy = cr + 0.5
        cx = cc + 0.5
        my, mx = cy.mean(), cx.mean()
        keep = inside[cr, cc]
        cx, cy = cx[keep], cy[keep]
        k = int(np.argmin((cx - mx) ** 2 + (cy - my) ** 2))
        pts = [(x0 + (c_off + x) * res, y0 + (r_off + y) * res) for x, y in ring]
        ref = (x0 + (c_off + float(cx[k])) * res, y0 + (r_off + float(cy[k])) * res)
        holes.append(PolygonObstacle(id=f"H{len(holes) + 1}", points=pts, ref_point=ref))
    return holes, n_small


def _outer_ring(mask: np.ndarray) -> tuple[list[tuple[int, int]], np.ndarray]:
    """Exterior ring of the union of a component's cells, in cell units (x = col, y = row).

    The union of 8-connected cells falls apart into polygons that meet only at corners
    (its 4-connected pieces); the ring is that of the largest piece (first in scan order on
    ties), the same ring as ``shapely.union_all`` of the cells gives, with its collinear
    vertices dropped. Returned counter-clockwise, open, starting at its lowest-leftmost
    vertex; also returns the filled piece (cells inside the ring).
    """
    from scipy import ndimage

    pieces, npieces = ndimage.label(mask, structure=_CROSS)  # 4-connectivity
    if npieces > 1:
        counts = np.bincount(pieces.ravel())
        counts[0] = 0
        piece = pieces == int(np.argmax(counts))
    else:
        piece = mask
    # Free cells not 4-connected to the outside lie inside the exterior ring: fill them.
    # The filled piece is simply connected with no pinch vertices, so every vertex of its
    # boundary has exactly one outgoing edge (interior on the left).
    filled = ndimage.binary_fill_holes(piece, structure=_CROSS)
    h, w = filled.shape
    f = np.zeros((h + 2, w + 2), dtype=bool)
    f[1:-1, 1:-1] = filled
    core = f[1:-1, 1:-1]
    stride = w + 1  # vertex (x, y) -> y * stride + x, x in 0..w, y in 0..h
    starts: list[np.ndarray] = []
    ends: list[np.ndarray] = []
    # bottom edges (x, y) -> (x + 1, y); right (x + 1, y) -> (x + 1, y + 1);
    # top (x + 1, y + 1) -> (x, y + 1); left (x, y + 1) -> (x, y)
    for nb, (sx, sy, ex, ey) in (
        (f[:-2, 1:-1], (0, 0, 1, 0)),
        (f[1:-1, 2:], (1, 0, 1, 1)),
        (f[2:, 1:-1], (1, 1, 0, 1)),
        (f[1:-1, :-2], (0, 1, 0, 0)),
    ):
        r, c = np.nonzero(core & ~nb)
        starts.append((r + sy) * stride + c + sx)
        ends.append((r + ey) * stride + c + ex)
    start = np.concatenate(starts)
    end = np.concatenate(ends)
    out_edge = np.full((h + 1) * stride, -1, dtype=np.int64)
    out_edge[start] = np.arange(start.size)
    nxt = out_edge[end].tolist()
    e0 = int(np.argmin(start))  # lowest, then leftmost vertex: a corner of the ring
    order = [e0]
    e = nxt[e0]
    while e != e0:
        order.append(e)
        e = nxt[e]
    verts = start[np.asarray(order)]
    xs, ys = verts % stride, verts // stride
    # Drop collinear vertices: keep a vertex where the direction changes.
    dx_in = xs - np.roll(xs, 1)
    dy_in = ys - np.roll(ys, 1)
    dx_out = np.roll(xs, -1) - xs
    dy_out = np.roll(ys, -1) - ys
    corner = (dx_in != dx_out) | (dy_in != dy_out)
    ring = list(zip(xs[corner].tolist(), ys[corner].tolist()))
    return ring, filled
