"""The CLI's guess of the engine (to import numba in the background) matches the engine's choice."""

from pathlib import Path

import pytest

from topocli.search.classes import (ClassesRequest, build_graph, compiled_search_likely,
                                    robot_endpoints)
from topocli.search.engine import AugmentedSearch
from topocli.world.load import load_world

ROOT = Path(__file__).resolve().parents[2]
CASES = [
    ("maps/corridor_disk_robot.yaml", dict(k=6, no_repeat=True)),
    ("maps/corridor_disk_robot.yaml", dict(k=6)),
    ("maps/corridor_disk_robot.yaml", dict(k=6, prune=False)),
    ("maps/fig2_3.yaml", dict(k=3, no_repeat=True, invariant="homotopy")),
    ("maps/fig2_3.yaml", dict(k=3, target="H=[1,0,0]")),
    ("maps/bench/random400_20.yaml", dict(k=20)),
    ("maps/bench/random400_20.yaml", dict(k=1)),
    ("maps/bench/random400_20.yaml", dict(k=2, no_repeat=True)),
]


@pytest.mark.parametrize("path,options", CASES)
def test_guess_equals_the_engines_choice(path, options, kernel_kind):
    world = load_world(ROOT / path)
    req = ClassesRequest(**options)
    start, goal, radius = robot_endpoints(world, req)
    graph = build_graph(world, req.resolution, req.connectivity, radius)
    search = AugmentedSearch(graph, graph.vertex_at(start), [graph.vertex_at(goal)], k=req.k,
                             invariant=req.invariant, no_repeat=req.no_repeat, prune=req.prune,
                             target=() if req.target else None)
    assert compiled_search_likely(world, req) == search.uses_compiled()
