"""The group subroutines of Algorithm 1 and Proposition 4.2.1 on hand-built cases."""

from __future__ import annotations

import numpy as np

from topocli.explore.groups import (Offer, ancestors, assign_classes, redistribute, rejoin_target,
                                    same_class, split_members)
from topocli.explore.quotient import goal_tails
from topocli.explore.space import build_view
from topocli.explore.occupancy import FREE, OBSTACLE, UNKNOWN
from topocli.topology.rays import RaySet


def test_prop_421_equality():
    # Exact comparison for an interior unknown component ...
    assert same_class({1: 1, 2: 0}, False, {1: 1, 2: 0}, False)
    assert not same_class({1: 1, 2: 0}, False, {1: 2, 2: 1}, False)
    # ... modulo all-ones when it touches the boundary (a loop around everything lies in L).
    assert same_class({1: 1, 2: 0}, True, {1: 2, 2: 1}, False)
    assert not same_class({1: 1, 2: 0}, True, {1: 2, 2: 0}, True)
    # Only obstacles known at both cycles count.
    assert same_class({1: 1, 2: 5}, False, {1: 1, 3: -1}, False)
    assert not same_class({1: 1, 2: 5}, False, {1: 0, 3: -1}, False)


def offer(key, cost, H=None, mod=False):
    return Offer(key=key, cost=cost, H=H or {}, modulo_ones=mod)


def test_assign_keeps_last_class_then_shortest():
    a, b, c = (0, (0,)), (0, (1,)), (1, (0,))
    offers = {1: [offer(a, 5.0, {7: 0}), offer(b, 6.0, {7: 1}), offer(c, 9.0, {7: 0})],
              2: [offer(a, 4.0, {7: 0}), offer(b, 8.0, {7: 1}), offer(c, 3.0, {7: 0})]}
    # Group 1 followed H = 1 last cycle: it keeps b; a and c go to whoever is nearer (group 2).
    out = assign_classes(offers, {1: ({7: 1}, False), 2: None})
    assert out == {1: [b], 2: [c, a]}
    # Without a history, every class goes to its shortest path.
    assert assign_classes(offers, {1: None, 2: None}) == {1: [b], 2: [c, a]}
    # Two groups following H = 0: each keeps its own cheapest match (a and c), b goes to the
    # shorter path.
    assert assign_classes(offers, {1: ({7: 0}, False), 2: ({7: 0}, False)}) == {1: [a, b], 2: [c]}
    # Both matching only a: the cheaper match keeps it, the other group gets the rest.
    only_a = {1: [offer(a, 5.0, {7: 0}), offer(b, 6.0, {7: 1})],
              2: [offer(a, 4.0, {7: 0}), offer(b, 7.0, {7: 1})]}
    assert assign_classes(only_a, {1: ({7: 0}, False), 2: ({7: 0}, False)}) == {1: [b], 2: [a]}


def test_redistribute_moves_spare_robots_within_R():
    members = {1: [0], 2: [1, 2, 3, 4], 3: [5, 6, 7]}
    assigned = {1: ["x", "y", "z"], 2: ["w"], 3: ["v"]}
    pos = {1: (0.0, 0.0), 2: (3.0, 0.0), 3: (50.0, 0.0)}
    moves = redistribute(members, assigned, pos, c=1.5, R=5.0)
    # Group 1 needs 2 more; group 2 (1 class, 4 robots) keeps max(1, ceil(1.5)) = 2, gives 2;
    # group 3 is beyond R.
    assert moves == [(2, 1, [3, 4])]
    assert redistribute(members, assigned, pos, c=1.5, R=2.0) == []


def test_rejoin_prefers_cousins_within_D():
    parent = {1: None, 2: 1, 3: 1, 4: 2, 5: 2, 6: 3}
    pos = {4: (0.0, 0.0), 5: (10.0, 0.0), 6: (1.0, 0.0)}
    assert ancestors(parent, 4, 2) == [4, 2, 1]
    # 5 shares parent 2 with 4 (one generation); 6 only the grandparent 1.
    assert rejoin_target(4, [5, 6], parent, pos, D=1) == 5
    # With D = 2 both are cousins and the closer one wins.
    assert rejoin_target(4, [5, 6], parent, pos, D=2) == 6
    # No cousin at all within D = 0: the closest group.
    assert rejoin_target(4, [5, 6], parent, pos, D=0) == 6
    assert rejoin_target(4, [], parent, pos, D=2) is None


def test_split_almost_equal_cheapest_first():
    assert split_members([0, 1, 2, 3, 4], ["a", "b"]) == [([0, 1, 2], "a"), ([3, 4], "b")]
    # More classes than robots: the dearest are left unattended (4.4.3: one robot picks one).
    assert split_members([7], ["a", "b", "c"]) == [([7], "a")]
    assert split_members([], ["a"]) == []


def test_goal_tails_differ_by_a_loop_in_L():
    """Two goal cells next to one interior unknown component, on either side of a ray: the
    pieces into L differ by the crossing of that ray inside L, so path + tail gives one class."""
    state = np.full((40, 60), FREE, np.int8)
    state[10:14, 20:24] = OBSTACLE          # obstacle, ray upwards from (2.2, 1.2)
    state[20:30, 10:35] = UNKNOWN           # an unknown slab above it, across the ray
    view = build_view(state, np.zeros(state.shape, bool), 1.0, (0.0, 0.0), 0.1)
    rays = RaySet(np.array([[2.2317, 1.2113]]), (0.0, 1.0))
    left, right = 18 * 60 + 15, 18 * 60 + 30   # goal cells below the slab, either side of the ray
    assert view.goal_comp.ravel()[left] >= 0 and view.goal_comp.ravel()[right] >= 0
    tails = goal_tails(view, rays, np.array([left, right]))
    # The straight move left -> right below the slab crosses the ray once (left to right: +1);
    # the tails must make up for it: tail(left) - tail(right) = +1.
    hop = rays.segment_letters(tuple(view.xy(left)), tuple(view.xy(right)))
    assert hop == (1,)
    assert int(tails[0, 0] - tails[1, 0]) == 1


def test_fast_dilation_equals_scipy():
    from scipy import ndimage

    from topocli.explore.space import _disk, _disk_offsets, dilate, kernel
    from topocli.world.grid import inflate

    rng = np.random.default_rng(1)
    mask = rng.random((57, 83)) < 0.03
    for r in (0.6, 1.0, 2.75, 3.3, 5.0):
        np.testing.assert_array_equal(dilate(mask, kernel(r)), inflate(mask, r))
        disk = _disk(_disk_offsets(r + 1.5))
        np.testing.assert_array_equal(dilate(mask, disk), ndimage.binary_dilation(mask, structure=disk))
