"""Whole exploration runs on small worlds: both strategies, verification, safety, the end."""

from __future__ import annotations

import copy

import numpy as np
import pytest
import shapely

from topocli.explore.known import load_explore_world
from topocli.explore.model import ExploreRequest
from topocli.explore.occupancy import MapModel
from topocli.explore.sensor import Laser
from topocli.explore.solve import solve
from topocli.explore.verify import verify_run

ROOMS = """
name: rooms
workspace: {xmin: 0, ymin: 0, xmax: 8, ymax: 6}
grid: {resolution: 0.1}
obstacles:
  - {type: polygon, points: [[2.5, 1.5], [3.5, 1.5], [3.5, 4.5], [2.5, 4.5]]}
  - {type: polygon, points: [[5.0, 0.0], [5.3, 0.0], [5.3, 3.2], [5.0, 3.2]]}
robots:
  - {id: a, start: [1.0, 3.0], radius: 0.2}
  - {id: b, start: [1.0, 3.5], radius: 0.2}
explore:
  known: [[0.2, 2.2], [1.8, 2.2], [1.8, 4.2], [0.2, 4.2]]
"""

SMALL = dict(range=3.0, beams=180, max_iterations=800)


@pytest.fixture(scope="module")
def rooms(tmp_path_factory):
    path = tmp_path_factory.mktemp("w") / "rooms.yaml"
    path.write_text(ROOMS)
    world, known = load_explore_world(path)
    run = solve(world, ExploreRequest(strategy="both", **SMALL), known)
    return world, known, run


def test_both_strategies_complete_and_verify(rooms):
    world, _, run = rooms
    res = run.result
    assert res.status == "complete", [s.notes for s in res.strategies.values()]
    assert res.verification.passed
    for name, s in res.strategies.items():
        assert s.status == "complete" and s.verification.passed
        assert s.coverage[-1][1] >= 0.99
        assert len(s.robots) == 2 and all(len(r.path) == s.iterations + 1 for r in s.robots)
        assert {c.name for c in s.verification.checks} >= {"map_replayed", "coverage_matches",
                                                           "poses_in_free_space", "speed_respected"}
    assert res.strategies["topological"].groups, "the team should split at the block"


def test_no_pose_enters_a_true_obstacle(rooms):
    """Independent of the verifier: shapely distances to the world's own polygons."""
    world, _, run = rooms
    polys = shapely.union_all([shapely.Polygon(ob.points) for ob in world.obstacles])
    for s in run.result.strategies.values():
        for r in s.robots:
            pts = np.asarray(r.path)
            mids = (pts[1:] + pts[:-1]) / 2
            d = shapely.distance(shapely.points(np.concatenate([pts, mids])), polys)
            assert d.min() >= r.radius - 1e-9
            assert pts[:, 0].min() >= r.radius - 1e-9 and pts[:, 0].max() <= 8 - r.radius + 1e-9


def test_verification_catches_a_tampered_record(rooms):
    world, _, run = rooms
    rec = run.records["frontier"]
    res = run.result.strategies["frontier"]
    dists = [t.distance for t in res.robots]
    args = (run.truth, run.known, Laser(range=3.0, beams=180), MapModel(), 0.2, 0.1, 0.99, world.workspace,
            dists)
    bad = copy.copy(rec)
    bad.poses = rec.poses.copy()
    bad.poses[len(bad.poses) // 2, 0, :2] = (3.0, 3.0)       # inside the block
    failed = {c.name for c in verify_run(bad, *args) if not c.passed}
    assert {"poses_in_free_space", "map_replayed"} <= failed
    bad = copy.copy(rec)
    bad.state = rec.state.copy()
    bad.state[bad.state == 0] = 1                               # claim everything known
    assert "map_replayed" in {c.name for c in verify_run(bad, *args) if not c.passed}


SLIT = """
name: slit
workspace: {xmin: 0, ymin: 0, xmax: 6, ymax: 4}
grid: {resolution: 0.1}
obstacles:
  - {type: polygon, points: [[3.0, 0.0], [3.1, 0.0], [3.1, 1.8], [3.0, 1.8]]}
  - {type: polygon, points: [[3.0, 2.15], [3.1, 2.15], [3.1, 4.0], [3.0, 4.0]]}
robots:
  - {id: a, start: [1.0, 2.0], radius: 0.2}
"""


def test_unreachable_room_seen_through_a_slit_ends_the_run(tmp_path):
    """The laser sees through a 0.35 m slit a 0.4 m robot cannot pass: the room behind is not
    reachable, the approach to it is dropped, and the run ends instead of chasing it."""
    path = tmp_path / "slit.yaml"
    path.write_text(SLIT)
    world, known = load_explore_world(path)
    run = solve(world, ExploreRequest(strategy="both", known_radius=1.0, range=3.0, beams=180,
                                      max_iterations=1500), known)
    for s in run.result.strategies.values():
        assert s.status == "complete", s.notes
        assert s.iterations < 1500
        assert s.verification.passed
    # The room behind the wall was seen into but not counted as reachable.
    state = run.records["frontier"].state
    behind = state[:, 32:]
    assert (behind == 1).any() and (behind == 0).any()


def test_stalled_when_no_goal_is_left_below_the_coverage(tmp_path):
    """A 0.3 m laser, about the robot's clearance from unknown cells (radius + 0.75 cell): a
    robot never knows enough around a cell ahead to move there, so the robots run out of goals
    they can reach long before the coverage, and the run ends stalled (not truncated), saying
    why and what is left. (A laser that misses 97 % of its returns stalled here before the
    Willow fix; now the robots look at the crumbs that closed their way and finish.)"""
    path = tmp_path / "rooms.yaml"
    path.write_text(ROOMS)
    world, known = load_explore_world(path)
    run = solve(world, ExploreRequest(strategy="frontier", **dict(SMALL, range=0.3)), known)
    res = run.result
    assert res.status == "stalled", res.notes
    assert res.iterations < SMALL["max_iterations"]
    assert res.remaining.cells > 0
    left = res.remaining
    assert left.cells == left.dropped + left.at_frontier + left.unseen
    assert "reach" in res.notes[0]
    assert res.coverage[-1][1] < 0.99
    assert res.verification.passed
