"""Known obstacles with identities that last across planning cycles (4.3.2).

Each cycle the known obstacle cells are split into 8-connected components. A component
keeps the identity of the tracked obstacle it overlaps (the oldest one when several have
grown together); a new component gets a new identity. Components smaller than the speck
threshold get no reference point, so sensor specks add no topological classes. Each
identity keeps its reference point while that cell is still part of it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy import ndimage

from topocli.explore.occupancy import OBSTACLE
from topocli.explore.space import EIGHT
from topocli.world.model import PolygonObstacle, World, Workspace

GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0


def ref_offset(ident: int, res: float) -> tuple[float, float]:
    """Offset of a reference point from its cell centre: off every vertex's column and row,
    and different for each identity, so that no vertex lies on a ray and no two rays share a
    line (build_grid_graph would otherwise move the point)."""
    fx = (ident * GOLDEN) % 1.0
    fy = (ident * GOLDEN * GOLDEN + 0.37) % 1.0
    return ((0.07 + 0.36 * fx) * res, (0.07 + 0.36 * fy) * res)


@dataclass
class TrackedObstacle:
    ident: int
    ref_cell: tuple[int, int]
    cells: int


@dataclass
class ObstacleTracker:
    """Stable identities of known obstacle components."""

    origin: tuple[float, float]
    resolution: float
    min_cells: float
    labels: np.ndarray | None = None
    ids_of_label: list[int] = field(default_factory=list)
    tracked: dict[int, TrackedObstacle] = field(default_factory=dict)
    next_id: int = 1
    _squares: dict = field(default_factory=dict, init=False, repr=False)   # (ident, ref cell) -> its square

    def update(self, state: np.ndarray) -> list[TrackedObstacle]:
        """Re-label the known obstacles; returns the obstacles with reference points, by identity."""
        labels, n = ndimage.label(state == OBSTACLE, structure=EIGHT)
        sizes = np.bincount(labels.ravel(), minlength=n + 1)
        new_ids = [0] * (n + 1)
        taken: set[int] = set()
        if self.labels is not None and n:
            prev = self.labels
            both = (labels > 0) & (prev > 0)
            # The distinct (label, previous label) pairs in lexicographic order, as one int key.
            base = int(prev.max()) + 1
            keys = np.unique(labels[both].astype(np.int64) * base + prev[both])
            owner: dict[int, list[int]] = {}
            for lab, plab in zip((keys // base).tolist(), (keys % base).tolist()):
                pid = self.ids_of_label[plab]
                if pid:
                    owner.setdefault(lab, []).append(pid)
            for lab in sorted(owner, key=lambda k: min(owner[k])):
                for pid in sorted(owner[lab]):
                    if pid not in taken:
                        new_ids[lab] = pid
                        taken.add(pid)
                        break
        tracked: dict[int, TrackedObstacle] = {}
        slices = ndimage.find_objects(labels)
        for lab in range(1, n + 1):
            if sizes[lab] < self.min_cells:
                new_ids[lab] = 0
                continue
            ident = new_ids[lab]
            old = self.tracked.get(ident) if ident else None
            if ident == 0:
                ident = self.next_id
                self.next_id += 1
                new_ids[lab] = ident
            if old is not None and labels[old.ref_cell] == lab:
                ref = old.ref_cell
            else:
                sl = slices[lab - 1]
                rr, cc = np.nonzero(labels[sl] == lab)
                k = int(np.argmin((rr - rr.mean()) ** 2 + (cc - cc.mean()) ** 2))
                ref = (int(rr[k] + sl[0].start), int(cc[k] + sl[1].start))
            tracked[ident] = TrackedObstacle(ident=ident, ref_cell=ref, cells=int(sizes[lab]))
        self.labels = labels
        self.ids_of_label = new_ids
        self.tracked = tracked
        return [tracked[i] for i in sorted(tracked)]

    def ref_point(self, ob: TrackedObstacle) -> tuple[float, float]:
        r = self.resolution
        ox, oy = ref_offset(ob.ident, r)
        row, col = ob.ref_cell
        return (self.origin[0] + col * r + ox, self.origin[1] + row * r + oy)

    def planning_world(self, obstacles: list[TrackedObstacle], workspace: Workspace,
                       ray_direction: tuple[float, float]) -> World:
        """A World whose obstacles are the tracked ones: each is given as its reference cell's
        square (all ``build_grid_graph`` reads of it is the reference point and a polygon
        holding it); the planning grid itself comes from the map."""
        r = self.resolution
        obs = []
        for ob in obstacles:
            key = (ob.ident, ob.ref_cell)
            made = self._squares.get(key)
            if made is None:
                row, col = ob.ref_cell
                x, y = self.origin[0] + col * r, self.origin[1] + row * r
                made = PolygonObstacle(id=f"K{ob.ident}", points=[(x, y), (x + r, y), (x + r, y + r), (x, y + r)],
                                       ref_point=self.ref_point(ob))
                self._squares[key] = made
            obs.append(made)
        # The squares of obstacles gone since are forgotten (identities are never reused).
        self._squares = {(ob.ident, ob.ref_cell): self._squares[(ob.ident, ob.ref_cell)] for ob in obstacles}
        return World(name="known", workspace=workspace, obstacles=obs, ray_direction=ray_direction)
