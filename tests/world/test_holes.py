"""Holes of grid maps: the bounded components of the complement of the start's free component."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from scipy import ndimage
from world_files import MAPS, MOVINGAI, ROS

from topocli.search.classes import ClassesRequest, find_classes
from topocli.world.geometry import path_clearance
from topocli.world.holes import grid_holes
from topocli.world.load import load_world

RING = MAPS / "building_ring.map"  # a wall ring on a free background, three blocks inside
INSIDE_START, INSIDE_GOAL = (6.5, 15.5), (33.5, 15.5)


def test_wall_ring_around_the_start_is_no_hole_and_paths_pass_the_collision_check() -> None:
    w = load_world(RING, start=INSIDE_START)
    assert len(w.obstacles) == 3  # the three blocks; the ring gets no reference point
    assert any("holds the start" in n for n in w.notes)
    start = shapely.Point(INSIDE_START)
    assert not any(shapely.Polygon(ob.points).contains(start) for ob in w.obstacles)
    res = find_classes(w, ClassesRequest(start=INSIDE_START, goal=INSIDE_GOAL, k=4))
    assert len(res.classes) == 4
    words = {c.h_text for c in res.classes}
    assert "e" in words  # the straight-ish class crosses no ray: the ring added no letter
    for c in res.classes:
        assert path_clearance(w, np.asarray(c.path)) > 0, c.h_text


def test_default_component_is_the_largest_and_the_note_says_so() -> None:
    w = load_world(RING)  # the inside (734 cells) is larger than the background
    assert len(w.obstacles) == 3
    assert any("largest free component" in n for n in w.notes)


def test_start_outside_the_ring_sees_the_building_as_one_hole() -> None:
    w = load_world(RING, start=(0.5, 0.5))
    # From outside, the ring and all it encloses is one obstacle a path can wind around.
    (building,) = w.obstacles
    assert shapely.Polygon(building.points).equals(shapely.box(2, 2, 38, 28))
    w2 = load_world(RING, start=(2.5, 2.5))  # a wall cell: fall back to the largest, say why
    assert len(w2.obstacles) == 3 and any("in a blocked cell" in n for n in w2.notes)


def _reference_holes(blocked: np.ndarray, start_rc: tuple[int, int], min_cells: int) -> list[shapely.Geometry]:
    """The hole regions computed independently: shapely unions of the cells of every bounded
    8-connected component of the complement of the start's 4-connected free component."""
    free, _ = ndimage.label(~blocked)
    comp, n = ndimage.label(free != free[start_rc], structure=np.ones((3, 3)))
    out = []
    for lab in range(1, n + 1):
        rows, cols = np.nonzero(comp == lab)
        h, w = blocked.shape
        if rows.min() == 0 or cols.min() == 0 or rows.max() == h - 1 or cols.max() == w - 1:
            continue
        if np.count_nonzero(blocked[rows, cols]) < min_cells:
            continue
        out.append(shapely.union_all(shapely.box(cols, rows, cols + 1, rows + 1)))
    return out


@pytest.mark.parametrize("seed", range(12))
def test_holes_are_the_complement_components_on_random_grids(seed: int) -> None:
    rng = np.random.default_rng(seed)
    blocked = rng.random((24, 30)) < 0.3
    blocked[:, :2] = blocked[:2, :] = False
    start_rc = (0, 0)
    found = grid_holes(blocked, (0.0, 0.0), 1.0, 2.0, start=(0.5, 0.5))
    expected = _reference_holes(blocked, start_rc, 2)
    assert len(found.holes) == len(expected)
    for ob, region in zip(found.holes, expected):
        poly = shapely.Polygon(ob.points)
        assert poly.is_valid
        parts = sorted(getattr(region, "geoms", [region]), key=lambda g: -g.area)
        # The ring is that of the largest piece (parts meeting at corners), filled.
        assert any(poly.equals(shapely.Polygon(p.exterior)) for p in parts)
        ref = shapely.Point(ob.ref_point)
        assert poly.contains(ref)
        r, c = int(ob.ref_point[1]), int(ob.ref_point[0])
        assert blocked[r, c]  # a reference point sits on a blocked cell of its hole


@pytest.mark.parametrize("path, n", [(ROS / "willow-full.yaml", 195), (MOVINGAI / "den312d.map", 4),
                                     (MAPS / "bench" / "random400_20.map", 20)])
def test_real_maps_keep_their_hole_count(path, n) -> None:
    w = load_world(path)
    assert len(w.obstacles) == n
    for ob in w.obstacles:
        assert shapely.Polygon(ob.points).is_valid
