"""Transport of the enclosed objects to the basket: a kinematic model with the contact geometry
of the cable dynamics (documented in docs/DESIGN.md, "separate --teams").

The robots pull both cable ends straight down in the team's frame (-y) until the cable's loop is
below the workspace, then carry it to the basket's mouth (the basket's top corners in the frame);
the enclosed disks go with the loop and come to rest in the basket on a hexagonal packing of its
outline (no two disks overlapping, each disk inside the outline), filled deepest first. Objects
are not integrated through time here; ``verify`` checks independently that the region each phase
sweeps (cable, robots and carried disks) holds no other object and meets no other team's region
in the same round.
"""

from __future__ import annotations

import math

import numpy as np
from shapely.geometry import MultiPoint, Polygon, box

from topocli.teams.frame import Frame


def basket_slots(polygon: list[tuple[float, float]], radius: float, frame: Frame) -> list[tuple[float, float]]:
    """Resting places of disks of ``radius`` in the basket, deepest (lowest in the team's frame)
    first; ties by world x then y."""
    poly = Polygon(polygon)
    inner = poly.buffer(-radius * 1.02)
    if inner.is_empty:
        return []
    x0, y0, x1, y1 = inner.bounds
    pitch = 2.0 * radius * 1.05
    dy = pitch * math.sqrt(3.0) / 2.0
    pts = []
    row = 0
    y = y0
    while y <= y1 + 1e-12:
        x = x0 + (pitch / 2.0 if row % 2 else 0.0)
        while x <= x1 + 1e-12:
            pts.append((x, y))
            x += pitch
        y += dy
        row += 1
    keep = [p for p in pts if inner.covers(MultiPoint([p]))]
    if not keep:
        c = inner.representative_point()
        keep = [(c.x, c.y)]
    depth = frame.to_frame(np.asarray(keep))[:, 1]
    order = sorted(range(len(keep)), key=lambda i: (round(float(depth[i]), 9), keep[i][0], keep[i][1]))
    return [(float(keep[i][0]), float(keep[i][1])) for i in order]


def mouth(polygon: list[tuple[float, float]], frame: Frame) -> tuple[np.ndarray, np.ndarray, float]:
    """The basket's top-left and top-right corners in the frame (where the robots bring the
    cable's ends) and the frame y of its top."""
    fp = frame.to_frame(np.asarray(polygon, dtype=float))
    x0, x1, top = float(fp[:, 0].min()), float(fp[:, 0].max()), float(fp[:, 1].max())
    return np.array([x0, top]), np.array([x1, top]), top


def delta_to(rect: tuple[float, float, float, float], polygon: list[tuple[float, float]]) -> float:
    """Delta: the straight-line distance from the workspace (world box) to the basket, a lower
    bound on the travel each way."""
    return float(box(*rect).distance(Polygon(polygon)))


def polyline_length(points: np.ndarray) -> float:
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    return float(np.hypot(*np.diff(p, axis=0).T).sum()) if len(p) > 1 else 0.0


def transport_paths(g_left: np.ndarray, g_right: np.ndarray, lane_y: float, m_left: np.ndarray,
                    m_right: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Frame paths of the two robots from g_l, g_r: straight down to ``lane_y``, then to the
    basket's mouth corners."""
    left = np.array([g_left, [g_left[0], lane_y], m_left])
    right = np.array([g_right, [g_right[0], lane_y], m_right])
    return left, right


def pull_hits(cable: np.ndarray, centres: np.ndarray, radii: np.ndarray, carried: set[int]) -> bool:
    """Whether pulling the cable (frame coordinates) straight down would catch a disk it does not
    carry: some disk overlaps a segment's x-range and reaches below that segment's top
    (conservative: a superset of the exact translation sweep)."""
    p, q = cable[:-1], cable[1:]
    lo, hi = np.minimum(p[:, 0], q[:, 0]), np.maximum(p[:, 0], q[:, 0])
    top = np.maximum(p[:, 1], q[:, 1])
    for i, (c, r) in enumerate(zip(centres, radii)):
        if i in carried:
            continue
        if np.any((c[0] + r > lo) & (c[0] - r < hi) & (c[1] - r < top)):
            return True
    return False
