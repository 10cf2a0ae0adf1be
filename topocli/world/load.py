"""Read a world file of any supported format: ``load_world`` picks the reader from the file's
extension and content (``yaml_world``, ``geojson``, ``map_server``, ``movingai``) and returns a
validated ``World``; every problem with the input is one ``InputError`` naming the file and the
field (exit code 2). Grid maps become a world whose obstacles are the map's holes
(``holes.grid_holes``) and which carries the blocked cells as a ``Raster``.
"""

from __future__ import annotations

import math
from pathlib import Path

from topocli.errors import InputError
from topocli.world.geojson import load_geojson
from topocli.world.model import World
from topocli.world.reading import parse_json, parse_yaml, positions, read_text
from topocli.world.yaml_world import world_from_mapping

Point = tuple[float, float]

#: Keys that only a map_server YAML has: a mapping with one of them and no workspace is read
#: as map_server, so that a missing ``image`` is reported as such.
_MAP_SERVER_ONLY = frozenset({"origin", "negate", "occupied_thresh", "free_thresh", "mode"})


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
        Grid maps only: a point of the free component that the holes are taken around
        (grid maps carry no robots; default: the largest free component; a note says which).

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
    text = read_text(path)
    # The grid readers are imported only for grid maps (lazy for start-up speed: they pull in
    # the hole tracing, which a YAML or GeoJSON world never needs).
    if suffix == ".map" or text.lstrip().startswith("type "):
        from topocli.world.movingai import load_movingai

        return load_movingai(path, text, min_obstacle_area, start)
    if suffix in (".geojson", ".json"):
        data = parse_json(path, text)
        if suffix == ".geojson" or (isinstance(data, dict) and data.get("type") == "FeatureCollection"):
            return load_geojson(path, data)
        return world_from_mapping(path, data)
    data = parse_yaml(path, text)
    if isinstance(data, dict) and ("image" in data or ("workspace" not in data and _MAP_SERVER_ONLY & set(data))):
        from topocli.world.map_server import load_map_server

        return load_map_server(path, data, min_obstacle_area, start)
    if isinstance(data, dict) and data.get("type") == "FeatureCollection":
        return load_geojson(path, data)
    return world_from_mapping(path, data)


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
    data = parse_json(path, read_text(path))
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
    if isinstance(coords, list):
        for i, v in enumerate(coords):
            if isinstance(v, list) and len(v) == 3:
                raise InputError("a position has a third coordinate; paths are planar", file=str(path),
                                 field=f"{field}.{i}" if field else str(i), hint="give [x, y] pairs")
    return positions(coords, path, field, min_count=2)


