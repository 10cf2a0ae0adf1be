"""The three planners agree on the optimal cost; the decoupled modes agree; bounds are admissible."""

from __future__ import annotations

import math

import pytest

from topocli.separate.decoupled import plan_decoupled
from topocli.separate.heuristic import word_bound
from topocli.separate.models import SeparateRequest
from topocli.separate.problem import build_problem
from topocli.separate.sequential import class_search, plan_sequential, problem_geometry
from topocli.separate.solve import solve as separate


@pytest.fixture(scope="module")
def world(small_world):
    return small_world


@pytest.fixture(scope="module")
def results(world):
    out = {}
    for planner in ("joint", "decoupled", "sequential"):
        out[planner] = separate(world, SeparateRequest(planner=planner, workers="serial"))
    return out


def test_three_planners_agree_on_the_optimal_cost(results) -> None:
    costs = {k: r.cost for k, r in results.items()}
    assert all(r.status == "optimal" for r in results.values()), costs
    assert math.isclose(costs["joint"], costs["decoupled"], abs_tol=1e-6), costs
    assert math.isclose(costs["sequential"], costs["decoupled"], abs_tol=1e-6), costs


def test_every_plan_is_verified(results) -> None:
    for r in results.values():
        v = r.verification
        assert v.passed, v.problems
        assert v.separates and v.h_matches and v.H_matches and v.tightened_h_matches
        assert r.enclosed_colour in ("red", "blue")
        kinds = {p.object: p.kind for p in r.reference_points}
        assert {kinds[o] for o in r.enclosed} == {r.enclosed_colour}
        assert {p.goal_edge for p in r.robots} == {"left", "right"}
        assert r.cable.length <= r.cable.loose_length + 1e-9


def test_decoupled_modes_and_orders(world) -> None:
    p = build_problem(world)
    keys = {}
    for order in ("sum", "max"):
        for mode in ("serial", "threads", "processes"):
            out = plan_decoupled(p, order, workers=mode)
            keys[(order, mode)] = out.best.key
        assert len({keys[(order, m)] for m in ("serial", "threads", "processes")}) == 1
        seq = plan_sequential(p, order)
        assert seq.key == keys[(order, "serial")]
    # The max order never gives a larger maximum than the sum order's pair.
    s_sum, s_max = keys[("sum", "serial")], keys[("max", "serial")]
    assert s_sum[1] >= s_max[0] - 1e-9


def test_enclose_option_is_respected(world) -> None:
    for colour in ("red", "blue"):
        r = separate(world, SeparateRequest(planner="decoupled", enclose=colour, workers="serial"))
        assert r.status == "optimal" and r.enclosed_colour == colour and r.verification.passed


def test_class_bound_is_admissible(world) -> None:
    p = build_problem(world)
    geo = problem_geometry(p)
    out = plan_decoupled(p, "sum", workers="serial")
    checked = 0
    for k in range(2):
        for side in (1, 2):
            for word in [(), (1,), (-1,), (2, -3), (-4, 1), (3, 2, -1)]:
                bm, _, _ = class_search(p, geo, k, word, side, 200_000)
                if bm is None:
                    continue
                real = bm.cost + p.stub_cost[k]
                assert word_bound(geo, p.starts[k], word, side) <= real + 1e-9
                checked += 1
    assert checked >= 10
    assert out.best is not None


def test_joint_without_reduction_matches_on_a_coarse_grid(world) -> None:
    from topocli.separate.joint import plan_joint

    p = build_problem(world, resolution=2.0)
    a = plan_joint(p, reduce_order=True)
    b = plan_joint(p, reduce_order=False, max_states=2_000_000)
    t = plan_joint(p, heuristic="thesis")
    assert a.cost is not None and math.isclose(a.cost, b.cost) and math.isclose(a.cost, t.cost)


@pytest.mark.slow
def test_thesis_30x30_joint_and_decoupled_agree() -> None:
    from pathlib import Path

    from topocli.world.load import load_world

    w = load_world(Path(__file__).resolve().parents[2] / "maps" / "separate" / "grid30.yaml")
    joint = separate(w, SeparateRequest(planner="joint"))
    dec = separate(w, SeparateRequest(planner="decoupled"))
    assert joint.status == dec.status == "optimal"
    assert math.isclose(joint.cost, dec.cost, abs_tol=1e-6)
    assert joint.verification.passed and dec.verification.passed


def _bench_module():
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[2] / "benchmarks" / "separate.py"
    spec = importlib.util.spec_from_file_location("bench_separate", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)  # type: ignore[union-attr]
    return mod


@pytest.mark.slow
@pytest.mark.parametrize("seed", [102, 104, 105, 106, 109, 112, 118, 120])
def test_planners_agree_on_random_worlds(seed: int) -> None:
    import yaml

    from topocli.world.model import World

    text = _bench_module().make_world(f"r{seed}", 16.0, 2, 2, seed, (0.06, 0.1), "random")
    w = World.model_validate(yaml.safe_load(text))
    d = separate(w, SeparateRequest(planner="decoupled", workers="serial"))
    j = separate(w, SeparateRequest(planner="joint"))
    s = separate(w, SeparateRequest(planner="sequential"))
    assert d.verification.passed and j.verification.passed and s.verification.passed
    assert math.isclose(d.cost, j.cost, abs_tol=1e-6)
    assert s.cost >= d.cost - 1e-6  # the sequential candidates are a subset (no ray twice)
    dm = separate(w, SeparateRequest(planner="decoupled", cost_order="max", workers="serial"))
    sm = separate(w, SeparateRequest(planner="sequential", cost_order="max"))
    assert sm.cost >= dm.cost - 1e-6 and dm.verification.passed and sm.verification.passed


@pytest.mark.parametrize("seed", [4, 5, 11])
def test_sequential_is_bounded_on_small_worlds_with_many_objects(seed: int) -> None:
    """30 m x 30 m, 11 disks, 1 m grid: the rays are close together compared with the paths'
    costs, so almost every word has a bound below the optimum; the enumeration budget ends the
    run `truncated` with a note instead of growing without end."""
    import time

    import yaml

    from topocli.world.model import World

    text = _bench_module().make_world(f"r{seed}", 30.0, 5, 6, seed, (0.03, 0.07), "random")
    w = World.model_validate(yaml.safe_load(text))
    t = time.perf_counter()
    s = separate(w, SeparateRequest(planner="sequential", max_words=3000))
    assert time.perf_counter() - t < 60
    assert s.status in ("optimal", "feasible", "truncated", "infeasible")
    if s.status in ("feasible", "truncated"):
        assert any("--max-words" in n for n in s.notes)
    if s.status == "truncated":
        assert s.cost is None and not s.verification.passed
