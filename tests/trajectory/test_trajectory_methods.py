"""The homotopy (3.3) and MIQP (3.2) methods, the cell arrangement and the MIQP's ray counts."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from topocli.trajectory.cells import build_arrangement, path_word
from topocli.trajectory.homotopy_words import cancel_backtracks, expand_words
from topocli.trajectory.miqp import run_watchdog, ray_crossings, thesis_rays
from topocli.trajectory.model import TrajectoryRequest
from topocli.trajectory.obstacles import convex_obstacles
from topocli.trajectory.planner import plan_trajectory
from topocli.world.model import World

MAPS = Path(__file__).resolve().parents[2] / "maps" / "trajectory"


def _world(name: str) -> World:
    return World.model_validate(yaml.safe_load((MAPS / name).read_text()))


def test_path_word_steps_one_bit_and_expansion_keeps_cells_free() -> None:
    w = _world("fig3_6.yaml")
    obs, _ = convex_obstacles(w)
    arr = build_arrangement(obs, w.workspace, 0.01)
    path = np.array([[1.0, 1.0], [6.5, 2.0], [9.0, 6.0], [9.0, 9.0]])
    word = path_word(arr, path)
    assert word[0] == arr.letter(path[0]) and word[-1] == arr.letter(path[-1])
    for a, b in zip(word[:-1], word[1:]):
        assert sum(x != y for x, y in zip(a, b)) == 1
    assert all(arr.is_free(c) for c in word)
    words = expand_words(arr, word, 30, 1e-8)
    assert words[0] == tuple(cancel_backtracks(word)) and len(set(words)) == len(words) > 1
    for wd in words:
        assert wd[0] == word[0] and wd[-1] == word[-1]
        assert all(arr.is_free(c) for c in wd)
        for a, b in zip(wd[:-1], wd[1:]):
            assert sum(x != y for x, y in zip(a, b)) == 1


def test_cancel_backtracks() -> None:
    a, b, c = (0, 0), (0, 1), (1, 1)
    assert cancel_backtracks([a, b, a, b, c]) == [a, b, c]
    assert cancel_backtracks([a, b, c, b, a]) == [a]


def test_homotopy_method_two_classes() -> None:
    w = _world("fig3_6.yaml")
    for spec, h in (("r1+ r2+", [1, 2]), ("e", [])):
        res = plan_trajectory(w, TrajectoryRequest(class_spec=spec, method="homotopy", qp_budget=30))
        assert res.status == "ok"
        t = res.trajectories[0]
        assert t.h == h and t.verification.ok and t.solver.words_tried >= 1
        assert all(s.region is not None for s in t.segments)  # one cell per segment


def test_thesis_rays_count_like_the_world_rays_up_to_a_constant() -> None:
    # Two paths of one class cross the thesis's rays equally often; different classes differ.
    w = _world("fig3_6.yaml")
    obs, _ = convex_obstacles(w)
    arr = build_arrangement(obs, w.workspace, 0.01)
    rays = thesis_rays(arr, obs)
    below = np.array([[1.0, 1.0], [6.0, 1.0], [9.5, 4.0], [9.0, 9.0]])
    below2 = np.array([[1.0, 1.0], [7.5, 2.0], [9.0, 9.0]])
    above = np.array([[1.0, 1.0], [1.0, 9.5], [9.0, 9.0]])
    hb = [ray_crossings(below, r) for r in rays]
    assert hb == [ray_crossings(below2, r) for r in rays]
    assert hb != [ray_crossings(above, r) for r in rays]


def test_watchdog_kills_a_hung_solver() -> None:
    out = run_watchdog({}, timeout=0.5, entry="import time; time.sleep(30)")
    assert out.status == "hung" and "killed by the watchdog after 0.5 s" in out.reason
    assert out.payload is None


def test_watchdog_reports_a_crash_and_a_solver_error() -> None:
    crash = run_watchdog({}, timeout=20, entry="import os; os.abort()")
    assert crash.status == "crashed" and crash.exit_code not in (0, None) and "died" in crash.reason
    # the real child on data SCIP cannot use: the solver's exception comes back as an error
    err = run_watchdog({"never": "read"}, timeout=60)
    assert err.status == "error" and "KeyError" in err.reason


@pytest.mark.slow
def test_miqp_on_fig36_reports_status_gap_and_verifies() -> None:
    w = _world("fig3_6.yaml")
    res = plan_trajectory(w, TrajectoryRequest(class_spec="[0,0]", method="miqp", time_limit=20))
    t = res.trajectories[0]
    # Within 20 s SCIP may or may not prove optimality (it does on a fast idle machine): the
    # result's status must say which.
    proved = t.solver.status.startswith("optimal")
    assert res.status == ("optimal" if proved else "ok"), (res.status, t.solver.status)
    assert t.verification.ok and "SCIP" in t.solver.name
    assert t.solver.gap is not None and t.solver.bound is not None
    if proved:
        assert t.solver.gap <= 1e-4 and t.solver.bound <= t.cost * (1 + 1e-6)
    assert t.cost <= t.cost_initial * (1 + 1e-6)


def test_flat_feedforward_on_a_circle() -> None:
    from topocli.trajectory.flat import feedforward

    R, w = 2.0, 0.5
    t = np.linspace(0, 4, 9)
    S = np.column_stack([t, R * np.cos(w * t), R * np.sin(w * t), -R * w * np.sin(w * t), R * w * np.cos(w * t),
                         -R * w * w * np.cos(w * t), -R * w * w * np.sin(w * t)])
    cols, rows = feedforward(S, "unicycle")
    assert cols == ["t", "speed", "heading", "turn_rate"]
    assert np.allclose([r[1] for r in rows], R * w) and np.allclose([r[3] for r in rows], w)
    _, car = feedforward(S, "car", wheelbase=0.5)
    assert np.allclose([r[3] for r in car], np.arctan(0.5 / R))
    S[0, 3:5] = 0.0
    assert feedforward(S, "unicycle")[1][0][2:] == [None, None]


def test_proposition_321_count() -> None:
    from topocli.trajectory.planner import proposition_321_segments

    w = _world("fig3_6.yaml")
    obs, _ = convex_obstacles(w)
    straight = np.array([[1.0, 1.0], [9.0, 9.0]])
    m, ns = proposition_321_segments(straight, obs, 2)
    assert ns == 4 * (m - 1) + 1 and m >= 4
