"""The thesis's 4.4.1 scene end to end (slow: minutes on a loaded 2-core machine)."""

from __future__ import annotations

from pathlib import Path

import pytest

from topocli.explore.known import load_explore_world
from topocli.explore.model import ExploreRequest
from topocli.explore.solve import solve

MAPS = Path(__file__).resolve().parents[2] / "maps" / "explore"


@pytest.mark.slow
@pytest.mark.timeout(1800)
def test_partially_known_scene_both_strategies():
    world, known = load_explore_world(MAPS / "partially_known.yaml")
    run = solve(world, ExploreRequest(strategy="both"), known)
    res = run.result
    assert res.status == "complete" and res.verification.passed
    topo = res.strategies["topological"]
    # Fig. 4.4(c): the team of four finds two classes early (iteration 5) and splits in two.
    first = topo.groups[0]
    assert first["event"] == "split" and [len(g["robots"]) for g in first["into"]] == [2, 2]
    for s in res.strategies.values():
        assert s.coverage[-1][1] >= 0.99 and s.iterations < 5000
