"""The pieces of a planning cycle made fast, against plain references: the quotient tails
(compiled, exact crossings only on the tree paths used) against each goal's piece walked as a
polyline, goal letters as flat arrays against ``vector_letters``, the early-stopping Dijkstra
against the full one, and candidate points against a sort."""

from __future__ import annotations


import numpy as np
import pytest
from scipy import ndimage

from topocli.explore.findpaths import planning_graph
from topocli.explore.obstacles import ObstacleTracker
from topocli.explore.quotient import _bfs_forest, goal_tails
from topocli.explore.routes import descend, distances_from
from topocli.explore.space import EIGHT, View
from topocli.search.engine import FlatLetters, vector_letters

from test_fig41 import initial_view  # tests/explore is on sys.path (rootdir-less test modules)



@pytest.mark.parametrize("name", ["fig4_1b.yaml", "fig4_1c.yaml", "partially_known.yaml"])
def test_goal_tails_equal_the_pieces_walked_as_polylines(name):
    world, team, view = initial_view(name)
    cg = planning_graph(view, ObstacleTracker(origin=view.origin, resolution=view.resolution, min_cells=4),
                        world.workspace, world.ray_direction)
    rays = cg.graph.rays
    tails = goal_tails(view, rays, cg.goals)
    nx = view.nx
    cand = view.candidate[1:view.n_comps + 1]
    _, pred = _bfs_forest(view.comp_labels, cand[:, 0] * nx + cand[:, 1])
    rng = np.random.default_rng(0)
    crossing = np.flatnonzero(tails.any(axis=1))[:30]
    picks = np.union1d(crossing, rng.choice(len(cg.goals), size=min(40, len(cg.goals)), replace=False))
    nonzero = 0
    for i in picks.tolist():
        v = int(cg.goals[i])
        f = int(view.goal_frontier[v])
        comp = view.goal_comp.ravel()[v]
        fr, fc = divmod(f, nx)
        u = next((r * nx + c) for dr, dc in ((0, 1), (1, 0), (0, -1), (-1, 0), (1, 1), (1, -1), (-1, 1), (-1, -1))
                 for r, c in [(fr + dr, fc + dc)] if view.comp_labels[r, c] == comp)
        chain = [v, f, u]
        while pred[chain[-1]] >= 0:
            chain.append(int(pred[chain[-1]]))
        H = np.zeros(rays.n, np.int64)
        for x in rays.polyline_letters(view.xy(np.asarray(chain))):
            H[abs(x) - 1] += 1 if x > 0 else -1
        assert np.array_equal(tails[i], H), (v, tails[i], H)
        nonzero += bool(H.any())
    if name == "partially_known.yaml":
        assert nonzero, "no sampled piece crossed a ray: the comparison proves little"


def test_flat_letters_hold_the_letters_of_each_vector():
    rng = np.random.default_rng(1)
    vec = rng.integers(-3, 4, size=(80, 7))
    vec[rng.random(80) < 0.3] = 0
    verts = rng.choice(2000, 80, replace=False)
    flat = FlatLetters.from_vectors(verts, vec, 2000)
    want = {int(verts[i]): vector_letters(vec[i].tolist()) for i in range(80) if vec[i].any()}
    assert flat.as_dict() == want
    assert (flat.idx >= 0).sum() == len(want)


def test_distances_stopped_at_the_targets_give_the_same_routes():
    world, team, view = initial_view("partially_known.yaml")
    cg = planning_graph(view, ObstacleTracker(origin=view.origin, resolution=view.resolution, min_cells=4),
                        world.workspace, world.ray_direction, [view.cell(p) for p in team.starts])
    g = cg.graph
    src = g.vertex_at(tuple(team.starts[0]))
    full = distances_from(g, src)
    d0 = full[cg.goals]
    targets = [int(t) for t in cg.goals[np.argsort(d0, kind="stable")[:5]]] + [g.vertex_at(tuple(p)) for p in team.starts[1:]]
    part = distances_from(g, src, targets)
    far = max(full[t] for t in targets)
    near = full <= far
    assert np.array_equal(part[near], full[near])
    assert np.all(part[~near] >= full[~near])
    assert np.isinf(part).sum() > np.isinf(full).sum()  # it did stop early
    for t in targets:
        assert descend(g, part, t) == descend(g, full, t)


def test_candidate_is_the_deepest_cell_of_each_component_lowest_index_first():
    rng = np.random.default_rng(2)
    target = ndimage.binary_opening(rng.random((120, 150)) < 0.55)
    labels, n = ndimage.label(target, structure=EIGHT)
    view = View(state=np.zeros(target.shape, np.int8), free=target, goal_comp=labels, goal_frontier=labels.ravel(),
                comp_labels=labels, n_comps=n, touches_border=np.zeros(n + 1, bool), target=target,
                origin=(0.0, 0.0), resolution=0.1)
    depth = ndimage.distance_transform_edt(np.pad(target, 1))[1:-1, 1:-1]
    for lab in range(1, n + 1, max(1, n // 40)):
        cells = np.flatnonzero(labels.ravel() == lab)
        best = cells[np.lexsort((cells, -depth.ravel()[cells]))][0]
        assert tuple(view.candidate[lab]) == divmod(int(best), 150)


def test_shared_frontier_target_sends_the_team_to_one_cell():
    from topocli.explore.frontier import FrontierExplorer, FrontierParams

    world, team, view = initial_view("partially_known.yaml")
    ends = {}
    for shared in (False, True):
        # Robots spread along the ellipse's left side: their nearest frontier cells differ.
        pos = np.array([[3.0, 12.5], [3.0, 17.5], [2.5, 15.0], [4.0, 15.0]])
        plan = FrontierExplorer(world.workspace, FrontierParams(shared_target=shared)).plan(view, pos, 0)
        ends[shared] = {r: rt.goal for r, rt in plan.routes.items()}
        assert len(ends[shared]) == 4
    assert len(set(ends[True].values())) == 1
    assert len(set(ends[False].values())) > 1
