"""The group subroutines of Algorithm 1 (4.3.2), as pure functions over plain data.

A class is named by a key (unknown component, H in the quotient); each group's search
returns its paths per key. H vectors are kept as {obstacle identity: count} so that classes
of different planning cycles compare over the obstacles the two cycles share.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

ClassKey = tuple[int, tuple[int, ...]]


@dataclass(frozen=True)
class Offer:
    """One class a group's search found: its key, path cost, H by obstacle identity, and whether
    H is compared modulo all-ones (an unknown component touching the boundary)."""

    key: ClassKey
    cost: float
    H: Mapping[int, int]
    modulo_ones: bool


def same_class(a: Mapping[int, int], a_mod: bool, b: Mapping[int, int], b_mod: bool) -> bool:
    """Whether two H vectors name the same class over the obstacles both know (Prop. 4.2.1:
    differences all zero, or all equal when either is taken modulo all-ones)."""
    common = sorted(set(a) & set(b))
    diff = [a[i] - b[i] for i in common]
    if not diff:
        return True
    if a_mod or b_mod:
        return all(d == diff[0] for d in diff)
    return all(d == 0 for d in diff)


def assign_classes(offers: Mapping[int, Sequence[Offer]],
                   last: Mapping[int, tuple[Mapping[int, int], bool] | None]) -> dict[int, list[ClassKey]]:
    """AssignHomologyClassesToGroups: group -> the class keys it takes, cheapest first.

    i. A group whose last class (``last[g]``: H and its modulo flag) is among its offers
       keeps it (its cheapest match; groups in order of that match's cost).
    ii. Every class left goes to the group whose path to it is shortest.
    """
    taken: dict[ClassKey, int] = {}
    keep: list[tuple[float, int, ClassKey]] = []
    for g, prev in last.items():
        if prev is None:
            continue
        matches = [o for o in offers.get(g, ()) if same_class(prev[0], prev[1], o.H, o.modulo_ones)]
        if matches:
            best = min(matches, key=lambda o: (o.cost, o.key))
            keep.append((best.cost, g, best.key))
    for cost, g, key in sorted(keep):
        if key not in taken and g not in taken.values():
            taken[key] = g
    best_of: dict[ClassKey, tuple[float, int]] = {}
    for g in sorted(offers):
        for o in offers[g]:
            if o.key in taken:
                continue
            if o.key not in best_of or (o.cost, g) < best_of[o.key]:
                best_of[o.key] = (o.cost, g)
    for key, (_, g) in best_of.items():
        taken[key] = g
    out: dict[int, list[ClassKey]] = {g: [] for g in offers}
    cost_of = {(g, o.key): o.cost for g in offers for o in offers[g]}
    for key, g in taken.items():
        out.setdefault(g, []).append(key)
    for g in out:
        out[g].sort(key=lambda k: (cost_of.get((g, k), math.inf), k))
    return out


def redistribute(members: Mapping[int, Sequence[int]], assigned: Mapping[int, Sequence[ClassKey]],
                 positions: Mapping[int, tuple[float, float]], c: float, R: float
                 ) -> list[tuple[int, int, list[int]]]:
    """CheckNearbyGroupsForRedistribution: moves ``(from group, to group, robots)``.

    A group with more classes than robots takes robots from a group g' within distance R
    that has robots to spare, c * |H^g'| < |g'|; g' keeps max(1, ceil(c * |H^g'|)) robots.
    """
    size = {g: len(m) for g, m in members.items()}
    pool = {g: list(m) for g, m in members.items()}
    moves: list[tuple[int, int, list[int]]] = []
    for g in sorted(members):
        need = len(assigned.get(g, ())) - size[g]
        if need <= 0:
            continue
        px, py = positions[g]
        others = sorted((math.hypot(positions[h][0] - px, positions[h][1] - py), h) for h in members if h != g)
        for d, h in others:
            if need <= 0 or d >= R:
                break
            nh = len(assigned.get(h, ()))
            if not c * nh < size[h]:
                continue
            spare = size[h] - max(1, math.ceil(c * nh))
            take = min(need, spare)
            if take <= 0:
                continue
            robots = pool[h][-take:]
            pool[h] = pool[h][:-take]
            pool[g] = pool[g] + robots
            size[h] -= take
            size[g] += take
            need -= take
            moves.append((h, g, robots))
    return moves


def ancestors(parent: Mapping[int, int | None], g: int, depth: int) -> list[int]:
    """g and its ancestors up to ``depth`` generations back, nearest first."""
    out = [g]
    while len(out) <= depth and parent.get(out[-1]) is not None:
        out.append(parent[out[-1]])  # type: ignore[arg-type]
    return out


def rejoin_target(g: int, candidates: Sequence[int], parent: Mapping[int, int | None],
                  positions: Mapping[int, tuple[float, float]], D: int) -> int | None:
    """RejoinWithClosestGroup: the group that idle group g joins.

    The closest "cousin" (a group sharing an ancestor with g at most D generations back),
    else the closest group; None when there is no candidate.
    """
    if not candidates:
        return None
    mine = set(ancestors(parent, g, D))
    px, py = positions[g]

    def dist(h: int) -> float:
        return math.hypot(positions[h][0] - px, positions[h][1] - py)

    cousins = [h for h in candidates if mine & set(ancestors(parent, h, D))]
    pick = cousins or list(candidates)
    return min(pick, key=lambda h: (dist(h), h))


def split_members(members: Sequence[int], classes: Sequence[ClassKey]) -> list[tuple[list[int], ClassKey]]:
    """SplitGroup: almost-equal sub-groups, one class each (cheapest classes first); classes
    beyond the number of robots are left unattended."""
    m = min(len(members), len(classes))
    if m == 0:
        return []
    base, extra = divmod(len(members), m)
    out = []
    i = 0
    for j in range(m):
        n = base + (1 if j < extra else 0)
        out.append((list(members[i:i + n]), classes[j]))
        i += n
    return out
