"""The Willow stall in small: an unknown crumb that closes a door, and the report of what stays
unknown (README, explore, the stall study)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from topocli.explore.known import load_explore_world
from topocli.explore.model import ExploreRequest
from topocli.explore.occupancy import FREE, OBSTACLE, UNKNOWN
from topocli.explore.solve import remaining_causes, solve
from topocli.explore.space import build_view, planning_radius

DOOR = Path(__file__).resolve().parents[2] / "maps/explore/crumb_door.yaml"


@pytest.fixture(scope="module")
def door_run():
    world, known = load_explore_world(DOOR)
    return solve(world, ExploreRequest(strategy="both", range=3.0, beams=180, max_iterations=400), known)


def test_a_crumb_in_the_door_is_looked_at_not_a_stall(door_run):
    """Before the fix both strategies ended `stalled` at iteration 0 ("the robots can reach no
    goal cell"): the crumb was no goal (a larger unknown area had goals) and closed the door to
    those goals."""
    for name, s in door_run.result.strategies.items():
        assert s.status == "complete", (name, s.notes)
        assert s.verification.passed
        assert s.iterations > 10, name                    # they drove to the door and beyond
        xs = np.asarray(s.robots[0].path + s.robots[1].path)[:, 0]
        assert xs.max() > 4.5, f"{name}: no robot went through the door"


def test_goals_are_the_cells_the_robots_can_reach():
    """crumb_door's first picture, drawn by hand: walls in columns 40-41 but for the door
    (rows 20-29), the crumb in its middle, the unknown area in the room."""
    res = 0.1
    state = np.full((50, 80), FREE, np.int8)
    state[:, 40:42] = OBSTACLE
    state[20:30, 40:42] = FREE
    state[24:26, 40:42] = UNKNOWN
    state[40:48, 65:75] = UNKNOWN
    radius = planning_radius(0.2, res) / res
    robots = [(23, 10), (28, 10)]
    blind = build_view(state, np.zeros(state.shape, bool), radius, (0.0, 0.0), res, 9)
    view = build_view(state, np.zeros(state.shape, bool), radius, (0.0, 0.0), res, 9, robots)
    # Without the robots' cells (the old picture) every goal is in the room beyond the closed door.
    cols = np.nonzero(blind.goals)[1]
    assert len(cols) and cols.min() > 42
    # With them: the goals are on the robots' side, beside the crumb, which is a target now.
    cols = np.nonzero(view.goals)[1]
    assert len(cols) and cols.max() < 40
    assert view.target[24:26, 40:42].all()


def test_remaining_cells_by_cause():
    state = np.full((10, 12), FREE, np.int8)
    state[1:3, 1:3] = UNKNOWN            # beside known free cells: at a frontier
    state[5:9, 5:9] = OBSTACLE
    state[6:8, 6:8] = UNKNOWN            # inside an obstacle ring: never seen up to
    state[1:3, 8:10] = UNKNOWN           # dropped after a failed approach
    target = np.ones(state.shape, bool)
    dropped = np.zeros(state.shape, bool)
    dropped[1:3, 8:10] = True
    r = remaining_causes(state, target, dropped)
    assert (r.cells, r.dropped, r.at_frontier, r.unseen) == (12, 4, 4, 4)
    target[1, 1] = False                 # cells outside the reachable set do not count
    assert remaining_causes(state, target, dropped).at_frontier == 3


def test_planning_moves_cut_corners_on_both_strategies_graphs():
    """Willow's chair room was reachable only through diagonals between planning cells whose
    side cells are not planning cells: both strategies' graphs take them (same masks), and
    the core's default graph still does not."""
    from topocli.explore.routes import MoveGrid
    from topocli.search.graph import build_grid_graph
    from topocli.world.grid import Occupancy
    from topocli.world.model import World, Workspace

    free = np.zeros((4, 4), bool)
    free[1, 1] = free[2, 2] = True               # diagonal neighbours, both side cells blocked
    occ = Occupancy(blocked=~free, origin=(0.0, 0.0), resolution=0.1)
    world = World(name="w", workspace=Workspace(xmin=0, ymin=0, xmax=0.4, ymax=0.4))
    cut = build_grid_graph(world, occ, 8, cut_corners=True)
    assert np.asarray(cut.mask)[1 * 4 + 1] == 1 << 4          # (1, 1) -> (2, 2) only
    assert np.array_equal(MoveGrid.of(occ).mask, np.asarray(cut.mask))
    assert np.asarray(build_grid_graph(world, occ, 8).mask)[1 * 4 + 1] == 0
