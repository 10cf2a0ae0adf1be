"""Shapely geometry of a World's obstacles, their reference points, and geometric checks."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from topocli.errors import InputError
from topocli.world.model import DiskObstacle, PolygonObstacle, World

if TYPE_CHECKING:
    import shapely


def obstacle_shape(ob: PolygonObstacle | DiskObstacle) -> "shapely.Geometry":
    """The obstacle as a shapely geometry (a disk as a fine 256-gon, for drawing and areas)."""
    import shapely

    if isinstance(ob, DiskObstacle):
        return shapely.Point(ob.center).buffer(ob.radius, quad_segs=64)
    return shapely.Polygon(ob.points)


def check_obstacles(world: World) -> None:
    """Refuse degenerate geometry: self-intersecting or zero-area polygons, bad ref points."""
    import shapely

    for i, ob in enumerate(world.obstacles):
        field = f"obstacles.{i}"
        if isinstance(ob, PolygonObstacle):
            poly = shapely.Polygon(ob.points)
            if not poly.is_valid or poly.area <= 0:
                reason = shapely.is_valid_reason(poly)
                raise InputError(f"polygon {ob.id!r} is not simple ({reason})", field=f"{field}.points",
                                 hint="list the vertices of a simple polygon in order")
        if ob.ref_point is not None and not point_inside(ob, ob.ref_point):
            raise InputError(f"ref_point {tuple(ob.ref_point)} of {ob.id!r} is not inside it",
                             field=f"{field}.ref_point", hint="give a point strictly inside the obstacle")


def point_inside(ob: PolygonObstacle | DiskObstacle, p: tuple[float, float]) -> bool:
    """Whether p is strictly inside the obstacle (exact for disks)."""
    import shapely

    if isinstance(ob, DiskObstacle):
        return (p[0] - ob.center[0]) ** 2 + (p[1] - ob.center[1]) ** 2 < ob.radius ** 2
    return bool(shapely.Polygon(ob.points).contains(shapely.Point(p)))


def default_ref_point(ob: PolygonObstacle | DiskObstacle) -> tuple[float, float]:
    """The given ref_point, else the disk's centre or a point inside the polygon."""
    import shapely

    if ob.ref_point is not None:
        return (float(ob.ref_point[0]), float(ob.ref_point[1]))
    if isinstance(ob, DiskObstacle):
        return (float(ob.center[0]), float(ob.center[1]))
    p = shapely.Polygon(ob.points).representative_point()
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
            d = line.distance(shapely.Polygon(ob.points))
            if d == 0 and line.intersects(shapely.Polygon(ob.points)):
                d = -line.intersection(shapely.Polygon(ob.points)).length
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
