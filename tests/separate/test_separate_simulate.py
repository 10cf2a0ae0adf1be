"""`separate --simulate` at the library level: the Fig. 6.17 reproduction and bad input."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from topocli.errors import InputError
from topocli.separate.models import SeparateRequest
from topocli.separate.problem import build_problem
from topocli.separate.sim_models import SimulateOptions
from topocli.separate.simulate import build_scene, final_loop, simulate_plan
from topocli.separate.solve import solve
from topocli.topology.homology import winding_numbers
from topocli.world.load import load_world

MAPS = Path(__file__).resolve().parents[2] / "maps" / "separate"


@pytest.fixture(scope="module")
def fig6_17():
    world = load_world(MAPS / "fig6_17.yaml")
    static = solve(world, SeparateRequest(planner="sequential"))
    problem = build_problem(world, "either", None)
    paths = tuple(np.array(r.path) for r in static.robots)
    sim, tr, out, setup = simulate_plan(world, problem, paths, tuple(static.cable.h), "either", None,
                                        SimulateOptions())
    return world, static, sim, tr, out, setup


def test_fig6_17_ends_separated_after_a_replan(fig6_17):
    world, static, sim, tr, out, setup = fig6_17
    assert static.status == "optimal"
    assert sim.finished and sim.separated and sim.verification.passed, sim.verification
    assert len(sim.replans) >= 1 and any(r.h1 is not None for r in sim.replans)
    assert sim.enclosed_colour in ("red", "blue")
    # The objects really moved (the static plan's world is not the final one).
    moved = [np.hypot(*(np.array(sim.final.objects[ob.id]) - ob.center)) for ob in world.obstacles]
    assert max(moved) > 1.0
    assert sim.max_penetration < 0.02 and sim.max_complementarity_residual < 1e-6
    assert sim.lcp.steps_with_contacts > 0


def test_fig6_17_final_state_recomputed_from_the_trajectory(fig6_17):
    world, static, sim, tr, out, setup = fig6_17
    # Independent of verify_final: the last recorded frame, closed along the boundary.
    sides = tuple(1 if tr["robots"][-1, k, 0] < 20 else 2 for k in range(2))
    wind = winding_numbers(final_loop(world, tr["joints"][-1], sides), tr["objects"][-1])
    enclosed = sorted(i for i, w in zip(tr["object_ids"].tolist(), wind) if w)
    assert enclosed == sorted(sim.enclosed)
    kinds = {ob.id: ob.kind for ob in world.obstacles}
    assert {kinds[i] for i in enclosed} == {sim.enclosed_colour}
    assert len(enclosed) == sum(1 for k in kinds.values() if k == sim.enclosed_colour)
    assert np.allclose(tr["joints"][-1][0], sim.final.robots[0])
    assert tr["joints"].shape[1] == SimulateOptions().segments + 1


def test_bad_simulation_input_is_refused():
    world = load_world(MAPS / "grid30.yaml")  # B5 is a polygon
    problem = build_problem(world, "either", None)
    with pytest.raises(InputError, match="disks"):
        build_scene(world, problem, SimulateOptions())
    world = load_world(MAPS / "fig6_17.yaml")
    problem = build_problem(world, "either", None)
    with pytest.raises(InputError, match="cannot follow"):
        build_scene(world, problem, SimulateOptions(segments=3))
    with pytest.raises(InputError, match="contact threshold"):
        build_scene(world, problem, SimulateOptions(segments=40, delta=1.0))
    paths = (np.array([[16.0, 6.0], [0.5, 6.0]]), np.array([[24.0, 6.0], [39.5, 6.0]]))
    with pytest.raises(InputError, match="shorter than the planned final cable"):
        simulate_plan(world, problem, paths, (), "either", None, SimulateOptions(), needed_length=80.0)


def test_replan_from_the_initial_state_reproduces_the_static_optimum():
    # 6.5.27 with g_c = the initial cable word and g_sc = the plan's final word, costed by the class
    # search from the robots' starts, must find the static planner's optimal cost (the decoupled
    # planner searches every class), and never a cheaper one.
    from topocli.dynamics.model import resample_polyline
    from topocli.dynamics.simulator import SimState
    from topocli.separate.simulate import Replanner, goal_sides

    world = load_world(MAPS / "fig6_17.yaml")
    static = solve(world, SeparateRequest(planner="decoupled", workers="serial"))
    problem = build_problem(world, "either", None)
    paths = [np.asarray(r.path) for r in static.robots]
    rep = Replanner(world=world, enclose="either", resolution=None, sides=goal_sides(problem, *paths),
                    max_states=200_000, margin=0.01)
    state = SimState(time=0.0, joints=resample_polyline(np.asarray(world.cable), 40),
                     centres=np.array([ob.center for ob in world.obstacles], float),
                     cable_word=problem.cable_word, target_word=tuple(static.cable.h), trigger="test")
    plan = rep(state)
    assert plan is not None and plan.candidates >= 1
    assert plan.cost == pytest.approx(static.cost, abs=1e-6)
    from topocli.separate.conditions import final_cable_word

    assert final_cable_word(problem.cable_word, *plan.words) == tuple(static.cable.h)
    for p, start in zip(plan.paths, problem.starts):
        assert np.allclose(p[0], start)
