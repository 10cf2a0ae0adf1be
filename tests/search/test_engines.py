"""The compiled (numba) search and the reference Python search agree exactly."""

from pathlib import Path

import pytest

from topocli.search.engine import AugmentedSearch
from topocli.search.classes import build_graph
from topocli.world.load import load_world

ROOT = Path(__file__).resolve().parents[2]


def both(graph, s, g, **kw):
    out = []
    for engine in ("python", "compiled"):
        S = AugmentedSearch(graph, s, [g], engine=engine, **kw)
        name = S.table.word if kw.get("invariant", "homotopy") == "homotopy" else S.table.vector
        found = [(round(f.cost, 9), name(f.signature_id), tuple(f.vertices)) for f in S]
        st = S.stats
        out.append((found, (st.expanded, st.pushed, st.pruned, st.truncated, st.exhausted)))
    return out


@pytest.mark.parametrize("world,k,opts", [
    ("maps/fig2_3.yaml", 9, {}),
    ("maps/fig2_3.yaml", 9, {"invariant": "homology"}),
    ("maps/single_obstacle.yaml", 5, {"invariant": "homology", "no_repeat": True}),
    ("maps/two_blocks.yaml", 6, {"invariant": "homology"}),
    ("maps/single_obstacle.yaml", 7, {}),
    ("maps/corridor_disk_robot.yaml", 6, {"no_repeat": True}),
    ("maps/two_blocks.yaml", 5, {"max_states": 500}),
    ("maps/fig2_2.yaml", 4, {"bound": 12.5}),
    ("maps/real/movingai/random-32-32-20.map", 12, {}),
    ("maps/real/movingai/random-32-32-20.map", 12, {"invariant": "homology"}),
])
def test_engines_agree(world, k, opts):
    w = load_world(ROOT / world)
    radius = w.robots[0].radius if w.robots else 0.0
    graph = build_graph(w, None, None, radius)
    if w.robots:
        s, g = graph.vertex_at(w.robots[0].start), graph.vertex_at(w.robots[0].goal)
    else:  # the free cell farthest from the first free cell
        import numpy as np
        from topocli.search.distances import plain_distances

        s = int(np.nonzero(graph.free)[0][0])
        d = plain_distances(graph, [s])
        g = int(np.argmax(np.where(np.isfinite(d), d, -1)))
    py, nb = both(graph, s, g, k=k, **opts)
    assert py[0], "the search found nothing"
    assert py == nb


def test_engines_agree_on_target_and_exclusion():
    w = load_world(ROOT / "maps/fig2_3.yaml")
    graph = build_graph(w, None, None, 0.0)
    s, g = graph.vertex_at(w.robots[0].start), graph.vertex_at(w.robots[0].goal)
    ref = AugmentedSearch(graph, s, [g], k=4, engine="python")
    words = [ref.table.word(f.signature_id) for f in ref]
    for engine_kw in ({"target": words[2]}, {"exclude": words[:2]}):
        res = []
        for engine in ("python", "compiled"):
            S = AugmentedSearch(graph, s, [g], k=2, engine=engine, **engine_kw)
            res.append([(round(f.cost, 9), S.table.word(f.signature_id)) for f in S])
        assert res[0] == res[1]
    assert res[0][0][1] == words[2]


def test_compiled_grid_distances_equal_scipy_dijkstra():
    import numpy as np

    from topocli.search import fast
    from topocli.search.distances import plain_distances

    for name in ("maps/real/movingai/den312d.map", "maps/corridor_disk_robot.yaml"):
        w = load_world(ROOT / name)
        graph = build_graph(w, None, None, 0.0)
        src = [int(np.nonzero(graph.free)[0][7])]
        a = plain_distances(graph, src)
        b = fast.grid_distances(*graph.kernel_arrays()[:3], np.asarray(src, dtype=np.int64))
        assert np.isfinite(a).sum() > 100
        assert np.array_equal(np.isfinite(a), np.isfinite(b))
        assert np.allclose(a[np.isfinite(a)], b[np.isfinite(b)], rtol=1e-12, atol=1e-9)


def _fc(found):
    return [(round(f.cost, 9), f.signature, f.goal, f.group, tuple(f.vertices)) for f in found]


def _stats(st):
    return (st.expanded, st.pushed, st.pruned, st.truncated, st.exhausted, st.max_cost_reached, st.found)


def _fig23():
    w = load_world(ROOT / "maps/fig2_3.yaml")
    graph = build_graph(w, None, None, 0.0)
    return graph, graph.vertex_at(w.robots[0].start), graph.vertex_at(w.robots[0].goal)


@pytest.mark.parametrize("opts", [
    {"class_key": "goal", "k": 12},
    {"class_key": "goal", "k": None, "bound": 14.0},
    {"class_key": "group", "k": 10, "invariant": "homology", "group_modulo_ones": [True, False]},
    {"class_key": "group", "k": 10, "invariant": "homotopy"},
    {"start_letters": (1, 2), "k": 5},
    {"start_letters": (1, -1, 2), "k": 5, "no_repeat": True},
    {"k": 6, "count_cells": True, "heuristic": "euclid"},
])
def test_engines_agree_on_every_option(opts):
    graph, s, g = _fig23()
    goals = [g, g - 3, g - 3 * graph.nx]
    if opts.get("class_key") == "group":
        opts = {**opts, "goal_groups": [0, 1, 1]}
    res = []
    for engine in ("python", "compiled"):
        S = AugmentedSearch(graph, s, goals, engine=engine, **opts)
        res.append((_fc(S), _stats(S.stats), None if S.cell_counts is None else list(S.cell_counts)))
    assert res[0][0], "the search found nothing"
    assert res[0] == res[1]


def plain_max(search):
    found = list(search)
    search.found_list = found
    return found[-1].cost


def test_group_modulo_ones_merges_classes_that_differ_by_ones():
    w = load_world(ROOT / "maps/two_blocks.yaml")
    graph = build_graph(w, None, None, 0.0)
    s, g = graph.vertex_at(w.robots[0].start), graph.vertex_at(w.robots[0].goal)
    n = graph.rays.n
    plain = AugmentedSearch(graph, s, [g], invariant="homology", k=10, engine="python")
    mod = AugmentedSearch(graph, s, [g], invariant="homology", k=None, bound=plain_max(plain), class_key="group",
                          goal_groups=[0], group_modulo_ones=[True], engine="python")
    a, b = plain.found_list, list(mod)
    canon = {tuple(x - f.signature[0] for x in f.signature) for f in a}
    assert len(b) == len(canon) < len(a)
    assert {f.signature for f in b} == canon and all(f.signature[0] == 0 and len(f.signature) == n for f in b)


@pytest.mark.parametrize("engine", ["python", "compiled"])
def test_resumable_search_pauses_at_its_bound_and_continues(engine):
    graph, s, g = _fig23()
    full = _fc(AugmentedSearch(graph, s, [g], k=8, engine="python"))
    S = AugmentedSearch(graph, s, [g], k=8, engine=engine, resumable=True, bound=full[0][0] + 1e-6)
    got, pauses = [], 0
    for item in S:
        if item is None:
            pauses += 1
            assert S.frontier > S.bound.value
            assert all(c[0] >= S.bound.value - 1e-9 for c in full[len(got):])
            S.bound.value = S.frontier + 1.0
            continue
        got.append(item)
    assert pauses >= 2
    assert [c[:2] for c in _fc(got)] == [c[:2] for c in full]


@pytest.mark.parametrize("engine", ["python", "compiled"])
def test_live_bound_lowered_during_the_search_stops_it(engine):
    graph, s, g = _fig23()
    S = AugmentedSearch(graph, s, [g], k=None, engine=engine)
    it = iter(S)
    first = next(it)
    S.bound.value = first.cost + 0.5
    rest = list(it)
    assert all(f.cost <= first.cost + 0.5 for f in rest)
    assert S.stats.max_cost_reached and not S.stats.exhausted


@pytest.mark.parametrize("engine", ["python", "compiled"])
def test_a_start_signature_with_a_repeat_finds_nothing_under_no_repeat(engine):
    graph, s, g = _fig23()
    S = AugmentedSearch(graph, s, [g], k=3, start_letters=(1, 1), no_repeat=True, engine=engine)
    assert list(S) == [] and S.stats.exhausted and S.stats.expanded == 0


@pytest.mark.parametrize("name,connectivity", [("maps/real/movingai/den312d.map", 8),
                                               ("maps/real/movingai/maze-32-32-2.map", 4),
                                               ("maps/fig2_3.yaml", 8), ("maps/corridor_disk_robot.yaml", 8)])
def test_python_dijkstra_gives_scipy_s_floats_exactly(name, connectivity):
    # the heuristic decides the expansion order, so plan.json stays byte-identical only if the
    # Python Dijkstra of small grids and scipy's agree to the last bit
    import numpy as np
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import dijkstra

    from topocli.search.distances import python_distances

    graph = build_graph(load_world(ROOT / name), None, connectivity, 0.0)
    free = np.nonzero(graph.free)[0]
    src, dst, cost = graph.edges()
    m = csr_matrix((cost, (src, dst)), shape=(graph.n_cells, graph.n_cells))
    for sources in ([int(free[3])], [int(free[-1]), int(free[len(free) // 2])]):
        ours = python_distances(graph, sources)
        ref = dijkstra(m, directed=True, indices=np.asarray(sources), min_only=True)
        assert np.isfinite(ours).sum() > 50
        np.testing.assert_array_equal(ours, ref)


@pytest.mark.parametrize("invariant,bound", [("homology", 3 ** 2), ("homotopy", 1 + 2 * 2 + 2 * 4)])
def test_a_small_no_repeat_search_runs_in_python_and_stays_within_its_bound(invariant, bound, kernel_kind):
    # plan-trajectory's guide search (fig3_6: 2 rays, a 100 x 100 grid, no_repeat, no pruning):
    # engine="auto" runs it in Python with numba's JIT as the compiled kernel, compiled with the
    # AOT one; its expansions stay within cells x the no-repeat signatures (3^n vectors,
    # sum_m n!/(n-m)! 2^m words), and both engines agree exactly
    w = load_world(ROOT / "maps/trajectory/fig3_6.yaml")
    graph = build_graph(w, None, None, 0.15)
    s, g = graph.vertex_at(w.robots[0].start), graph.vertex_at(w.robots[0].goal)
    auto = AugmentedSearch(graph, s, [g], k=4, invariant=invariant, no_repeat=True)
    assert not auto.pruning() and auto.expansion_bound() == bound * graph.n_cells
    assert auto.small() and auto.uses_compiled() == (kernel_kind == "aot")
    found = [f.cost for f in auto]
    assert len(found) == 4 and auto.stats.expanded <= auto.expansion_bound()
    py, nb = both(graph, s, g, k=4, invariant=invariant, no_repeat=True)
    assert py == nb and [c for c, _, _ in py[0]] == [round(c, 9) for c in found]


def test_a_no_repeat_search_over_many_rays_or_a_loop_search_stays_compiled():
    w = load_world(ROOT / "maps/real/movingai/random-32-32-20.map")
    graph = build_graph(w, None, None, 0.0)
    s = AugmentedSearch(graph, 0, [1], k=3, no_repeat=True)
    assert graph.rays.n > 10 and not s.small()
    assert not AugmentedSearch(graph, 0, [1], k=3, target=(1,)).small()  # loops allowed: no bound
    assert AugmentedSearch(graph, 0, [1], k=3, no_repeat=True, engine="python").uses_compiled() is False
