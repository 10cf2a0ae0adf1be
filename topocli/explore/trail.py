"""The ray crossings of a group's traversed path, kept from one planning cycle to the next.

FindPaths starts every search with the letters of the group's whole traversed path (p0 is
the base point of every group at every cycle), and the path only grows. A crossing of a
segment with a ray depends on that segment and that ray alone, so the crossings found at
earlier cycles stay valid for every ray that kept its identity and its reference point;
each cycle computes only the new segments against every ray and the old segments against
the new (or moved) rays, and orders the letters as ``RaySet.polyline_letters`` does.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from topocli.topology.rays import RaySet


@dataclass(frozen=True)
class TrailCrossings:
    """Crossings of the first ``n_points`` points' segments with the rays in ``rays``."""

    n_points: int
    rays: dict[int, tuple[float, float]]   # identity -> reference point the crossings are for
    seg: np.ndarray                        # segment of each crossing
    ident: np.ndarray                      # identity of its ray
    positive: np.ndarray                   # its letter's sign (crossed left to right)


def trail_letters(trail: np.ndarray, rays: RaySet, ids: list[int], before: TrailCrossings | None
                  ) -> tuple[list[int], TrailCrossings]:
    """The letters of the polyline ``trail`` (its points, in order) for ``rays`` (ray j of
    obstacle identity ``ids[j]``), equal to ``rays.polyline_letters(trail)``, and its crossings
    to pass to the next cycle. ``before``: the crossings of an earlier prefix of ``trail``."""
    n = len(trail)
    now = {int(i): (float(p[0]), float(p[1])) for i, p in zip(ids, rays.points)}
    if before is None or before.n_points > n:
        before = TrailCrossings(0, {}, *(np.zeros(0, np.int64),) * 2, np.zeros(0, bool))
    kept_rays = {i for i, p in now.items() if before.rays.get(i) == p}
    keep = np.isin(before.ident, np.fromiter(kept_rays, np.int64, len(kept_rays)))
    segs, idents, signs = [before.seg[keep]], [before.ident[keep]], [before.positive[keep]]
    ids_arr = np.asarray(ids, dtype=np.int64)
    # The old segments against the rays they were not crossed with yet.
    fresh = np.flatnonzero(~np.isin(ids_arr, np.fromiter(kept_rays, np.int64, len(kept_rays))))
    n_old = max(before.n_points - 1, 0)
    if len(fresh) and n_old:
        sub = RaySet(rays.points[fresh], rays.direction)
        s, lt = sub.edge_crossings(trail[:n_old], trail[1:n_old + 1])
        segs.append(s)
        idents.append(ids_arr[fresh[np.abs(lt) - 1]])
        signs.append(lt > 0)
    # The new segments against every ray.
    if n - 1 > n_old:
        s, lt = rays.edge_crossings(trail[n_old:-1], trail[n_old + 1:])
        segs.append(s + n_old)
        idents.append(ids_arr[np.abs(lt) - 1])
        signs.append(lt > 0)
    seg, ident, positive = np.concatenate(segs), np.concatenate(idents), np.concatenate(signs)
    after = TrailCrossings(n, now, seg, ident, positive)
    if len(seg) == 0:
        return [], after
    # Letters for this cycle's ray indices, ordered as ``RaySet.edge_crossings`` orders them:
    # by segment, then along the segment by the rays' lateral rank.
    index = {int(i): j for j, i in enumerate(ids)}
    j = np.fromiter((index[i] for i in ident.tolist()), np.int64, len(ident))
    rank = np.empty(rays.n, dtype=np.int64)
    rank[rays._lateral_order] = np.arange(rays.n)
    letter = np.where(positive, j + 1, -(j + 1))
    order = np.lexsort((np.where(positive, -rank[j], rank[j]), seg))
    return letter[order].tolist(), after
