"""Homotopy tracking of the simulated cable and the word updates of 6.5.2 (eq. 6.5.27-6.5.28)."""

from __future__ import annotations

import itertools

import numpy as np

from topocli.dynamics.control import Gains
from topocli.dynamics.events import float_word
from topocli.dynamics.model import Scene, chain_from_polyline, pack_state
from topocli.dynamics.simulator import NewPlan, SimState, Simulator
from topocli.dynamics.tracking import cable_word, order_across
from topocli.dynamics.words import (
    adjacent_transpositions,
    apply_order_change,
    replan_words,
    splits,
    swap_adjacent_letters,
)
from topocli.separate.conditions import final_cable_word


def test_swap_of_two_objects_swaps_their_letters_hand_case():
    # Objects 1 (x = 2) and 2 (x = 4); a cable passing above both crosses ray 1 then ray 2.
    cable = np.array([[0.0, 5.0], [6.0, 5.0]])
    before = np.array([[2.0, 1.0], [4.0, 2.0]])
    assert cable_word(cable, before, (0.0, 1.0)) == (1, 2)
    # Object 2 moves to x = 1 (left of object 1): the letters swap (6.5.2).
    after = np.array([[2.0, 1.0], [1.0, 2.0]])
    assert cable_word(cable, after, (0.0, 1.0)) == (2, 1)
    old, new = order_across(before, (0.0, 1.0)), order_across(after, (0.0, 1.0))
    assert adjacent_transpositions(old, new) == [(1, 0)]
    assert apply_order_change((1, 2), old, new) == (2, 1)
    # The target word of a separating configuration gets the same swap, other letters untouched.
    assert apply_order_change((3, 1, 2, -3), old, new) == (3, 2, 1, -3)
    assert swap_adjacent_letters((1, 3, 2), 1, 2) == (1, 3, 2)  # not side by side: unchanged
    assert swap_adjacent_letters((-2, -1), 1, 2) == (-1, -2)


def test_order_change_through_several_rays_is_a_sequence_of_neighbour_swaps():
    old, new = [0, 1, 2, 3], [3, 0, 2, 1]
    swaps = adjacent_transpositions(old, new)
    cur = list(old)
    for a, b in swaps:
        i = cur.index(a)
        assert cur[i + 1] == b
        cur[i], cur[i + 1] = b, a
    assert cur == new


def test_replan_words_reach_the_separating_configuration():
    # 6.5.28: every pair of 6.5.27 carries the current cable word g_c to the target g_sc.
    for g_c, g_sc in [((), (1, 2)), ((1,), (1, 2)), ((2, -1), (1, 3, 2)), ((1, 2, 3), ())]:
        pairs = replan_words(g_c, g_sc)
        assert 1 <= len(pairs) <= (len(g_c) + 1) * (len(g_sc) + 1)
        for h1, h2 in pairs:
            assert final_cable_word(g_c, h1, h2) == g_sc
        assert len(splits(g_sc)) == len(g_sc) + 1
    # Hand case: cable r1+, target r1+ r2+: robot 2 crosses ray 2 (h1 = e, h2 = r2+), or robot 1
    # undoes r1 and robot 2 adds both (h1 = r1+, h2 = r1+ r2+ with f_c = r1+, f_sc = e).
    pairs = replan_words((1,), (1, 2))
    assert ((), (2,)) in pairs and ((1,), (1, 2)) in pairs and ((1, -2, -1), ()) in pairs


def _two_disk_scene(v_disk):
    chain_q, L = chain_from_polyline(np.array([[0.5, 8.0], [9.5, 8.0]]), 10)
    sc = Scene(L=L, m=0.2 * L, m_left=5.0, m_right=5.0, r_end=0.2, radii=np.array([0.5, 0.5]),
               m_obj=np.array([1.0, 1.0]), c_v=0.2, c_s=2.0, mu=0.0, bounds=np.array([0.0, 0.0, 10.0, 10.0]),
               delta=0.05)
    q0 = pack_state(chain_q, np.array([[4.0, 3.0], [6.0, 5.0]]))
    qd0 = np.zeros_like(q0)
    qd0[sc.n + 2 + 1] = v_disk  # disk 2 drifts left, passing below the cable and disk 1's level
    return sc, q0, qd0


def test_simulator_tracks_order_swap_and_calls_the_replanner():
    sc, q0, qd0 = _two_disk_scene(-1.0)
    g = Gains.critically_damped(5.0, 2.0, 20.0, 0.5, 1.0)
    paths = (np.array([[0.5, 8.0]]), np.array([[9.5, 8.0]]))  # robots hold still
    seen: list[SimState] = []

    def replanner(state: SimState) -> NewPlan | None:
        seen.append(state)
        return None

    sim = Simulator(sc, q0, qd0, 1e-3, paths, (g, g), (0.0, 1.0), target_word=(1, 2), replanner=replanner)
    assert sim.cable == (1, 2)
    out = sim.run(4.0, stop_on_arrival=False)
    assert [r.trigger for r in out.replans].count("order") == 1
    assert seen[0].target_word == (2, 1)
    assert out.target_word == (2, 1)
    assert out.cable_word == (2, 1)  # tracked from the geometry, agrees with the letter swap
    assert sc.objects(out.q)[1, 0] < 4.0


def test_object_drifting_onto_a_path_triggers_a_replan_once_per_cooldown():
    sc, q0, qd0 = _two_disk_scene(0.0)
    qd0[sc.n + 2 + 2] = 1.0  # disk 1 (x = 4) drifts up across robot 1's path along y = 6.5 at t ~ 3
    g = Gains.critically_damped(5.0, 2.0, 20.0, 0.1, 1.0)
    paths = (np.array([[0.5, 8.0], [0.5, 6.5], [9.0, 6.5]]), np.array([[9.5, 8.0], [9.5, 7.0]]))
    calls: list[SimState] = []

    def replanner(state: SimState) -> NewPlan | None:
        calls.append(state)
        return None

    sim = Simulator(sc, q0, qd0, 1e-3, paths, (g, g), (0.0, 1.0), replanner=replanner, cooldown=10.0)
    out = sim.run(6.0, stop_on_arrival=False)
    path_calls = [c for c in calls if c.trigger == "path"]
    assert len(path_calls) == 1  # the cooldown holds back the repeats while the disk sits on it
    assert path_calls[0].blocked_robot == 0
    c = path_calls[0].centres[0]
    assert abs(c[1] - 6.5) < 0.5 + 1e-6 and 2.0 < path_calls[0].time < 3.5
    assert out.replans[0].trigger == "path"


def test_tracked_word_equals_recomputed_word_every_frame():
    sc, q0, qd0 = _two_disk_scene(-1.0)
    g = Gains.critically_damped(5.0, 2.0, 20.0, 0.5, 1.0)
    paths = (np.array([[0.5, 8.0], [0.5, 1.0]]), np.array([[9.5, 8.0], [9.5, 1.0]]))  # both drive down
    sim = Simulator(sc, q0, qd0, 1e-3, paths, (g, g), (0.0, 1.0), frame_every=0.01)
    out = sim.run(12.0)
    tr = out.trajectory
    words = {cable_word(w, c, (0.0, 1.0)) for w, c in zip(tr.joints, tr.centres)}
    assert len(words) >= 2  # the word changed during the run
    for w, c, tracked in zip(tr.joints, tr.centres, tr.words):
        assert cable_word(w, c, (0.0, 1.0)) == tracked
    assert out.word_changes >= 1


def test_splits_are_all_factorisations():
    w = (1, -2, 3)
    for f, b in splits(w):
        assert f + b == w
    assert len({f for f, _ in splits(w)}) == 4
    assert list(itertools.chain.from_iterable(splits(()))) == [(), ()]


def test_compiled_float_word_equals_exact_word_on_random_polylines():
    rng = np.random.default_rng(5)
    for _ in range(200):
        centres = rng.uniform(0, 10, (int(rng.integers(1, 7)), 2))
        # Long segments cross several rays at once (in-segment order matters), short ones few.
        pts = rng.uniform(-2, 12, (int(rng.integers(2, 12)), 2))
        d = (0.0, 1.0) if rng.random() < 0.7 else tuple(np.array([0.6, 0.8]) * rng.choice([-1, 1]))
        out = np.zeros(len(pts) * len(centres), dtype=np.int64)
        k = float_word(pts, centres, d[0], d[1], out)
        assert tuple(out[:k].tolist()) == cable_word(pts, centres, d)
