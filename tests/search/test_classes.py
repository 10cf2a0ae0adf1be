"""The K cheapest classes: against plain shortest paths on real maps, a brute force on small
grids, and the search's own invariants."""

import itertools
from pathlib import Path

import networkx as nx
import numpy as np
import pytest

from topocli.search.engine import AugmentedSearch as ClassSearch
from topocli.search.classes import ClassesRequest, build_graph, find_classes
from topocli.topology.signature import polyline_signature
from topocli.world.load import load_world
from topocli.world.model import World

ROOT = Path(__file__).resolve().parents[2]
REAL = ROOT / "maps" / "real"


def nx_graph(graph):
    src, dst, cost = graph.edges()
    G = nx.DiGraph()
    G.add_weighted_edges_from(zip(src.tolist(), dst.tolist(), cost.tolist()))
    return G


def far_apart_free_points(graph, seed):
    rng = np.random.default_rng(seed)
    free = np.nonzero(graph.free)[0]
    G = nx_graph(graph)
    comp = max(nx.weakly_connected_components(G), key=len)
    pool = np.array(sorted(comp))
    a, b = rng.choice(pool, 2, replace=False)
    return int(a), int(b), G


@pytest.mark.parametrize("name", ["movingai/random-32-32-20.map", "movingai/room-64-64-8.map",
                                  "movingai/den312d.map", "movingai/arena.map",
                                  "ros/turtlebot3_world.yaml", "ros/lse_arena.yaml"])
def test_cheapest_class_costs_the_plain_shortest_path(name):
    world = load_world(REAL / name)
    graph = build_graph(world, None, 8, 0.0)
    for seed in range(3):
        a, b, G = far_apart_free_points(graph, seed)
        expected = nx.dijkstra_path_length(G, a, b)
        first = next(iter(ClassSearch(graph, a, [b], k=1)))
        assert first.cost == pytest.approx(expected, rel=1e-12, abs=1e-9)
        for hom in ("homology",):
            f2 = next(iter(ClassSearch(graph, a, [b], k=1, invariant=hom)))
            assert f2.cost == pytest.approx(expected, rel=1e-12, abs=1e-9)


def test_movingai_octile_semantics_no_corner_cutting(tmp_path):
    path = tmp_path / "corner.map"
    path.write_text("type octile\nheight 3\nwidth 3\nmap\n.@.\n...\n...\n")
    world = load_world(path)
    graph = build_graph(world, None, 8, 0.0)
    # From (0, top) to (2, top): blocked middle-top cell; diagonal past its corner is forbidden.
    a = graph.vertex_at((0.5, 2.5))
    b = graph.vertex_at((2.5, 2.5))
    first = next(iter(ClassSearch(graph, a, [b], k=1, invariant="homology")))
    assert first.cost == pytest.approx(4.0)  # down, right, right, up: 4 straight moves


def small_world(obstacles, size=6, res=1.0, conn=4):
    return World.model_validate({"workspace": {"xmin": 0, "ymin": 0, "xmax": size, "ymax": size},
                                 "grid": {"resolution": res, "connectivity": conn}, "obstacles": obstacles})


@pytest.mark.parametrize("conn", [4, 8])
def test_brute_force_simple_paths_on_a_small_grid(conn):
    world = small_world([{"type": "polygon", "points": [[2, 2], [3, 2], [3, 3], [2, 3]]},
                         {"type": "disk", "center": [4.5, 3.5], "radius": 0.4}], size=6, conn=conn)
    graph = build_graph(world, None, conn, 0.0)
    G = nx_graph(graph).to_undirected()
    start, goal = graph.vertex_at((0.5, 2.5)), graph.vertex_at((5.5, 2.5))
    best: dict[tuple, float] = {}
    for p in nx.all_simple_paths(G, start, goal, cutoff=11 if conn == 4 else 8):
        pts = graph.coords(np.array(p))
        h = tuple(polyline_signature(pts, graph.rays).h)
        cost = sum(G[u][v]["weight"] for u, v in itertools.pairwise(p))
        best[h] = min(best.get(h, np.inf), cost)
    found = list(ClassSearch(graph, start, [goal], k=8))
    words = [graph_word(f, graph) for f in found]
    costs = [f.cost for f in found]
    assert costs == sorted(costs)
    assert len(set(words)) == len(words)
    brute_sorted = sorted(best.items(), key=lambda kv: kv[1])
    # Every class the search returns costs no more than the best simple path of that class, and
    # exactly that when its optimal path is simple; the cheapest classes agree one by one.
    for f, w in zip(found, words):
        if w in best:
            assert f.cost <= best[w] + 1e-9
            if len(set(f.vertices)) == len(f.vertices):
                assert f.cost == pytest.approx(best[w])
    top = [c for _, c in brute_sorted[:3]]
    assert costs[:3] == pytest.approx(top)
    # And the words really are the words of the returned geometry.
    for f, w in zip(found, words):
        assert tuple(polyline_signature(graph.coords(np.array(f.vertices)), graph.rays).h) == w


def graph_word(f, graph):
    return tuple(polyline_signature(graph.coords(np.array(f.vertices)), graph.rays).h)


def test_pruning_keeps_the_same_classes_and_costs():
    world = load_world(ROOT / "maps" / "fig2_3.yaml")
    for k in (4, 9):
        a = find_classes(world, ClassesRequest(k=k, prune=False, heuristic="euclid"))
        b = find_classes(world, ClassesRequest(k=k))
        assert [c.cost for c in a.classes] == pytest.approx([c.cost for c in b.classes])
        assert b.stats.expanded <= a.stats.expanded


def test_prune_bounds_visits_per_vertex_on_a_loopy_world():
    world = load_world(ROOT / "maps" / "single_obstacle.yaml")
    graph = build_graph(world, None, None, 0.0)
    s, g = graph.vertex_at((1.25, 4.25)), graph.vertex_at((6.75, 4.25))
    k = 6
    search = ClassSearch(graph, s, [g], k=k)
    found = list(search)
    assert len(found) == k
    assert search.stats.expanded <= k * int(graph.free.sum())
    ref = list(ClassSearch(graph, s, [g], k=k, prune=False))
    assert [f.cost for f in found] == pytest.approx([f.cost for f in ref])


def test_homology_classes_are_distinct_vectors_and_homotopy_refines_them():
    world = load_world(ROOT / "maps" / "fig2_2.yaml")
    ho = find_classes(world, ClassesRequest(k=8, invariant="homology"))
    hp = find_classes(world, ClassesRequest(k=8, invariant="homotopy"))
    Hs = [tuple(c.H) for c in ho.classes]
    assert len(set(Hs)) == len(Hs)
    assert len({tuple(c.h) for c in hp.classes}) == len(hp.classes)
    # The cheapest path overall is the same either way; homotopy classes cost no more in order.
    assert ho.classes[0].cost == pytest.approx(hp.classes[0].cost)
    for a, b in zip(hp.classes, ho.classes):
        assert a.cost <= b.cost + 1e-9


def test_target_class_and_exclusion():
    world = load_world(ROOT / "maps" / "two_blocks.yaml")
    allc = find_classes(world, ClassesRequest(k=5))
    third = allc.classes[2]
    only = find_classes(world, ClassesRequest(target=third.h_text))
    assert len(only.classes) == 1 and only.classes[0].h == third.h
    assert only.classes[0].cost == pytest.approx(third.cost)
    byH = find_classes(world, ClassesRequest(target=str(third.H).replace(" ", "")))
    assert byH.invariant == "homology" and byH.classes[0].H == third.H
    ex = find_classes(world, ClassesRequest(k=2, exclude=[allc.classes[0].h_text]))
    assert [c.h for c in ex.classes] == [allc.classes[1].h, allc.classes[2].h]


def test_no_repeat_and_max_states():
    world = load_world(ROOT / "maps" / "single_obstacle.yaml")
    nr = find_classes(world, ClassesRequest(k=10, no_repeat=True))
    # Around one obstacle the non-looping classes are exactly: above it, below it, and once
    # around the other way; every looping class is forbidden.
    assert sorted(c.h_text for c in nr.classes) == ["e", "r1+", "r1-"]
    assert [c.cost for c in nr.classes] == sorted(c.cost for c in nr.classes)
    assert any("only 3 class(es)" in n for n in nr.notes)
    tr = find_classes(world, ClassesRequest(k=10, max_states=20))
    assert tr.stats.truncated and tr.stats.expanded == 20


def test_every_path_is_verified_and_disk_robot_keeps_clearance():
    world = load_world(ROOT / "maps" / "corridor_disk_robot.yaml")
    r = find_classes(world, ClassesRequest(k=4))
    assert r.verification.passed and r.verification.checked == 4
    for c in r.classes:
        assert c.verification.clearance >= 0.3 - 1e-9
        assert c.path[0] == tuple(world.robots[0].start) and c.path[-1] == tuple(world.robots[0].goal)


def test_verification_flags_a_wrong_signature():
    from topocli.verify import check_path

    world = load_world(ROOT / "maps" / "two_blocks.yaml")
    graph = build_graph(world, None, None, 0.0)
    r = find_classes(world, ClassesRequest(k=3))
    path = np.array(next(c for c in r.classes if any(c.H)).path)
    bad = check_path(world, graph.rays, path, [0, 0], [], 0.0)
    assert not bad.signature_ok
    through = check_path(world, graph.rays, np.array([[1, 1], [9, 9.0]]), [1, 1], [1, 2], 0.0)
    assert not through.collision_free


def test_reference_points_moved_off_vertices_are_reported():
    world = load_world(ROOT / "maps" / "two_blocks.yaml")
    r = find_classes(world, ClassesRequest(k=1))
    moved = [p for p in r.reference_points if p.moved_from is not None]
    assert moved and any("moved" in n for n in r.notes)
    graph = build_graph(world, None, None, 0.0)
    xy = graph.coords(np.nonzero(graph.free)[0])
    assert not graph.rays.on_ray(xy).any()


def test_geojson_and_yaml_versions_of_a_world_give_the_same_classes():
    a = find_classes(load_world(ROOT / "maps" / "two_blocks.yaml"), ClassesRequest(k=4))
    b = find_classes(load_world(ROOT / "maps" / "two_blocks.geojson"), ClassesRequest(k=4))
    assert [c.cost for c in a.classes] == pytest.approx([c.cost for c in b.classes])
    assert [c.h for c in a.classes] == [c.h for c in b.classes]
