"""The workspace of each cable-robot team (thesis 6.6.1, eq. 6.6.1).

W is the smallest axis-parallel box holding every remaining object, grown by the margin delta.
In a team's frame (its baskets below, see ``frame``) its workspace is the box
``[x_j, x_j + l_x] x [y_b, y_b + l_y]`` with ``sqrt(2) l <= L_j`` (so the robots are never
farther apart than the cable is long), ``y_b`` the bottom of W and ``x_j`` from the leftmost
object of the band ``y_b <= y <= y_b + l`` (less the margin; a second team on the same side
starts right of the first); l_x and l_y are then reduced to the objects inside plus the margin.
Workspaces of different teams are then cut until no two overlap: in a priority order that
rotates every round, each is cut free of those placed before it by the cut that loses the least
area, never moving its base side (the one facing its baskets); one that would become a sliver
(a side under ``min_side``) sits the round out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from topocli.teams.frame import Frame

Rect = tuple[float, float, float, float]  # xmin, ymin, xmax, ymax


@dataclass(frozen=True)
class TeamSpec:
    """What the workspace rule needs of a team: its frame, cable length and the frame x of its
    baskets (orders teams on one side)."""

    id: str
    frame: Frame
    cable_length: float
    basket_x: float


def objects_box(centres: np.ndarray, radii: np.ndarray, margin: float) -> Rect:
    """W: the box of the object disks grown by ``margin`` (world coordinates)."""
    lo = (centres - radii[:, None]).min(axis=0) - margin
    hi = (centres + radii[:, None]).max(axis=0) + margin
    return (float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))


def side_length(cable_length: float) -> float:
    """The largest square side l with sqrt(2) l <= L (eq. 6.6.1's bound)."""
    return cable_length / math.sqrt(2.0)


def overlap_area(a: Rect, b: Rect) -> float:
    """Area of the intersection of two boxes (0 when they only touch)."""
    w = min(a[2], b[2]) - max(a[0], b[0])
    h = min(a[3], b[3]) - max(a[1], b[1])
    return w * h if w > 0 and h > 0 else 0.0


def _base_side(frame: Frame) -> int:
    """Index into (xmin, ymin, xmax, ymax) of the world side that is the frame's bottom."""
    return {0: 1, 1: 0, 2: 3, 3: 2}[frame.turns % 4]


def _cuts(a: Rect, b: Rect, base: int) -> list[tuple[float, int, Rect]]:
    """Ways to shrink ``a`` so that it no longer overlaps ``b``: (area lost, side, new box)."""
    out = []
    area = (a[2] - a[0]) * (a[3] - a[1])
    for side in range(4):
        if side == base:
            continue
        new = list(a)
        if side == 0:
            new[0] = b[2]
        elif side == 1:
            new[1] = b[3]
        elif side == 2:
            new[2] = b[0]
        else:
            new[3] = b[1]
        if new[2] > new[0] and new[3] > new[1] and new[side] != a[side]:
            r = (new[0], new[1], new[2], new[3])
            if (side in (0, 1) and new[side] > a[side]) or (side in (2, 3) and new[side] < a[side]):
                out.append((area - (r[2] - r[0]) * (r[3] - r[1]), side, r))
    return out


def fit_box(rect: Rect, placed: list[Rect], base: int, min_side: float) -> Rect | None:
    """``rect`` cut free of every box in ``placed`` (each overlap removed by the cut of ``rect``
    that loses the least area, never its base side), or None when that leaves a side shorter
    than ``min_side`` (a sliver no cable could work in)."""
    for _ in range(4 * len(placed) + 1):
        clash = next((p for p in placed if overlap_area(rect, p) > 0.0), None)
        if clash is None:
            return rect
        options = [(lost, side, r) for lost, side, r in _cuts(rect, clash, base)
                   if min(r[2] - r[0], r[3] - r[1]) >= min_side]
        if not options:
            return None
        rect = min(options)[2]
    raise RuntimeError("workspace fitting did not settle")  # a bug: each cut removes an overlap


def separate_boxes(boxes: list[Rect | None], bases: list[int], order: list[int] | None = None,
                   min_side: float = 0.0) -> list[Rect | None]:
    """Boxes cut until no two overlap: in ``order`` (default: as given) each box is cut free of
    those placed before it (``fit_box``); a box that cannot keep both sides >= ``min_side`` is
    dropped (None) for this round. ``solve`` rotates the order every round, so the team that
    yields a contested corner changes from round to round."""
    out: list[Rect | None] = [None] * len(boxes)
    placed: list[Rect] = []
    for i in (order if order is not None else range(len(boxes))):
        if boxes[i] is None:
            continue
        fitted = fit_box(boxes[i], placed, bases[i], min_side)  # type: ignore[arg-type]
        if fitted is not None:
            out[i] = fitted
            placed.append(fitted)
    return out


def team_workspaces(centres: np.ndarray, radii: np.ndarray, teams: list[TeamSpec], margin: float,
                    order: list[int] | None = None, min_side: float = 0.0) -> list[Rect | None]:
    """The 6.6.1 workspace of every team in world coordinates (None: nothing in its band).

    Parameters
    ----------
    centres, radii
        The remaining objects (world coordinates).
    teams
        The teams, in the world's order.
    margin
        delta.
    order, min_side
        The order in which overlaps are cut (``separate_boxes``) and the shortest side kept.
    """
    if len(centres) == 0:
        return [None] * len(teams)
    box = objects_box(centres, radii, margin)
    boxes: list[Rect | None] = [None] * len(teams)
    by_side: dict[int, list[int]] = {}
    for k, t in enumerate(teams):
        by_side.setdefault(t.frame.turns % 4, []).append(k)
    for turns, members in sorted(by_side.items()):
        frame = teams[members[0]].frame
        fb = frame.rect_to_frame(box)
        fc = frame.to_frame(centres)
        edge = fb[0]
        for k in sorted(members, key=lambda k: (teams[k].basket_x, k)):
            t = teams[k]
            size = side_length(t.cable_length)
            top = min(fb[1] + size, fb[3])
            band = (fc[:, 1] >= fb[1]) & (fc[:, 1] <= top) & (fc[:, 0] - radii >= edge)
            if not band.any():
                continue
            x0 = max(edge, float((fc[band, 0] - radii[band]).min()) - margin)
            x1 = min(x0 + size, fb[2])
            if x1 <= x0:
                continue
            # Reduced to the objects inside (6.6.1's "reduce l_x and l_y properly"): a square wider
            # or deeper than its objects only lengthens the cable the robots need.
            held = band & (fc[:, 0] >= x0) & (fc[:, 0] <= x1)
            x1 = min(x1, float((fc[held, 0] + radii[held]).max()) + margin)
            top = min(top, float((fc[held, 1] + radii[held]).max()) + margin)
            boxes[k] = frame.rect_to_world((x0, fb[1], x1, top))
            edge = x1
    return separate_boxes(boxes, [_base_side(t.frame) for t in teams], order, min_side)


def owners(centres: np.ndarray, boxes: list[Rect | None]) -> np.ndarray:
    """Index of the workspace holding each object centre (first one on a shared edge), -1 none."""
    own = np.full(len(centres), -1, dtype=int)
    for k in reversed(range(len(boxes))):
        b = boxes[k]
        if b is None:
            continue
        inside = ((centres[:, 0] >= b[0]) & (centres[:, 0] <= b[2]) & (centres[:, 1] >= b[1])
                  & (centres[:, 1] <= b[3]))
        own[inside] = k
    return own
