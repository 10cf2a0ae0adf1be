"""Compatible pairs of robot classes (Prop. 6.3.1 through Prop. 6.3.2) and the two cost orders."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Literal

from topocli.separate.problem import Problem
from topocli.topology.homotopy import hurewicz

CostOrder = Literal["sum", "max"]
_EPS = 1e-9


def pair_key(c1: float, c2: float, order: CostOrder) -> tuple[float, float]:
    """Sort key of a pair of path costs: ``(sum, max)`` or the sorted lexicographic order (6.4.1)."""
    if order == "sum":
        return (round(c1 + c2, 9), round(max(c1, c2), 9))
    return (round(max(c1, c2), 9), round(min(c1, c2), 9))


def robot_vector(problem: Problem, robot: int, word: Sequence[int], down_key: int) -> tuple[int, ...]:
    """Robot ``robot``'s share of H(C' + arc): ``-H(g1) - H(down1)`` or ``H(g2) + H(down2)``."""
    H = hurewicz(word, problem.n)
    d = problem.down_vectors[down_key]
    if robot == 0:
        return tuple(-a - b for a, b in zip(H, d))
    return tuple(a + b for a, b in zip(H, d))


@dataclass
class PairIndex:
    """Classes of both robots indexed by their H share, so that each new class is matched
    against every compatible class of the other robot in O(number of target vectors)."""

    problem: Problem
    targets: list[tuple[int, ...]] = field(init=False)
    by_share: list[dict[tuple[int, tuple[int, ...]], list]] = field(init=False)

    def __post_init__(self) -> None:
        self.targets = list(self.problem.targets)
        self.by_share = [{}, {}]

    def add(self, robot: int, side: int, share: tuple[int, ...], item) -> list:
        """Record ``item`` (a class of ``robot`` ending on ``side``); return the other robot's
        compatible items (those whose pair is a separating configuration)."""
        p = self.problem
        self.by_share[robot].setdefault((side, share), []).append(item)
        other = 1 - robot
        other_side = 3 - side
        s1, s2 = (side, other_side) if robot == 0 else (other_side, side)
        base = [a + b for a, b in zip(p.cable_H, p.bottom_H[(s2, s1)])]
        found = []
        for t in self.targets:
            need = tuple(ti - bi - si for ti, bi, si in zip(t, base, share))
            found.extend(self.by_share[other].get((other_side, need), ()))
        return found


def lower_bound_other(order: CostOrder, best: tuple[float, float] | None, lb_other: float) -> float:
    """Largest cost a robot's next class may have and still be part of a pair better than ``best``."""
    if best is None:
        return math.inf
    if order == "sum":
        return best[0] - lb_other + _EPS
    return best[0] + _EPS
