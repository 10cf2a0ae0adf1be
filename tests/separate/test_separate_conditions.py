"""Propositions 6.3.1 and 6.3.2 on words and vectors, and the admissible class bound."""

from __future__ import annotations

import math

from hypothesis import given, settings
from hypothesis import strategies as st

from topocli.separate.conditions import carries, final_cable_word, separates, separating_targets
from topocli.separate.heuristic import RayGeometry, enumerate_words, word_bound, word_constraints, vertical_travel
from topocli.topology.homotopy import concat, inverse, reduce_word

KINDS = ["red", "red", "red", "blue", "blue", "blue"]
letters = st.integers(min_value=-6, max_value=6).filter(lambda x: x != 0)
words = st.lists(letters, max_size=8).map(reduce_word)


def test_prop_632_thesis_example() -> None:
    # Figure 6.1(b): h(C) = r1+ b5+ r2+ r3+ b5-; robot paths that only unwind b5 at both ends.
    cable = (1, 5, 2, 3, -5)
    h1 = (5,)  # robot 1 crosses b5 first: -tau1 prepends b5-
    h2 = (5,)
    final = final_cable_word(cable, h1, h2)
    assert final == (-5, 1, 5, 2, 3)
    assert carries(cable, h1, h2, final)
    assert not carries(cable, h1, h2, cable)


def test_prop_632_empty_paths_keep_the_cable() -> None:
    assert carries((1, -2), (), (), (1, -2))
    assert not carries((1, -2), (), (), (1,))


@settings(max_examples=200, deadline=None, derandomize=True)
@given(words, words, words, words)
def test_prop_632_holds_exactly_for_the_final_word(cable, h1, h2, other) -> None:
    final = final_cable_word(cable, h1, h2)
    assert carries(cable, h1, h2, final)
    # h(C) h(tau2) h(C')^-1 h(tau1)^-1 is the identity only for that C'.
    assert carries(cable, h1, h2, other) == (other == final)
    # Solving Prop. 6.3.2 for h(C) instead gives the initial cable back.
    assert concat(concat(h1, final), inverse(h2)) == reduce_word(cable)


def test_prop_631_thesis_example() -> None:
    # H(C) + H(dW1) = [0,0,0,-1,-1,-1] and H(C) + H(dW2) = [1,1,1,0,0,0] both separate.
    assert separates([0, 0, 0, -1, -1, -1], KINDS, "either") == "blue"
    assert separates([1, 1, 1, 0, 0, 0], KINDS, "either") == "red"
    assert separates([1, 1, 1, 0, 0, 0], KINDS, "blue") is None
    # Figure 6.6: winding one object twice, or in different directions, is not accepted.
    assert separates([1, 1, 2, 0, 0, 0], KINDS, "either") is None
    assert separates([1, -1, -1, 0, 0, 0], KINDS, "either") is None
    assert separates([1, 1, 1, 0, 1, 0], KINDS, "red") is None
    assert separates([0] * 6, KINDS, "either") is None


def test_separating_targets() -> None:
    t = separating_targets(KINDS, "either")
    assert set(t) == {(1, 1, 1, 0, 0, 0), (-1, -1, -1, 0, 0, 0), (0, 0, 0, 1, 1, 1), (0, 0, 0, -1, -1, -1)}
    assert all(separates(v, KINDS, "either") for v in t)
    assert separating_targets(KINDS + ["grey"], "red") == [(1, 1, 1, 0, 0, 0, 0), (-1, -1, -1, 0, 0, 0, 0)]


GEO = RayGeometry(x=(3.0, 6.0, 8.0), top=(4.0, 7.0, 3.0), bottom=(2.0, 5.0, 1.0), edge_x={1: 0.5, 2: 9.5})


def test_word_bound_cases() -> None:
    q = (1.0, 1.0)
    # No word: straight to the edge.
    assert word_bound(GEO, q, (), 1) == 0.5
    # Cross ray 1 left to right above its object, then come back to the left edge below it.
    b = word_bound(GEO, q, (1,), 1)
    assert math.isclose(b, math.hypot(2.0 + 2.5, 3.0 + 2.0))
    # Crossing right to left from the left of a ray needs a pass below its object first.
    assert word_bound(GEO, q, (-2,), 2) >= word_bound(GEO, q, (2,), 2)


@settings(max_examples=100, deadline=None, derandomize=True)
@given(st.lists(st.integers(-3, 3).filter(lambda x: x != 0), max_size=4).map(reduce_word),
       st.floats(0.5, 9.5), st.floats(0.5, 9.5), st.sampled_from([1, 2]))
def test_bound_forms_agree_and_grow(word, x, y, side) -> None:
    q = (x, y)
    b = word_bound(GEO, q, word, side)
    right = tuple(x > xj for xj in GEO.x)
    fx, ch, cons = word_constraints(GEO, right, word, side)
    assert math.isclose(b, math.hypot(abs(x - fx) + ch, vertical_travel(cons, y)), abs_tol=1e-9)
    # Prefix bound (open) never exceeds the bound of an extension.
    for k in range(len(word) + 1):
        assert word_bound(GEO, q, word[:k], side, complete=False) <= b + 1e-9


def test_enumeration_is_in_bound_order_and_has_no_repeats() -> None:
    seen = list(enumerate_words(GEO, (1.0, 1.0), [1, 2], 3))
    bounds = [b for b, _, _ in seen]
    assert bounds == sorted(bounds)
    for _, _, w in seen:
        assert len({abs(a) for a in w}) == len(w)
    # 2 sides x sum_k 3!/(3-k)! 2^k words = 2 x (1 + 6 + 24 + 48)
    assert len(seen) == 2 * 79


def _eager_enumeration(geo, q, sides, n):
    """The enumeration as first written (every child pushed at once): the reference order."""
    import heapq

    from topocli.separate.heuristic import start_state, state_bound, step_state

    heap = [(0.0, 0, s, (), start_state(geo, q)) for s in sides]
    heapq.heapify(heap)
    while heap:
        b, done, s, w, st = heapq.heappop(heap)
        if done:
            yield b, s, w
            continue
        heapq.heappush(heap, (max(b, state_bound(geo, st, s)), 1, s, w, st))
        used = {abs(a) for a in w}
        for k in range(1, n + 1):
            if k not in used:
                for letter in (k, -k):
                    st2 = step_state(geo, st, letter)
                    heapq.heappush(heap, (max(b, state_bound(geo, st2, None)), 0, s, (*w, letter), st2))


def test_lazy_enumeration_yields_the_eager_order_and_stops_at_its_budget() -> None:
    from topocli.separate.heuristic import EnumerationBudget

    for q in ((1.0, 1.0), (2.5, 0.2), (0.1, 3.0)):
        assert list(enumerate_words(GEO, q, [1, 2], 3)) == list(_eager_enumeration(GEO, q, [1, 2], 3))
    budget = EnumerationBudget(limit=20)
    part = list(enumerate_words(GEO, (1.0, 1.0), [1, 2], 3, budget=budget))
    assert budget.hit and budget.expanded == 20 and 0 < len(part) < 2 * 79
    assert part == list(_eager_enumeration(GEO, (1.0, 1.0), [1, 2], 3))[:len(part)]
