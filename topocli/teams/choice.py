"""The pair of robot paths that maximises eq. 6.6.2 (thesis 6.6.1).

For left paths tau_l^a (s -> g_l) and right paths tau_r^b (s -> g_r), the cable lies along
-tau_l^a then tau_r^b, and ``H(-tau_l^a ⊔ tau_r^b) = H(tau_r^b) - H(tau_l^a)``: component i is 1
when object i lies between the cable and the workspace's bottom edge (so pulling the cable in -y
drags it to the basket), 0 when it does not. A pair is admissible when it is embedded (the two
paths share no cell but s and neither visits a cell twice), every component is 0 or 1 and the
cable crosses no ray but those of the enclosed objects, once each (so it can be pulled), the
enclosed objects are all of one colour (and fit into that colour's basket), and the cable is long
enough to lie along both paths. Of those it takes

    max  sum(H) / (max(c_l^a, c_r^b) + 2 Delta)

with Delta the underestimated distance between the workspace and the basket of that colour;
ties go to the cheaper pair, then to the lower (a, b).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from topocli.teams.coarse_grid import PathClass


@dataclass(frozen=True)
class Choice:
    """The chosen pair: indices into the left and right class lists, the colour, the objects
    (indices into the owned list) and eq. 6.6.2's value."""

    a: int
    b: int
    colour: str
    enclosed: tuple[int, ...]
    efficiency: float
    cost: float


def pullable(left: PathClass, right: PathClass, enclosed: tuple[int, ...]) -> bool:
    """The cable crosses each enclosed object's ray once and no other ray: no piece of it lies
    above an object it does not enclose, so pulling it in -y catches exactly the enclosed ones."""
    inside = set(enclosed)
    return all(cl + cr == (1 if i in inside else 0)
               for i, (cl, cr) in enumerate(zip(left.crossings, right.crossings)))


def embedded(left: PathClass, right: PathClass) -> bool:
    """The two paths share only their first cell (s), and neither repeats a cell."""
    a, b = left.cells, right.cells
    sa, sb = set(a), set(b)
    return len(sa) == len(a) and len(sb) == len(b) and sa & sb == {a[0]} and a[0] == b[0]


def choose_pair(left: list[PathClass], right: list[PathClass], kinds: list[str], delta: dict[str, float],
                capacity: dict[str, int], cable_length: float) -> tuple[list[Choice], int]:
    """The admissible pairs, best by eq. 6.6.2 first; and the number of pairs evaluated.

    Parameters
    ----------
    left, right
        The classes found for each robot.
    kinds
        Colour of each owned object.
    delta
        Delta per colour (the underestimated workspace-to-basket distance).
    capacity
        Free places per colour in the team's basket of that colour.
    cable_length
        L: the cable must lie along -tau_l ⊔ tau_r.
    """
    ranked: list[tuple[tuple, Choice]] = []
    evaluated = len(left) * len(right)
    if not evaluated:
        return [], 0
    n = len(kinds)
    HL = np.array([p.h for p in left], dtype=np.int64).reshape(len(left), n)
    HR = np.array([p.h for p in right], dtype=np.int64).reshape(len(right), n)
    CL, CR = np.array([p.cost for p in left]), np.array([p.cost for p in right])
    D = HR[None, :, :] - HL[:, None, :]  # (a, b, objects): H(-tau_l^a ⊔ tau_r^b)
    red = np.array([k == "red" for k in kinds], dtype=bool)
    n_red, n_blue = (D * red).sum(axis=2), (D * ~red).sum(axis=2)
    ok = ((D == 0) | (D == 1)).all(axis=2) & ((n_red > 0) != (n_blue > 0))
    ok &= (CL[:, None] + CR[None, :]) <= cable_length
    for a, b in zip(*np.nonzero(ok)):  # row-major: the order of the loops this replaces
        pl, pr = left[int(a)], right[int(b)]
        enc = tuple(int(i) for i in np.flatnonzero(D[a, b]))
        colour = kinds[enc[0]]
        if colour not in delta or len(enc) > capacity.get(colour, 0):
            continue
        if not embedded(pl, pr) or not pullable(pl, pr, enc):
            continue
        cost = max(pl.cost, pr.cost) + 2.0 * delta[colour]
        value = len(enc) / cost
        ranked.append(((-value, pl.cost + pr.cost, int(a), int(b)),
                       Choice(a=int(a), b=int(b), colour=colour, enclosed=enc, efficiency=value, cost=cost)))
    ranked.sort(key=lambda kc: kc[0])
    return [c for _, c in ranked], evaluated
