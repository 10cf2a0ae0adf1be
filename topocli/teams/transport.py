"""Transport of the enclosed objects to the basket: a kinematic model with the contact geometry
of the cable dynamics (documented in docs/DESIGN.md, "separate --teams").

The robots pull both cable ends straight down in the team's frame (-y) to the workspace's bottom
edge: the loop slides down through the workspace and drags the enclosed disks out of it (the
cable lies above no other object, so nothing else is caught). Below the workspace the cable closes
around the disks, and the robots carry the bundle between them to the basket's mouth (its top
corners in the frame), where the disks come to rest on a hexagonal packing of the basket's outline
(no two disks overlapping, each inside the outline), filled deepest first. Objects are not
integrated through time here; ``verify`` checks independently that the region each phase sweeps
holds no other object and meets no other team's region in the same round.
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from shapely.geometry import MultiPoint, Point, Polygon, box

from topocli.separate.tighten import tighten
from topocli.teams.frame import Frame
from topocli.topology.rays import RaySet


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


#: How close (m) to the taut cable a disk that is not enclosed may lie before ``pull_catches``
#: counts it as caught. The LCP dynamics (``dynamics_check``) do not translate the loop rigidly:
#: pulled by its ends, a taut loop whose cable runs along the base edge to a far corner slides
#: along itself towards the middle between the robots and sweeps disks beside it. On the 100/4
#: scene (seed 1) the disks so moved lay up to 1.5 m from the planned cable; 1.0 m keeps all but 2 of
#: 46 transports clean there, 1.6 m leaves 18 objects unplanned (benchmarks/teams.py
#: --dynamics-all prints the per-transport outcome).
SWEEP_MARGIN = 1.0

#: How far (m) beyond the disks' reach the dynamics check pulls the loop's top below the
#: workspace's base edge before the robots head to the basket (see ``pull_depth``).
PULL_MARGIN = 1.0


def pull_depth(cable: np.ndarray, base_y: float, reach: float) -> float:
    """How far (m) the robots pull both cable ends straight down (frame -y) from the base edge
    ``base_y`` for the loop's top (the cable's highest point) to end ``reach + PULL_MARGIN`` below
    that edge: the loop, translated down as the kinematic model (and ``verify``'s pull sweep)
    assumes, has then left the workspace with every disk inside it. ``reach`` is the largest
    enclosed radius."""
    top = float(np.asarray(cable, dtype=float)[:, 1].max())
    return (top - base_y) + reach + PULL_MARGIN


def transport_paths(g_left: np.ndarray, g_right: np.ndarray, lane_y: float, m_left: np.ndarray,
                    m_right: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Frame paths of the two robots from g_l, g_r: straight down to ``lane_y`` (the workspace's
    bottom edge), then to the basket's mouth corners."""
    left = np.array([g_left, [g_left[0], lane_y], m_left])
    right = np.array([g_right, [g_right[0], lane_y], m_right])
    return left, right


def pull_catches(cable: np.ndarray, centres: np.ndarray, radii: np.ndarray, carried: set[int],
                 margin: float = 0.0) -> list[int]:
    """The disks (indices) not in ``carried`` that pulling the cable (frame coordinates) straight
    down (-y) would catch. Each segment p q sweeps the region below it within its x-range; a disk
    meets that region when its centre lies in it, or it comes within its radius of the segment or
    of the vertical rays down from p and q, each grown by ``margin``."""
    p, q = cable[:-1], cable[1:]
    keep = np.array([i not in carried for i in range(len(centres))], dtype=bool)
    if not keep.any() or len(p) == 0:
        return []
    c, r = centres[keep], radii[keep] + margin
    lo, hi = np.minimum(p[:, 0], q[:, 0]), np.maximum(p[:, 0], q[:, 0])
    cx, cy = c[:, 0:1], c[:, 1:2]  # (objects, 1) against (segments,)
    dx = q[:, 0] - p[:, 0]
    t = np.where(np.abs(dx) > 1e-12, (cx - p[:, 0]) / np.where(np.abs(dx) > 1e-12, dx, 1.0), 0.0)
    y_at = p[:, 1] + t * (q[:, 1] - p[:, 1])
    inside = (cx >= lo) & (cx <= hi) & (cy <= y_at)
    # distance to the segment
    d = q - p
    L2 = np.maximum((d * d).sum(axis=1), 1e-300)
    u = np.clip(((cx - p[:, 0]) * d[:, 0] + (cy - p[:, 1]) * d[:, 1]) / L2, 0.0, 1.0)
    seg = np.hypot(cx - (p[:, 0] + u * d[:, 0]), cy - (p[:, 1] + u * d[:, 1]))
    # distance to the rays down from p and from q
    def ray(e: np.ndarray) -> np.ndarray:
        below = cy <= e[:, 1]
        return np.where(below, np.abs(cx - e[:, 0]), np.hypot(cx - e[:, 0], cy - e[:, 1]))

    near = (seg < r[:, None]) | (ray(p) < r[:, None]) | (ray(q) < r[:, None])
    return np.flatnonzero(keep)[(inside | near).any(axis=1)].tolist()


def cable_shapes(centres: np.ndarray, radii: np.ndarray, clearance: float) -> list:
    """The disks the taut cable keeps clear of, grown by half the ``clearance``, as one union
    (built once per box and shared by every pair tried in it)."""
    # 16-gons around the grown circle (vertex radius / cos(pi / 16), so the polygon covers it):
    # 4x cheaper to union and test than 64-gons.
    grow = 1.0 / math.cos(math.pi / 16.0)
    disks = [Point(c).buffer((r + clearance * 0.5) * grow, 4) for c, r in zip(centres, radii)]
    return [shapely.union_all(disks)] if disks else []


def cable_rays(refs: np.ndarray) -> RaySet | None:
    """The reference rays (frame +y) the taut cable keeps its class among; None when two
    reference points share a ray line."""
    try:
        return RaySet(points=np.asarray(refs, dtype=float).reshape(-1, 2), direction=(0.0, 1.0))
    except ValueError:
        return None


def taut_cable(loose: np.ndarray, rays: RaySet | None, shapes: list) -> np.ndarray:
    """The cable as it lies when the robots reach g_l, g_r: the loose curve -tau_l ⊔ tau_r pulled
    tight in its homotopy class among ``rays`` (``cable_rays``; greedy signature-keeping
    shortcuts of ``separate.tighten``) clear of ``shapes`` (``cable_shapes``); the loose curve
    itself when ``rays`` is None."""
    if rays is None:
        return np.asarray(loose, dtype=float)
    return tighten(loose, rays, shapes, rounds=0)
