"""The independent verification accepts a good plan and catches wrong ones."""

from __future__ import annotations

import numpy as np
import pytest

from topocli.separate.models import SeparateRequest
from topocli.separate.problem import LEFT, RIGHT, build_problem
from topocli.separate.solve import solve as separate
from topocli.separate.verify import check_loop


@pytest.fixture(scope="module")
def setup(small_world):
    world = small_world
    problem = build_problem(world)
    result = separate(world, SeparateRequest(planner="decoupled", workers="serial"))
    return world, problem, result


def _check(world, problem, p1, p2, result, **kw):
    s1 = LEFT if p1[-1][0] < 8 else RIGHT
    s2 = LEFT if p2[-1][0] < 8 else RIGHT
    arc = problem.arc_points(tuple(p1[-1]), tuple(p2[-1]), s1, s2)
    args = dict(reported_enclosed=result.enclosed, reported_H_closed=result.cable.H_closed,
                reported_h=result.cable.h, radius=0.0, goal_x=(problem.edge_x[LEFT], problem.edge_x[RIGHT]))
    args.update(kw)
    return check_loop(world, problem.rays, np.asarray(problem.cable), p1, p2, arc, "either", **args)


def test_good_plan_passes(setup) -> None:
    world, problem, result = setup
    p1, p2 = (np.asarray(r.path) for r in result.robots)
    v = _check(world, problem, p1, p2, result, tightened=np.asarray(result.cable.polyline))
    assert v.passed, v.problems
    assert [-w for w in v.winding] == result.cable.H_closed


def test_non_separating_paths_are_caught(setup) -> None:
    world, problem, result = setup
    # Both robots straight out sideways along y = 8.2: with the bottom arc the cable then
    # encloses the two lower objects, one red and one blue.
    p1 = np.array([problem.starts[0], (0.5, 8.2)])
    p2 = np.array([problem.starts[1], (15.5, 8.2)])
    v = _check(world, problem, p1, p2, result)
    assert not v.passed and not v.separates
    ids = [ob.id for ob in world.obstacles]
    assert {i for i, w in zip(ids, v.winding) if w} == {"R1", "B4"}
    assert not v.enclosed_matches and not v.h_matches


def test_swapped_path_and_wrong_claims_are_caught(setup) -> None:
    world, problem, result = setup
    p1, p2 = (np.asarray(r.path) for r in result.robots)
    wrong_h = list(result.cable.h) + [1]
    v = _check(world, problem, p1, p2, result, reported_h=wrong_h, reported_enclosed=["R1"])
    assert not v.passed and not v.h_matches and not v.enclosed_matches and v.separates


def test_colliding_path_and_wrong_tight_cable_are_caught(setup) -> None:
    world, problem, result = setup
    p1, p2 = (np.asarray(r.path) for r in result.robots)
    through = np.vstack([p1[:1], [[4.3, 5.2 + 2.0]], [[4.3, 3.0]], p1[1:]])  # crosses disk R1
    v = _check(world, problem, through, p2, result, tightened=np.array([p1[-1], p2[-1]]))
    assert not v.passed and not v.paths_collision_free and not v.tightened_h_matches
