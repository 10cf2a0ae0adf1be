"""Rasterize a World into blocked cells, inflated by the robot's radius.

A cell is blocked when its square comes within the robot radius of an obstacle (distances
are exact for disks and polygons; for a point robot, when it overlaps an obstacle's interior), or when its centre is closer than the radius to the
workspace boundary. So a robot whose centre moves between centres of free cells along grid
edges keeps its clearance (for 8-connectivity a diagonal move also needs both side cells free).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from topocli.errors import InputError
from topocli.world.geometry import obstacle_shape
from topocli.world.model import DiskObstacle, Raster, World


@dataclass(frozen=True)
class Occupancy:
    """Blocked cells ``blocked[row, col]`` (row 0 at the bottom) of a regular grid."""

    blocked: np.ndarray
    origin: tuple[float, float]
    resolution: float

    @property
    def shape(self) -> tuple[int, int]:
        return self.blocked.shape  # type: ignore[return-value]

    def centers(self) -> tuple[np.ndarray, np.ndarray]:
        """x of every column's centre and y of every row's centre."""
        ny, nx = self.blocked.shape
        x0, y0 = self.origin
        r = self.resolution
        return x0 + (np.arange(nx) + 0.5) * r, y0 + (np.arange(ny) + 0.5) * r

    def cell_of(self, p: tuple[float, float]) -> tuple[int, int] | None:
        """(row, col) of the cell containing p, or None outside the grid."""
        ny, nx = self.blocked.shape
        col = math.floor((p[0] - self.origin[0]) / self.resolution)
        row = math.floor((p[1] - self.origin[1]) / self.resolution)
        if 0 <= row < ny and 0 <= col < nx:
            return row, col
        return None


def _square_distance_kernel(radius_cells: float) -> np.ndarray:
    """Offsets whose cell square is closer than ``radius_cells`` to the centre cell's centre."""
    k = int(math.ceil(radius_cells + 0.5))
    off = np.arange(-k, k + 1)
    dx = np.maximum(np.abs(off)[None, :] - 0.5, 0.0)
    dy = np.maximum(np.abs(off)[:, None] - 0.5, 0.0)
    return (dx ** 2 + dy ** 2) < radius_cells ** 2


def inflate(blocked: np.ndarray, radius_cells: float) -> np.ndarray:
    """Block every cell whose centre is within ``radius_cells`` of a blocked cell's square."""
    if radius_cells <= 0:
        return blocked.copy()
    from scipy.ndimage import binary_dilation

    return binary_dilation(blocked, structure=_square_distance_kernel(radius_cells))


def _resample(raster: Raster, origin: tuple[float, float], resolution: float,
              shape: tuple[int, int]) -> np.ndarray:
    """Coarse cells blocked when any raster cell overlapping them is blocked (summed-area table)."""
    occ = raster.occupied.astype(np.int64)
    sat = np.zeros((occ.shape[0] + 1, occ.shape[1] + 1), dtype=np.int64)
    sat[1:, 1:] = occ.cumsum(0).cumsum(1)
    ny, nx = shape
    fr = raster.resolution
    x_lo = np.floor((origin[0] + np.arange(nx) * resolution - raster.origin[0]) / fr + 1e-9)
    x_hi = np.ceil((origin[0] + (np.arange(nx) + 1) * resolution - raster.origin[0]) / fr - 1e-9)
    y_lo = np.floor((origin[1] + np.arange(ny) * resolution - raster.origin[1]) / fr + 1e-9)
    y_hi = np.ceil((origin[1] + (np.arange(ny) + 1) * resolution - raster.origin[1]) / fr - 1e-9)
    clip = lambda a, m: np.clip(a, 0, m).astype(int)  # noqa: E731
    c0, c1 = clip(x_lo, occ.shape[1]), clip(x_hi, occ.shape[1])
    r0, r1 = clip(y_lo, occ.shape[0]), clip(y_hi, occ.shape[0])
    total = (sat[r1][:, c1] - sat[r0][:, c1] - sat[r1][:, c0] + sat[r0][:, c0])
    return total > 0


MAX_GRID_SIDE = 5000
"""Most cells a grid may have along a side (finer grids are refused before allocating)."""
MIN_GRID_SIDE = 2
"""Fewest cells a grid needs along each side to plan on (a coarser cell sticks out of the workspace
or holds start and goal alike)."""


def check_resolution(world: World, resolution: float, option: bool) -> None:
    """Refuse a grid cell size that gives more than ``MAX_GRID_SIDE`` cells along the longer side
    of the workspace or fewer than ``MIN_GRID_SIDE`` along the shorter one.

    ``option``: the size came from ``--resolution`` (else from the world's ``grid.resolution``);
    the message names that field and the range of sizes that work for this workspace.
    """
    ws = world.workspace
    long_side, short_side = max(ws.width, ws.height), min(ws.width, ws.height)
    finest, coarsest = long_side / MAX_GRID_SIDE, short_side / MIN_GRID_SIDE
    field = "--resolution" if option else "grid.resolution"
    hint = (f"choose a resolution from {finest:.3g} to {coarsest:.3g} m for this {ws.width:g} x {ws.height:g} m "
            "workspace")
    if long_side / resolution > MAX_GRID_SIDE:
        raise InputError(f"resolution {resolution:g} makes a grid of more than {MAX_GRID_SIDE} cells a side",
                         field=field, hint=hint)
    if short_side / resolution + 1e-9 < MIN_GRID_SIDE:
        raise InputError(f"resolution {resolution:g} is too coarse to plan on: it leaves fewer than "
                         f"{MIN_GRID_SIDE} cells along the workspace's {short_side:g} m side", field=field, hint=hint)


def occupancy_grid(world: World, resolution: float, robot_radius: float = 0.0) -> Occupancy:
    """Blocked cells of ``world`` on a grid of cell size ``resolution``.

    Parameters
    ----------
    world
        The world (vector obstacles, or a raster from a grid map).
    resolution
        Cell size in metres.
    robot_radius
        Radius of the robot's disk; cells closer than this to an obstacle are blocked.
    """
    ws = world.workspace
    nx = max(1, int(math.floor(ws.width / resolution + 1e-9)))
    ny = max(1, int(math.floor(ws.height / resolution + 1e-9)))
    origin = (ws.xmin, ws.ymin)
    raster = world.raster
    if raster is not None:
        same = (abs(raster.resolution - resolution) <= 1e-9 * resolution
                and raster.origin == origin and raster.shape == (ny, nx))
        blocked = raster.occupied.copy() if same else _resample(raster, origin, resolution, (ny, nx))
        blocked = inflate(blocked, robot_radius / resolution)
    else:
        blocked = _vector_blocked(world, origin, resolution, (ny, nx), robot_radius)
    if robot_radius > 0:
        xs = origin[0] + (np.arange(nx) + 0.5) * resolution
        ys = origin[1] + (np.arange(ny) + 0.5) * resolution
        near_x = (xs - ws.xmin < robot_radius) | (ws.xmax - xs < robot_radius)
        near_y = (ys - ws.ymin < robot_radius) | (ws.ymax - ys < robot_radius)
        blocked = blocked | near_x[None, :] | near_y[:, None]
    return Occupancy(blocked=blocked, origin=origin, resolution=resolution)


def _vector_blocked(world: World, origin: tuple[float, float], res: float, shape: tuple[int, int],
                    radius: float) -> np.ndarray:
    import shapely

    ny, nx = shape
    blocked = np.zeros(shape, dtype=bool)
    for ob in world.obstacles:
        if isinstance(ob, DiskObstacle):
            cx, cy = ob.center
            reach = ob.radius + radius
            lo_x, hi_x, lo_y, hi_y = cx - reach, cx + reach, cy - reach, cy + reach
        else:
            pts = np.asarray(ob.points, dtype=float)
            lo_x, lo_y = pts.min(axis=0) - radius
            hi_x, hi_y = pts.max(axis=0) + radius
        c0 = max(0, int(math.floor((lo_x - origin[0]) / res)) - 1)
        c1 = min(nx, int(math.ceil((hi_x - origin[0]) / res)) + 1)
        r0 = max(0, int(math.floor((lo_y - origin[1]) / res)) - 1)
        r1 = min(ny, int(math.ceil((hi_y - origin[1]) / res)) + 1)
        if c0 >= c1 or r0 >= r1:
            continue
        cols, rows = np.meshgrid(np.arange(c0, c1), np.arange(r0, r1))
        x_lo = origin[0] + cols * res
        y_lo = origin[1] + rows * res
        if isinstance(ob, DiskObstacle):
            # Exact distance from the disk's centre to each cell square.
            dx = np.maximum(np.maximum(x_lo - ob.center[0], ob.center[0] - (x_lo + res)), 0.0)
            dy = np.maximum(np.maximum(y_lo - ob.center[1], ob.center[1] - (y_lo + res)), 0.0)
            d2, reach2 = dx ** 2 + dy ** 2, (ob.radius + radius) ** 2
            hit = d2 <= reach2 if radius > 0 else d2 < reach2
        else:
            boxes = shapely.box(x_lo.ravel(), y_lo.ravel(), x_lo.ravel() + res, y_lo.ravel() + res)
            poly = obstacle_shape(ob)
            shapely.prepare(poly)  # the predicates below test thousands of boxes against it
            if radius > 0:
                hit = shapely.dwithin(boxes, poly, radius)
            else:
                # A cell that only touches the polygon stays free: a path through cell centres
                # keeps half a cell of clearance from it (and diagonals need all four cells free).
                # ``touches`` (not sped up by preparing) is asked only of the boxes that meet the
                # polygon without lying properly inside it: the boundary cells.
                hit = shapely.intersects(boxes, poly)
                edge = np.flatnonzero(hit)
                edge = edge[~shapely.contains_properly(poly, boxes[edge])]
                hit[edge] = ~shapely.touches(boxes[edge], poly)
            hit = hit.reshape(cols.shape)
        blocked[r0:r1, c0:c1] |= hit
    return blocked
