"""The compiled (numba) search and the reference Python search agree exactly."""

from pathlib import Path

import pytest

from topocli.search.engine import AugmentedSearch
from topocli.search.classes import build_graph
from topocli.world.load import load_world

ROOT = Path(__file__).resolve().parent.parent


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
