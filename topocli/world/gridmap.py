"""The World of an occupancy grid: its extent as the workspace, its holes as obstacles, the
blocked cells as a ``Raster``, and notes saying what was found and ignored."""

from __future__ import annotations

import numpy as np

from topocli.world.holes import grid_holes
from topocli.world.model import Grid, Raster, World, Workspace

Point = tuple[float, float]

#: Default minimum hole area, in cells (multiplied by resolution squared).
DEFAULT_MIN_HOLE_CELLS = 4


def grid_world(name: str, blocked: np.ndarray, origin: Point, res: float,
               min_obstacle_area: float | None, desc: str, start: Point | None = None) -> World:
    """The World of an occupancy grid.

    Parameters
    ----------
    name
        The world's name.
    blocked
        ``blocked[row, col]`` with row 0 at the bottom.
    origin
        World coordinates of the lower-left corner of cell (0, 0).
    res
        Cell size in metres.
    min_obstacle_area
        Holes with less blocked area are ignored (default: 4 cells).
    desc
        The first note: what was read.
    start
        A point in the free space the holes are taken around (see ``holes.grid_holes``).
    """
    blocked = np.ascontiguousarray(blocked, dtype=bool)
    h, w = blocked.shape
    min_area = DEFAULT_MIN_HOLE_CELLS * res * res if min_obstacle_area is None else min_obstacle_area
    found = grid_holes(blocked, origin, res, min_area, start)
    holes = found.holes
    x0, y0 = origin
    world = World(
        name=name,
        workspace=Workspace(xmin=x0, ymin=y0, xmax=x0 + w * res, ymax=y0 + h * res),
        obstacles=holes,
        grid=Grid(resolution=res, connectivity=8),
    )
    notes = [
        desc,
        found.note,
        f"holes: {len(holes)} bounded obstacle components got reference points"
        + (f" ({holes[0].id}..{holes[-1].id})" if holes else ""),
        f"ignored: {found.n_small} components below {min_area:g} m^2 (they stay blocked)",
    ]
    return world.with_raster(Raster(occupied=blocked, origin=(x0, y0), resolution=res,
                                    reachable=found.reachable), notes)
