"""Convex obstacles for chapter 3: polygons (counter-clockwise, convex) and disks.

Section 3.1 assumes convex, pairwise-disjoint obstacles; non-convex ones are replaced by their
convex hulls when the hulls are pairwise disjoint (the thesis's relaxation), and refused
otherwise.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from topocli.errors import InputError
from topocli.world.geometry import check_polygon
from topocli.world.model import DiskObstacle, PolygonObstacle, World


@dataclass(frozen=True)
class ConvexObstacle:
    """A convex obstacle: a polygon (``vertices`` counter-clockwise) or a disk (``center``, ``radius``)."""

    id: str
    vertices: np.ndarray | None = None
    center: np.ndarray | None = None
    radius: float = 0.0
    hull_of_nonconvex: bool = False

    @property
    def is_disk(self) -> bool:
        return self.vertices is None

    def support(self, directions: np.ndarray) -> np.ndarray:
        """Support function ``max_{x in O} u . x`` for each row ``u`` of ``directions``."""
        U = np.asarray(directions, dtype=float).reshape(-1, 2)
        if self.vertices is None:
            return U @ self.center + self.radius * np.linalg.norm(U, axis=1)
        return (U @ self.vertices.T).max(axis=1)

    def outward_normals(self) -> np.ndarray:
        """Unit outward normals of the polygon's faces, face f from vertex f to f+1 (empty for disks)."""
        if self.vertices is None:
            return np.zeros((0, 2))
        V = self.vertices
        E = np.roll(V, -1, axis=0) - V
        N = np.column_stack([E[:, 1], -E[:, 0]])
        return N / np.linalg.norm(N, axis=1)[:, None]

    def shape(self):  # noqa: ANN201 - shapely geometry
        """The obstacle as a shapely geometry (disks as a 256-gon)."""
        import shapely

        if self.vertices is None:
            return shapely.Point(self.center).buffer(self.radius, quad_segs=64)
        return shapely.Polygon(self.vertices)


def convex_obstacles(world: World) -> tuple[list[ConvexObstacle], list[str]]:
    """The world's obstacles as convex ones, with notes on hulls used.

    Parameters
    ----------
    world
        The world.

    Returns
    -------
    (list of ConvexObstacle, list of str)
        Obstacles in world order, and notes.

    Raises
    ------
    InputError
        If a polygon is not convex and the convex hulls of the obstacles are not pairwise disjoint.
    """
    import shapely

    out: list[ConvexObstacle] = []
    notes: list[str] = []
    hulls = []
    for i, ob in enumerate(world.obstacles):
        if isinstance(ob, DiskObstacle):
            c = np.asarray(ob.center, dtype=float)
            out.append(ConvexObstacle(id=str(ob.id), center=c, radius=float(ob.radius)))
            hulls.append(shapely.Point(c).buffer(ob.radius, quad_segs=64))
            continue
        assert isinstance(ob, PolygonObstacle)
        # The one polygon validator (holes included): a hole makes the obstacle non-convex, so
        # its hull (which fills the hole) is used and said so.
        poly = check_polygon(ob.points, file=None, field=f"obstacles.{i}.points", holes=ob.holes)
        hull = poly.convex_hull
        nonconvex = hull.area - poly.area > 1e-9 * max(hull.area, 1e-12)
        ring = np.asarray(shapely.geometry.polygon.orient(hull, 1.0).exterior.coords)[:-1]
        ring = _drop_collinear(ring)
        out.append(ConvexObstacle(id=str(ob.id), vertices=ring, hull_of_nonconvex=nonconvex))
        hulls.append(hull)
    for i in range(len(hulls)):
        for j in range(i + 1, len(hulls)):
            if hulls[i].intersects(hulls[j]):
                bad = [o.id for o in (out[i], out[j]) if o.hull_of_nonconvex]
                if bad:
                    raise InputError(
                        f"obstacle(s) {', '.join(repr(b) for b in bad)} are not convex and the convex hulls of "
                        f"{out[i].id!r} and {out[j].id!r} overlap", field="obstacles",
                        hint="chapter 3 needs convex obstacles, or non-convex ones whose convex hulls are "
                             "pairwise disjoint (section 3.1); split the obstacle into convex parts that do not touch")
                raise InputError(f"obstacles {out[i].id!r} and {out[j].id!r} touch or overlap", field="obstacles",
                                 hint="chapter 3 needs pairwise-disjoint obstacles; merge them into one convex obstacle")
    for o in out:
        if o.hull_of_nonconvex:
            notes.append(f"obstacle {o.id} is not convex; its convex hull is used (hulls are pairwise disjoint)")
    return out, notes


def _drop_collinear(ring: np.ndarray) -> np.ndarray:
    keep = []
    n = len(ring)
    for i in range(n):
        a, b, c = ring[i - 1], ring[i], ring[(i + 1) % n]
        cr = (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0])
        if abs(cr) > 1e-12:
            keep.append(i)
    return ring[keep]
