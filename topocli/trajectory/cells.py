"""The hyperplane arrangement of the obstacles' faces and its cells (sections 3.1 and 3.3).

Every face f of obstacle i, pushed out by the robot radius delta, is a line
``u_if . q = h_if + delta`` (``u_if`` the outward normal). A point's *letter* is its bit vector
``b_if = 1`` when it is on the obstacle's side of the line (eq. 3.1.1-3.1.2). A cell is the set of
points with one letter: an intersection of half-planes, so convex; it is free when for every
obstacle at least one bit is 0. Disks are replaced by circumscribed regular polygons.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from topocli.trajectory.obstacles import ConvexObstacle
from topocli.trajectory.qp import Region
from topocli.world.model import Workspace

Letter = tuple[int, ...]


@dataclass(frozen=True)
class Arrangement:
    """Lines ``U q = c`` (one per face), their obstacle, and the workspace box shrunk by delta."""

    U: np.ndarray
    c: np.ndarray
    owner: np.ndarray
    n_obstacles: int
    box: tuple[float, float, float, float]

    @property
    def n_lines(self) -> int:
        return len(self.c)

    def letter(self, q: np.ndarray) -> Letter:
        """Bit vector of a point (1: on the obstacle's side of the face line)."""
        return tuple(int(v) for v in (self.U @ np.asarray(q, float) < self.c))

    def is_free(self, letter: Letter) -> bool:
        """Whether a cell avoids every (inflated) obstacle: some bit 0 per obstacle."""
        b = np.asarray(letter, dtype=bool)
        for i in range(self.n_obstacles):
            if np.all(b[self.owner == i]):
                return False
        return True

    def region(self, letter: Letter) -> Region:
        """The cell as ``{q : A q <= b}`` (its half-planes and the box)."""
        s = np.where(np.asarray(letter, dtype=bool), 1.0, -1.0)  # bit 1: U q <= c ; bit 0: -U q <= -c
        A = s[:, None] * self.U
        b = s * self.c
        x0, y0, x1, y1 = self.box
        A = np.vstack([A, [[-1, 0], [1, 0], [0, -1], [0, 1]]])
        b = np.concatenate([b, [-x0, x1, -y0, y1]])
        return Region(A=A, b=b)

    def polygon(self, letter: Letter) -> np.ndarray:
        """Vertices of the cell (possibly empty), by clipping the box with its half-planes."""
        reg = self.region(letter)
        x0, y0, x1, y1 = self.box
        poly = np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], float)
        for a, bb in zip(reg.A[:-4], reg.b[:-4]):
            poly = _clip(poly, a, bb)
            if len(poly) == 0:
                break
        return poly

    def area(self, letter: Letter) -> float:
        """Area of the cell (0 when it is empty or degenerate)."""
        P = self.polygon(letter)
        if len(P) < 3:
            return 0.0
        x, y = P[:, 0], P[:, 1]
        return 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


def build_arrangement(obstacles: list[ConvexObstacle], ws: Workspace, delta: float,
                      disk_sides: int = 8) -> Arrangement:
    """The face lines of all obstacles, pushed out by ``delta``.

    Parameters
    ----------
    obstacles
        Convex obstacles.
    ws
        Workspace.
    delta
        Robot radius plus padding.
    disk_sides
        Sides of the circumscribed polygon that replaces a disk.
    """
    U, c, owner = [], [], []
    for i, ob in enumerate(obstacles):
        if ob.vertices is None:
            ang = 2 * np.pi * np.arange(disk_sides) / disk_sides
            normals = np.column_stack([np.cos(ang), np.sin(ang)])
            for u in normals:
                U.append(u)
                c.append(float(u @ ob.center) + ob.radius + delta)
                owner.append(i)
            continue
        N = ob.outward_normals()
        for f, u in enumerate(N):
            U.append(u)
            c.append(float(u @ ob.vertices[f]) + delta)
            owner.append(i)
    return Arrangement(U=np.asarray(U, float).reshape(-1, 2), c=np.asarray(c, float), owner=np.asarray(owner),
                       n_obstacles=len(obstacles),
                       box=(ws.xmin + delta, ws.ymin + delta, ws.xmax - delta, ws.ymax - delta))


def path_word(arr: Arrangement, points: np.ndarray) -> list[Letter]:
    """The cells a polyline visits, in order, one line crossing at a time (repeats removed).

    Crossings of one polyline edge are ordered by where they happen along the edge, so
    consecutive letters differ in exactly one bit.
    """
    pts = np.asarray(points, float)
    cur = list(arr.letter(pts[0]))
    word: list[Letter] = [tuple(cur)]
    for a, b in zip(pts[:-1], pts[1:]):
        fa = arr.U @ a - arr.c
        fb = arr.U @ b - arr.c
        hits = []
        for j in np.nonzero((fa < 0) != (fb < 0))[0]:
            t = fa[j] / (fa[j] - fb[j])
            hits.append((float(t), int(j)))
        for _, j in sorted(hits):
            cur[j] = 1 - cur[j]
            letter = tuple(cur)
            if len(word) >= 2 and word[-2] == letter:
                word.pop()  # crossed a line and came straight back: a trivial repetition
            else:
                word.append(letter)
    return word


def _clip(poly: np.ndarray, a: np.ndarray, b: float) -> np.ndarray:
    """Sutherland-Hodgman: the part of a convex polygon with ``a . x <= b``."""
    out = []
    n = len(poly)
    for k in range(n):
        p, q = poly[k], poly[(k + 1) % n]
        fp, fq = a @ p - b, a @ q - b
        if fp <= 0:
            out.append(p)
        if (fp < 0 < fq) or (fq < 0 < fp):
            t = fp / (fp - fq)
            out.append(p + t * (q - p))
    return np.asarray(out).reshape(-1, 2)
