"""The compiled kernel's growing state table and heap, and the numpy-rounds Dijkstra of the
Python engine's heuristic: both change nothing in what a search finds."""

from pathlib import Path

import pytest

from topocli.search.classes import build_graph
from topocli.search.engine import AugmentedSearch
from topocli.world.load import load_world

ROOT = Path(__file__).resolve().parents[2]


def run(graph, s, g, engine, **kw):
    """Costs, vectors and cells of the classes ``engine`` finds, and its counters."""
    S = AugmentedSearch(graph, s, [g], engine=engine, **kw)
    found = [(f.cost, S.table.vector(f.signature_id), f.vertices) for f in S]
    return found, (S.stats.expanded, S.stats.pushed, S.stats.pruned, S.stats.truncated, S.stats.exhausted)


def test_engines_agree_past_the_kernel_s_first_table_and_heap_sizes():
    """The compiled engine's state table and heap start small and grow (rehash, copy): a search
    of many more states than their first sizes finds what the Python reference finds, with the
    same counters, so neither growth loses or reorders a state."""
    from topocli.search import fast

    w = load_world(ROOT / "maps/bench/random400_20.yaml")
    graph = build_graph(w, 4.0, None, 0.0)
    s, g = graph.vertex_at(w.robots[0].start), graph.vertex_at(w.robots[0].goal)
    py = run(graph, s, g, "python", k=6, invariant="homology", heuristic="none")
    nb = run(graph, s, g, "compiled", k=6, invariant="homology", heuristic="none")
    assert nb[1][1] > 8 * fast._TABLE0, "the search is too small to grow the tables"
    assert len(py[0]) == 6 and py == nb


@pytest.mark.parametrize("name", ["maps/bench/random400_20.yaml", "maps/real/ros/turtlebot3_world.yaml",
                                  "maps/real/movingai/den312d.map"])
def test_numpy_rounds_and_their_continuation_give_scipy_s_floats_exactly(name):
    # plain_distances runs wave_distances on large grids, continued by the Python Dijkstra when
    # it runs out of rounds: both must give scipy's floats to the last bit (see the test above)
    import numpy as np
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import dijkstra

    from topocli.search.distances import python_distances, wave_distances

    graph = build_graph(load_world(ROOT / name), None, 8, 0.0)
    free = np.nonzero(graph.free)[0]
    src, dst, cost = graph.edges()
    m = csr_matrix((cost, (src, dst)), shape=(graph.n_cells, graph.n_cells))
    for sources in ([int(free[-1])], [int(free[0]), int(free[len(free) // 2])]):
        ref = dijkstra(m, directed=True, indices=np.asarray(sources), min_only=True)
        full, done = wave_distances(graph, sources, 10**6)
        assert done and np.isfinite(full).sum() > 1000
        np.testing.assert_array_equal(full, ref)
        partial, done = wave_distances(graph, sources, 20)
        assert not done
        np.testing.assert_array_equal(python_distances(graph, sources, partial), ref)


@pytest.mark.parametrize("invariant", ["homotopy", "homology"])
def test_engines_agree_past_the_kernel_s_first_signature_and_class_table_sizes(invariant):
    """The compiled engine's signature table (256 first), its maps (trie children, vector ids:
    512 slots; classes seen: 64) are grown before an expansion could fill them: a search with
    hundreds of signatures and 150 classes finds what the Python reference finds."""
    w = load_world(ROOT / "maps/real/movingai/random-32-32-20.map")
    graph = build_graph(w, None, None, 0.0)
    s, g = graph.vertex_at((25.5, 4.5)), graph.vertex_at((0.5, 31.5))
    S = AugmentedSearch(graph, s, [g], engine="python", k=150, invariant=invariant)
    py = [(f.cost, f.signature, f.vertices) for f in S]
    nb = AugmentedSearch(graph, s, [g], engine="compiled", k=150, invariant=invariant)
    assert len(S.table) > 2 * 256 and len(py) == 150, "the search is too small to grow the tables"
    assert [(f.cost, f.signature, f.vertices) for f in nb] == py
    assert (nb.stats.expanded, nb.stats.pushed, nb.stats.pruned) == (S.stats.expanded, S.stats.pushed,
                                                                      S.stats.pruned)
