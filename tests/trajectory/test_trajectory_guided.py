"""The guided method on the Fig. 3.6 scene: every class found, verified independently."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from topocli.errors import InputError
from topocli.topology.rays import RaySet
from topocli.topology.signature import polyline_signature
from topocli.trajectory.check import sample
from topocli.trajectory.model import TrajectoryRequest
from topocli.trajectory.planner import plan_trajectory
from topocli.world.model import World

MAPS = Path(__file__).resolve().parents[2] / "maps" / "trajectory"


def _world(name: str) -> World:
    return World.model_validate(yaml.safe_load((MAPS / name).read_text()))


@pytest.fixture(scope="module")
def fig36_all():
    return plan_trajectory(_world("fig3_6.yaml"), TrajectoryRequest(class_spec="all", qp_budget=40))


def test_guided_finds_all_four_classes_of_fig36(fig36_all) -> None:
    res = fig36_all
    assert res.status == "ok"
    assert sorted(tuple(t.H) for t in res.trajectories) == [(0, 0), (0, 1), (1, 0), (1, 1)]
    costs = [t.cost for t in res.trajectories]
    assert costs == sorted(costs)
    rays = RaySet(np.asarray(res.reference_points), tuple(res.ray_direction))
    for t in res.trajectories:
        assert t.verification.ok
        # Re-check here from the stored segments (not the stored samples).
        C = np.array([s.control_points for s in t.segments])
        S = sample(C, np.asarray(t.durations), 300)
        assert polyline_signature(S[:, 1:3], rays).H == t.H
        assert t.cost <= t.cost_initial + 1e-9
        assert sum(t.durations) == pytest.approx(10.0)
        assert np.allclose(t.samples[0][1:5], [1, 1, 0, 0], atol=1e-6)
        assert np.allclose(t.samples[-1][1:5], [9, 9, 0, 0], atol=1e-6)


def test_single_homotopy_class_and_jerk_and_disk_robot() -> None:
    w = _world("fig3_6.yaml")
    w.robots[0].radius = 0.2
    res = plan_trajectory(w, TrajectoryRequest(class_spec="r1+", order=3, degree=9, qp_budget=20,
                                               vehicle="unicycle"))
    assert res.status == "ok" and len(res.trajectories) == 1
    t = res.trajectories[0]
    assert t.h == [1] and t.verification.ok
    assert t.verification.clearance >= 0.2
    assert t.verification.continuity_order == 3
    assert t.feedforward is not None and t.feedforward.columns[-1] == "turn_rate"


def test_bad_requests_are_input_errors() -> None:
    w = _world("fig3_6.yaml")
    with pytest.raises(InputError, match="non-looping"):
        plan_trajectory(w, TrajectoryRequest(class_spec="[2,0]"))
    with pytest.raises(InputError, match="Proposition 3.2.1"):
        plan_trajectory(w, TrajectoryRequest(class_spec="[1,0]", segments=1))
    with pytest.raises(InputError, match="inside an obstacle"):
        plan_trajectory(w, TrajectoryRequest(class_spec="all", start=(4.0, 4.0)))
    with pytest.raises(InputError, match="degree"):
        plan_trajectory(w, TrajectoryRequest(class_spec="all", degree=3))


def test_nonconvex_obstacles_hulls() -> None:
    base = {"workspace": {"xmin": 0, "ymin": 0, "xmax": 10, "ymax": 10},
            "robots": [{"start": [1, 1], "goal": [9, 9]}]}
    ell = [[3, 3], [6, 3], [6, 4], [4, 4], [4, 6], [3, 6]]
    ok = World.model_validate({**base, "obstacles": [{"type": "polygon", "points": ell}]})
    res = plan_trajectory(ok, TrajectoryRequest(class_spec="all", k=2, qp_budget=10))
    assert res.status == "ok" and any("convex hull" in n for n in res.notes)
    clash = World.model_validate({**base, "obstacles": [
        {"type": "polygon", "points": ell}, {"type": "polygon", "points": [[4.5, 4.5], [5.5, 4.5], [5, 5.5]]}]})
    with pytest.raises(InputError, match="convex hulls"):
        plan_trajectory(clash, TrajectoryRequest(class_spec="all"))


# Costs of the guided method on Fig. 3.6 before Newton's time allocation (L-BFGS, 135 QP
# evaluations in all): the Newton refinement must reach each of them (within 2e-6, the
# tolerance of its stopping rule) with fewer evaluations.
FIG36_LBFGS_COSTS = {(0, 0): 2.2393026, (1, 1): 2.3167894, (0, 1): 5.8694622, (1, 0): 6.3848660}


def test_guided_costs_and_qp_counts_on_fig36(fig36_all) -> None:
    for t in fig36_all.trajectories:
        assert t.cost <= FIG36_LBFGS_COSTS[tuple(t.H)] * (1 + 2e-6)
    assert sum(t.solver.qp_solves for t in fig36_all.trajectories) <= 100


def test_greedy_cut_equals_one_point_at_a_time() -> None:
    from topocli.trajectory.corridor import _greedy_pieces, _Separator, densify
    from topocli.trajectory.obstacles import convex_obstacles

    w = _world("fig3_6.yaml")
    obs, _ = convex_obstacles(w)
    guides = [densify(np.array(g), 0.025) for g in ([[1.0, 1.0], [1.5, 6.0], [4.0, 9.5], [9.0, 9.0]],
                                                     [[1.0, 1.0], [9.5, 2.0], [9.0, 9.0]])]

    def reference(pts, sep, need):
        proj, pieces, a = pts @ sep.U.T, [], 0
        while a < len(pts) - 1:
            smin, b = proj[a].copy(), a
            while b + 1 < len(pts) and np.all(sep.margins(np.minimum(smin, proj[b + 1])).max(axis=1) >= need):
                smin, b = np.minimum(smin, proj[b + 1]), b + 1
            pieces.append((a, b))
            a = b
        return pieces

    for normals in (None, [ob.outward_normals() for ob in obs]):
        sep = _Separator(obs, face_normals=normals)
        for guide in guides:
            for need in (0.0, 0.05):
                cut = _greedy_pieces(guide, sep, need)
                assert cut == reference(guide, sep, need) and len(cut) >= 2
