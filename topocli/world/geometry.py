"""Shapely geometry of a World's obstacles, their reference points, and geometric checks.

``check_polygon`` and ``check_point`` are the one geometry validator for every input
format (worlds and scenes): whatever reads coordinates from a user's file passes them
through these, so NaN, Inf, degenerate and self-intersecting shapes are refused the same
way everywhere (``InputError``, exit 2, naming the file and the field).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from topocli.errors import InputError
from topocli.world.model import DiskObstacle, PolygonObstacle, World, Workspace

if TYPE_CHECKING:
    import shapely


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, (bool, np.bool_))


def check_point(xy: Any, *, file: str | None, field: str) -> tuple[float, float]:
    """A position ``[x, y]`` with finite coordinates, as a tuple of floats.

    Parameters
    ----------
    xy
        The value read from the file (a list or tuple of two numbers).
    file, field
        Where it came from, for the error message.

    Returns
    -------
    (float, float)

    Raises
    ------
    InputError
        When ``xy`` is not two numbers or a coordinate is NaN or infinite.
    """
    if not (isinstance(xy, (list, tuple, np.ndarray)) and len(xy) == 2 and all(_is_number(c) for c in xy)):
        shown = repr(xy)
        raise InputError(f"expected a position [x, y], got {shown[:60]}", file=file, field=field,
                         hint="positions are [x, y] in metres")
    x, y = float(xy[0]), float(xy[1])
    if not (math.isfinite(x) and math.isfinite(y)):
        raise InputError(f"coordinates must be finite numbers, got [{x}, {y}]", file=file, field=field,
                         hint="replace NaN/Inf by a coordinate in metres")
    return (x, y)


def _ring_points(points: Any, *, file: str | None, field: str) -> list[tuple[float, float]]:
    """Finite vertices of a ring, the closing vertex (if repeated) dropped."""
    if not isinstance(points, (list, tuple, np.ndarray)):
        raise InputError("expected a list of positions [[x, y], ...]", file=file, field=field,
                         hint="give the polygon's vertices in order")
    try:
        arr = np.asarray(points, dtype=None)
    except ValueError:  # ragged
        arr = np.zeros(0)
    if arr.dtype.kind == "f" and arr.ndim == 2 and arr.shape[1] == 2 and np.isfinite(arr).all():
        pts = list(map(tuple, arr.tolist()))  # the fast path: finite floats already
    else:
        pts = [check_point(p, file=file, field=f"{field}.{i}") for i, p in enumerate(points)]
    if len(pts) > 1 and pts[0] == pts[-1]:
        pts = pts[:-1]
    if len(set(pts)) < 3:
        raise InputError(f"a polygon needs at least three distinct points, got {len(set(pts))}", file=file,
                         field=field, hint="give at least three non-collinear vertices")
    return pts


def check_polygon(points: Sequence[Any], *, file: str | None, field: str,
                  holes: Sequence[Sequence[Any]] = (),
                  hole_fields: Sequence[str] | None = None) -> "shapely.Polygon":
    """A simple polygon of positive area, as a shapely Polygon (the validator of every input).

    Parameters
    ----------
    points
        Its exterior ring: positions ``[x, y]`` in order, either orientation, open or closed.
    file, field
        Where it came from, for the error message (``field`` names the exterior ring; the
        interior rings are ``{field}.holes.{k}``).
    holes
        Interior rings, each like ``points``; each must lie inside the exterior ring.
    hole_fields
        The field of each interior ring (default ``{field}.holes.{k}``).

    Returns
    -------
    shapely.Polygon

    Raises
    ------
    InputError
        On a NaN or infinite coordinate, fewer than three distinct points, zero area, or a
        ring that crosses itself or another ring (a bow-tie); the message names the vertex
        or the reason shapely gives.
    """
    import shapely

    shell = _ring_points(points, file=file, field=field)
    names = list(hole_fields) if hole_fields is not None else [f"{field}.holes.{k}" for k in range(len(holes))]
    rings = [_ring_points(h, file=file, field=names[k]) for k, h in enumerate(holes)]
    poly = shapely.Polygon(np.asarray(shell, dtype=float), [np.asarray(r, dtype=float) for r in rings])
    if poly.is_valid and poly.area > 0:
        return poly
    # Invalid: find the first ring at fault and say what is wrong with it.
    for ring, where in [(shell, field)] + list(zip(rings, names)):
        arr = np.asarray(ring) - np.asarray(ring[0])
        if np.linalg.matrix_rank(arr) < 2:
            raise InputError("the polygon has zero area (its vertices are collinear)", file=file, field=where,
                             hint="give at least three non-collinear vertices")
        lr = shapely.LinearRing(ring)
        if not lr.is_simple:
            raise InputError("the polygon crosses itself (a bow-tie)", file=file, field=where,
                             hint="list the vertices in order along the boundary, so that no edges cross")
    if poly.area <= 0:
        raise InputError("the polygon has zero area", file=file, field=field,
                         hint="give at least three non-collinear vertices")
    if not poly.is_valid:
        reason = shapely.is_valid_reason(poly)
        raise InputError(f"not a simple polygon ({reason})", file=file, field=field,
                         hint="list the vertices in order along the boundary, so that no edges cross")
    return poly


def obstacle_shape(ob: PolygonObstacle | DiskObstacle) -> "shapely.Geometry":
    """The obstacle as a shapely geometry (a disk as a fine 256-gon, for drawing and areas)."""
    import shapely

    if isinstance(ob, DiskObstacle):
        return shapely.Point(ob.center).buffer(ob.radius, quad_segs=64)
    # From arrays: shapely converts a list of tuples point by point in Python.
    return shapely.Polygon(np.asarray(ob.points, dtype=float), [np.asarray(h, dtype=float) for h in ob.holes])


def check_obstacles(world: World, *, file: str | None = None,
                    fields: Sequence[Sequence[str]] | None = None) -> None:
    """Refuse degenerate geometry: NaN/Inf, self-intersecting or zero-area polygons, bad ref
    points, and obstacles entirely outside the workspace (most likely a coordinate mistake;
    such an obstacle would only add a useless component to every H vector).

    Parameters
    ----------
    world
        The world to check.
    file
        The file it was read from, for the messages.
    fields
        Per obstacle, the field of each of its rings, exterior first (default
        ``obstacles.{i}.points``, ``obstacles.{i}.holes.{k}``).
    """
    import shapely

    box = shapely.box(world.workspace.xmin, world.workspace.ymin, world.workspace.xmax, world.workspace.ymax)
    for i, ob in enumerate(world.obstacles):
        field = f"obstacles.{i}"
        poly = None
        if isinstance(ob, PolygonObstacle):
            names = fields[i] if fields else [f"{field}.points"]
            poly = check_polygon(ob.points, file=file, field=names[0], holes=ob.holes,
                                 hole_fields=names[1:] if fields else None)
        else:
            check_point(ob.center, file=file, field=f"{field}.center")
            if not (math.isfinite(ob.radius) and ob.radius > 0):
                raise InputError(f"radius must be a finite number > 0, got {ob.radius}", file=file,
                                 field=f"{field}.radius")
        if _outside(ob, poly, box, world.workspace):
            raise InputError(f"obstacle {ob.id!r} lies entirely outside the workspace", file=file,
                             field=(fields[i][0] if fields else
                                    f"{field}.points" if isinstance(ob, PolygonObstacle) else f"{field}.center"),
                             hint="move it inside the workspace (check the units) or remove it")
        if ob.ref_point is not None and not (point_inside(ob, ob.ref_point) if poly is None
                                             else poly.contains(shapely.Point(ob.ref_point))):
            raise InputError(f"ref_point {tuple(ob.ref_point)} of {ob.id!r} is not inside it",
                             file=file, field=f"{field}.ref_point", hint="give a point strictly inside the obstacle")


def _outside(ob: PolygonObstacle | DiskObstacle, shape: "shapely.Polygon | None", box: "shapely.Polygon",
             ws: Workspace) -> bool:
    """Whether the obstacle (``shape``, for a polygon) has no interior point in the workspace
    (exact for disks)."""
    if isinstance(ob, DiskObstacle):
        dx = max(ws.xmin - ob.center[0], 0.0, ob.center[0] - ws.xmax)
        dy = max(ws.ymin - ob.center[1], 0.0, ob.center[1] - ws.ymax)
        return math.hypot(dx, dy) >= ob.radius
    x0, y0, x1, y1 = shape.bounds
    if ws.xmin <= x0 and x1 <= ws.xmax and ws.ymin <= y0 and y1 <= ws.ymax:
        return False  # within the workspace's box: the common case, without an intersection
    return shape.intersection(box).area <= 0


def point_inside(ob: PolygonObstacle | DiskObstacle, p: tuple[float, float]) -> bool:
    """Whether p is strictly inside the obstacle (exact for disks)."""
    import shapely

    if isinstance(ob, DiskObstacle):
        return (p[0] - ob.center[0]) ** 2 + (p[1] - ob.center[1]) ** 2 < ob.radius ** 2
    return bool(obstacle_shape(ob).contains(shapely.Point(p)))


def default_ref_point(ob: PolygonObstacle | DiskObstacle) -> tuple[float, float]:
    """The given ref_point, else the disk's centre or a point inside the polygon."""
    import shapely

    if ob.ref_point is not None:
        return (float(ob.ref_point[0]), float(ob.ref_point[1]))
    if isinstance(ob, DiskObstacle):
        return (float(ob.center[0]), float(ob.center[1]))
    p = obstacle_shape(ob).representative_point()
    return (p.x, p.y)


def reference_points(world: World) -> np.ndarray:
    """(n, 2) reference points of the world's obstacles, in obstacle order."""
    return np.array([default_ref_point(ob) for ob in world.obstacles], dtype=float).reshape(-1, 2)


def blocked_shapes(world: World) -> list["shapely.Geometry"]:
    """Everything a robot must not touch: the obstacles and, for grid maps, every blocked cell
    (border-touching walls and ignored specks included), merged row by row."""
    import shapely

    shapes = [obstacle_shape(ob) for ob in world.obstacles]
    raster = world.raster
    if raster is not None:
        occ = raster.occupied
        x0, y0 = raster.origin
        r = raster.resolution
        boxes = []
        for row in range(occ.shape[0]):
            line = occ[row].astype(np.int8)
            edges = np.diff(np.concatenate(([0], line, [0])))
            starts, ends = np.nonzero(edges == 1)[0], np.nonzero(edges == -1)[0]
            for a, b in zip(starts, ends):
                boxes.append(shapely.box(x0 + a * r, y0 + row * r, x0 + b * r, y0 + (row + 1) * r))
        if boxes:
            shapes.append(shapely.union_all(boxes))
    return shapes


def path_clearance(world: World, path: np.ndarray) -> float:
    """Smallest distance from a polyline to anything blocked (shapely; exact for disks)."""
    import shapely

    pts = np.asarray(path, dtype=float).reshape(-1, 2)
    line = shapely.LineString(pts) if len(pts) > 1 else shapely.Point(pts[0])
    best = np.inf
    for ob in world.obstacles:
        if isinstance(ob, DiskObstacle):
            d = line.distance(shapely.Point(ob.center)) - ob.radius
        else:
            poly = obstacle_shape(ob)
            d = line.distance(poly)
            if d == 0 and line.intersects(poly):
                d = -line.intersection(poly).length
        best = min(best, d)
    if world.raster is not None:
        walls = _raster_union(world)
        if walls is not None:
            best = min(best, line.distance(walls) if not line.intersects(walls)
                       else -line.intersection(walls).length)
    ws = world.workspace
    best = min(best, float(pts[:, 0].min() - ws.xmin), float(ws.xmax - pts[:, 0].max()),
               float(pts[:, 1].min() - ws.ymin), float(ws.ymax - pts[:, 1].max()))
    return float(best)


def _raster_union(world: World) -> "shapely.Geometry | None":
    """The union of a raster's blocked cells, computed once per raster (cached on it)."""
    raster = world.raster
    cached = getattr(raster, "_blocked_union", False)
    if cached is False:
        shapes = blocked_shapes(world)
        cached = shapes[-1] if len(shapes) > len(world.obstacles) else None
        object.__setattr__(raster, "_blocked_union", cached)
    return cached
