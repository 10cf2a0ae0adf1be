"""Figure 4.1(b) and (c): classes found by FindPaths against the number of frontiers."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from topocli.explore.findpaths import find_paths, planning_graph, start_letters
from topocli.explore.frontier import frontiers
from topocli.explore.model import ExploreRequest
from topocli.explore.known import load_explore_world
from topocli.explore.obstacles import ObstacleTracker
from topocli.explore.occupancy import FREE, OBSTACLE, UNKNOWN
from topocli.explore.solve import known_mask, make_team
from topocli.explore.space import build_view, planning_radius
from topocli.world.grid import occupancy_grid

MAPS = Path(__file__).resolve().parents[2] / "maps" / "explore"


def initial_view(name: str):
    world, known = load_explore_world(MAPS / name)
    res = world.default_resolution()
    occ = occupancy_grid(world, res, 0.0)
    team = make_team(world, ExploreRequest(), occ.blocked, occ.origin, res)
    mask = known_mask(occ.blocked.shape, occ.origin, res, known, None, team.starts[0])
    state = np.where(mask, np.where(occ.blocked, OBSTACLE, FREE), UNKNOWN).astype(np.int8)
    radius = planning_radius(team.radius, res) / res
    view = build_view(state, np.zeros(state.shape, bool), radius, occ.origin, res)
    return world, team, view


def classes_and_frontiers(name: str) -> tuple[list, int]:
    world, team, view = initial_view(name)
    tracker = ObstacleTracker(origin=view.origin, resolution=view.resolution, min_cells=4)
    cg = planning_graph(view, tracker, world.workspace, world.ray_direction)
    start, letters = start_letters(cg, [tuple(team.starts[0])], tuple(team.starts[0]))
    found, _ = find_paths(cg, start, letters, k=8)
    _, n_frontiers, _ = frontiers(view, 0.0)
    return found, n_frontiers


@pytest.mark.parametrize("name, n_classes, n_frontiers", [("fig4_1b.yaml", 2, 1), ("fig4_1c.yaml", 3, 2)])
def test_classes_outnumber_frontiers(name, n_classes, n_frontiers):
    found, fr = classes_and_frontiers(name)
    keys = {(f.group, f.signature) for f in found}
    assert fr == n_frontiers
    assert len(keys) == n_classes
    # Each class ends at a goal cell of its own component, cheapest first.
    assert [f.cost for f in found] == sorted(f.cost for f in found)


def test_fig41b_classes_pass_either_side_of_O():
    found, _ = classes_and_frontiers("fig4_1b.yaml")
    # Above O the path crosses O's upward ray once; below it crosses nothing.
    assert sorted(abs(f.signature[0]) for f in found) == [0, 1]
    mid_y = []
    for f in found:
        world, team, view = initial_view("fig4_1b.yaml")
        xy = view.xy(np.asarray(f.vertices))
        at_o = xy[(xy[:, 0] > 5.5) & (xy[:, 0] < 6.5)]
        mid_y.append(float(at_o[:, 1].mean()))
    assert min(mid_y) < 2.5 and max(mid_y) > 5.5
