"""Section 3.3: words over the cells of the arrangement, the set W_h of one homotopy class, a QP
per word (3.3.1) and the time-allocation refinement (3.3.2).

Expansion of W_h (the thesis's 3.3.1, with loops of four cells): where a word goes
``c_i, c_(i+1), c_(i+2)`` and the two crossings are of lines A then B, the alternative cell
``X = c_i`` with bit B flipped gives ``c_i, X, c_(i+2)``. When X is a free cell with interior, the
four cells are the four sides of lines A and B inside the cell K of the arrangement without A
and B; K is convex and here obstacle-free, so the closed loop ``c_i c_(i+1) c_(i+2) X`` bounds no
obstacle and the new word is in the same homotopy class. A word that comes straight back into a
cell (``c_i, Y, c_i``) loses the detour. Words are explored shortest first.
"""

from __future__ import annotations

import heapq

import numpy as np

from topocli.trajectory.cells import Arrangement, Letter, build_arrangement, path_word
from topocli.trajectory.context import ClassSolution, Context
from topocli.trajectory.model import SolverInfo
from topocli.trajectory.qp import CorridorQP, QPSolution
from topocli.trajectory.timing import refine_durations_lbfgs

Word = tuple[Letter, ...]


def cancel_backtracks(word: list[Letter]) -> list[Letter]:
    """Remove detours ``c, Y, c -> c`` (and repeated letters) until none is left."""
    out: list[Letter] = []
    for c in word:
        if out and out[-1] == c:
            continue
        if len(out) >= 2 and out[-2] == c:
            out.pop()
            continue
        out.append(c)
    return out


def expand_words(arr: Arrangement, w0: list[Letter], max_words: int, min_area: float) -> list[Word]:
    """The words of w0's homotopy class reachable by four-cell exchanges, shortest first.

    Parameters
    ----------
    arr
        The arrangement.
    w0
        A word of free cells, consecutive letters differing in one bit.
    max_words
        Stop after this many words.
    min_area
        Cells with a smaller area count as empty.

    Returns
    -------
    list of words
        ``w0`` (reduced) first, then the others in the order found.
    """
    start = tuple(cancel_backtracks(list(w0)))
    ok_cache: dict[Letter, bool] = {}

    def usable(c: Letter) -> bool:
        if c not in ok_cache:
            ok_cache[c] = arr.is_free(c) and arr.area(c) > min_area
        return ok_cache[c]

    seen = {start}
    order: list[Word] = []
    heap: list[tuple[int, int, Word]] = [(len(start), 0, start)]
    counter = 1
    while heap and len(order) < max_words:
        _, _, w = heapq.heappop(heap)
        order.append(w)
        for i in range(len(w) - 2):
            a, b = np.asarray(w[i]), np.asarray(w[i + 2])
            diff = np.nonzero(a != b)[0]
            if len(diff) != 2:
                continue
            first = int(np.nonzero(np.asarray(w[i + 1]) != a)[0][0])
            second = int(diff[0] if diff[1] == first else diff[1])
            x = list(w[i])
            x[second] = 1 - x[second]
            X = tuple(x)
            if X == w[i + 1] or not usable(X):
                continue
            nw = tuple(cancel_backtracks(list(w[:i + 1]) + [X] + list(w[i + 2:])))
            if nw not in seen:
                seen.add(nw)
                heapq.heappush(heap, (len(nw), counter, nw))
                counter += 1
    return order


def solve_homotopy(ctx: "Context", guide: np.ndarray) -> "ClassSolution | None":
    """The homotopy method for one class: W_h from the guide's word, one QP per word, timing.

    Parameters
    ----------
    ctx
        The planner's context.
    guide
        A representative path of the class.

    Returns
    -------
    ClassSolution or None
        None when no word's QP was feasible (or the guide meets a cell inside an inflated obstacle).
    """
    req = ctx.req
    arr = build_arrangement(ctx.obstacles, ctx.world.workspace, ctx.radius + ctx.pad)
    w0 = path_word(arr, guide)
    if not all(arr.is_free(c) for c in w0):
        return None
    scale = max(ctx.world.workspace.width, ctx.world.workspace.height)
    words = expand_words(arr, w0, req.max_words, 1e-8 * scale * scale)
    # The QP budget: at most half of it on one equal-time QP per word (the thesis's start),
    # the rest on the time refinement of the three best words.
    budget = req.qp_budget
    history: list[tuple[int, float]] = []
    results: list[tuple[float, int, Word, CorridorQP, QPSolution]] = []
    solves = 0
    for w in words[: max(1, budget // 2)]:
        qp = CorridorQP([arr.region(c) for c in w], ctx.bc, req.degree, req.order, ctx.continuity)
        sol = qp.solve(np.full(len(w), req.tf / len(w)), gradient=True)
        solves += 1
        if sol.status == "optimal":
            results.append((sol.cost, len(results), w, qp, sol))
            if not history or sol.cost < history[-1][1]:
                history.append((solves, sol.cost))
    if not results:
        return None
    results.sort(key=lambda r: (r[0], r[1]))
    first_cost = history[0][1]
    best_cost, _, best_word, _, best = results[0]
    iterations = 0
    top = results[:3]
    for idx, (_, _, w, qp, sol) in enumerate(top):
        share = (budget - solves) // (len(top) - idx)
        if share < 2:
            break
        tr = refine_durations_lbfgs(qp.solve, sol.durations, req.tf, share, first=sol, evals0=solves)
        solves += tr.qp_solves
        iterations += tr.iterations
        history += [(e, c) for e, c in tr.history if c < history[-1][1]]
        if tr.best.status == "optimal" and tr.best.cost < best_cost:
            best_cost, best_word, best = tr.best.cost, w, tr.best
    return ClassSolution(
        control=best.control, durations=best.durations, cost=best.cost, cost_initial=first_cost,
        status="locally_optimal", anytime=history, regions=[arr.region(c) for c in best_word],
        solver=SolverInfo(name="cell words + clarabel QP per word + time-allocation descent", status=best.status,
                          qp_solves=solves, iterations=iterations, words_tried=len(results)))
