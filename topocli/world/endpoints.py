"""Is a start and goal usable in a world? The one check that ``validate`` and every planning
command run before any work, so that they refuse the same things with the same message."""

from __future__ import annotations

import math

import numpy as np

from topocli.errors import InputError
from topocli.world.geometry import check_point, obstacle_shape
from topocli.world.model import DiskObstacle, Raster, World

Point = tuple[float, float]


def check_start_goal(world: World, start: object | None = None, goal: object | None = None, *,
                     radius: float | None = None, file: str | None = None,
                     fields: tuple[str, str] = ("--start", "--goal"),
                     optional: bool = False) -> tuple[Point | None, Point | None]:
    """The start and goal to plan between, or one clear ``InputError``.

    Parameters
    ----------
    world
        The loaded world.
    start, goal
        The points given on the command line (``None``: the world's first robot's).
    radius
        The robot's radius (default: the world's first robot's, else 0).
    file
        The world file, named in errors about the world's own robots.
    fields
        The option names of ``start`` and ``goal``, for the messages.
    optional
        When True (``validate`` on a world without robots), a point that is neither given
        nor in the world is skipped (returned as None) instead of refused; the free-space
        check still runs.

    Returns
    -------
    (start, goal)
        As tuples of floats (None for a skipped optional point).

    Raises
    ------
    InputError
        When a point is missing, not finite, not strictly inside the workspace (by at least
        the radius), inside an obstacle or a blocked map cell (or nearer than the radius to
        one), when the map has no free cell at all, or when a grid map's holes were taken
        around a different free component than the start's.
    """
    robot = world.robots[0] if world.robots else None
    r = float(robot.radius if robot and radius is None else radius or 0.0)
    _check_free_space(world, file)
    out: list[Point | None] = []
    for name, value, option, default in (("start", start, fields[0], robot.start if robot else None),
                                         ("goal", goal, fields[1], robot.goal if robot else None)):
        field, where = (option, None) if value is not None else ("robots.0." + name, file)
        value = value if value is not None else default
        if value is None and optional:
            out.append(None)
            continue
        if value is None:
            raise InputError(f"no {name}", field=option,
                             hint=f"give {option} X,Y or a {name} for the world's first robot")
        p = check_point(tuple(value) if isinstance(value, list) else value, file=where, field=field)
        _check_free(world, p, r, name, where, field)
        out.append(p)
    if world.raster is not None and world.raster.reachable is not None and out[0] is not None:
        cell = _cell(world.raster, out[0])
        if not world.raster.reachable[cell]:
            raise InputError("the map's holes were computed around another free component than the start's",
                             field=fields[0] if start is not None else "robots.0.start",
                             hint="load the world with this start (load_world(path, start=...))")
    return out[0], out[1]


def _cell(raster: Raster, p: Point) -> tuple[int, int]:
    h, w = raster.occupied.shape
    col = min(w - 1, max(0, math.floor((p[0] - raster.origin[0]) / raster.resolution)))
    row = min(h - 1, max(0, math.floor((p[1] - raster.origin[1]) / raster.resolution)))
    return row, col


def _check_free(world: World, p: Point, radius: float, name: str, file: str | None, field: str) -> None:
    """Refuse a point outside the workspace or in (or too near) an obstacle or blocked cell."""
    import shapely

    ws = world.workspace
    if not (ws.xmin < p[0] < ws.xmax and ws.ymin < p[1] < ws.ymax):
        raise InputError(f"{name} {p} is outside the workspace [{ws.xmin:g}, {ws.xmax:g}] x "
                         f"[{ws.ymin:g}, {ws.ymax:g}]", file=file, field=field,
                         hint=f"give a {name} strictly inside the workspace")
    margin = min(p[0] - ws.xmin, ws.xmax - p[0], p[1] - ws.ymin, ws.ymax - p[1])
    if margin < radius:
        raise InputError(f"{name} {p} is {margin:g} m from the workspace boundary, less than the robot's "
                         f"radius {radius:g}", file=file, field=field, hint=f"move the {name} inwards")
    point = shapely.Point(p)
    for ob in world.obstacles:
        if isinstance(ob, DiskObstacle):
            gap = math.dist(p, ob.center) - ob.radius
        else:
            shape = obstacle_shape(ob)
            gap = -1.0 if shape.contains(point) else shape.distance(point)
        if gap < radius or (radius == 0 and gap <= 0):
            what = "inside" if gap <= 0 else f"within the robot's radius {radius:g} of"
            raise InputError(f"{name} {p} is {what} obstacle {ob.id!r}", file=file, field=field,
                             hint=f"move the {name} into free space")
    raster = world.raster
    if raster is not None and _near_blocked(raster, p, radius):
        what = "in a blocked cell" if radius == 0 else f"within the robot's radius {radius:g} of a blocked cell"
        raise InputError(f"{name} {p} is {what} of the map", file=file, field=field,
                         hint=f"move the {name} into free space")


def _check_free_space(world: World, file: str | None) -> None:
    """Refuse a world with no free space at all: a map with no free cell, or obstacles that
    cover the whole workspace."""
    import shapely

    if world.raster is not None:
        if not (~world.raster.occupied).any():
            raise InputError("the map has no free cell", file=file, field="image/map",
                             hint="check the map (and a map_server's free_thresh, negate, mode)")
        return
    if not world.obstacles:
        return
    ws = world.workspace
    box = shapely.box(ws.xmin, ws.ymin, ws.xmax, ws.ymax)
    if shapely.union_all([obstacle_shape(ob) for ob in world.obstacles]).covers(box):
        raise InputError("the obstacles cover the whole workspace: there is no free space", file=file,
                         field="obstacles", hint="shrink or remove obstacles, or enlarge the workspace")


def _near_blocked(raster: Raster, p: Point, radius: float) -> bool:
    """Whether a blocked cell's square contains ``p`` or lies nearer than ``radius`` to it."""
    res = raster.resolution
    h, w = raster.occupied.shape
    x, y = (p[0] - raster.origin[0]) / res, (p[1] - raster.origin[1]) / res
    k = radius / res
    c0, c1 = max(0, math.floor(x - k)), min(w, math.floor(x + k) + 1)
    r0, r1 = max(0, math.floor(y - k)), min(h, math.floor(y + k) + 1)
    if c0 >= c1 or r0 >= r1:
        return False
    cols, rows = np.arange(c0, c1), np.arange(r0, r1)
    dx = np.maximum(np.maximum(cols - x, x - (cols + 1)), 0.0)[None, :]
    dy = np.maximum(np.maximum(rows - y, y - (rows + 1)), 0.0)[:, None]
    near = (dx ** 2 + dy ** 2 < k ** 2) if k > 0 else (dx == 0) & (dy == 0)
    return bool((raster.occupied[r0:r1, c0:c1] & near).any())
