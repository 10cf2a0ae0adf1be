"""The MovingAI .map reader on hand-made and real maps."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import shapely
from world_files import MOVINGAI, blocked_at, note_counts, write

from topocli.errors import InputError
from topocli.world.load import load_world


L_MAP = """type octile
height 6
width 7
map
.......
.@@@...
.@.....
.......
.....T.
.......
"""


def test_movingai_cell_centres_and_hole(tmp_path: Path) -> None:
    w = load_world(write(tmp_path, "l.map", L_MAP))
    assert (w.workspace.xmax, w.workspace.ymax) == (7.0, 6.0)
    assert w.raster.origin == (0.0, 0.0) and w.raster.resolution == 1.0
    # cell (col, row) has its centre at (col + 0.5, height - row - 0.5)
    for col, row in [(1, 1), (2, 1), (3, 1), (1, 2), (5, 4)]:
        assert blocked_at(w, col + 0.5, 6 - row - 0.5)
    assert not blocked_at(w, 1.5, 1.5)  # (col 1, row 4) is free; a wrong flip would block it
    (hole,) = w.obstacles  # the single T cell is below the default 4-cell minimum
    expected = shapely.union_all([shapely.box(1, 4, 4, 5), shapely.box(1, 3, 2, 4)])
    assert shapely.Polygon(hole.points).equals(expected)
    # cell centres (1.5,4.5) (2.5,4.5) (3.5,4.5) (1.5,3.5): centroid (2.25, 4.25)
    assert hole.ref_point == (2.5, 4.5)
    assert note_counts(w) == (1, 1)
    w0 = load_world(write(tmp_path, "l.map", L_MAP), min_obstacle_area=0.0)
    assert len(w0.obstacles) == 2 and note_counts(w0) == (2, 0)


def test_movingai_hole_order_is_bottom_up(tmp_path: Path) -> None:
    w = load_world(write(tmp_path, "l.map", L_MAP), min_obstacle_area=0.0)
    # Raster row 0 is the bottom; the T cell (y = 1.5) comes before the L (lowest y = 3.5).
    assert [ob.ref_point for ob in w.obstacles] == [(5.5, 1.5), (2.5, 4.5)]
    assert [ob.id for ob in w.obstacles] == ["H1", "H2"]


def test_movingai_real_maps() -> None:
    maze = load_world(MOVINGAI / "maze-32-32-2.map")
    assert maze.raster.shape == (32, 32) and maze.obstacles == []
    rnd = load_world(MOVINGAI / "random-32-32-20.map")
    n_holes, n_ignored = note_counts(rnd)
    assert n_holes == len(rnd.obstacles) >= 10 and n_ignored > 0
    rnd0 = load_world(MOVINGAI / "random-32-32-20.map", min_obstacle_area=0)
    assert note_counts(rnd0) == (n_holes + n_ignored, 0)
    big = load_world(MOVINGAI / "random-32-32-20.map", min_obstacle_area=1e6)
    assert big.obstacles == [] and note_counts(big) == (0, n_holes + n_ignored)
    # The text's first row (top) is row 31 of the raster.
    text = (MOVINGAI / "random-32-32-20.map").read_text().splitlines()[4:]
    top = [c in "@OTW" for c in text[0]]
    assert rnd.raster.occupied[31].tolist() == top
    assert rnd.raster.occupied[0].tolist() == [c in "@OTW" for c in text[31]]
    for f in ("room-64-64-8", "arena", "den312d"):
        assert len(load_world(MOVINGAI / f"{f}.map").obstacles) > 0


def test_hole_polygons_match_shapely_union() -> None:
    from scipy import ndimage

    w = load_world(MOVINGAI / "random-32-32-20.map", min_obstacle_area=0)
    labels, _ = ndimage.label(w.raster.occupied, structure=np.ones((3, 3)))
    for ob in w.obstacles:
        lab = labels[int(ob.ref_point[1]), int(ob.ref_point[0])]
        rows, cols = np.nonzero(labels == lab)
        union = shapely.union_all(shapely.box(cols, rows, cols + 1, rows + 1))
        parts = list(getattr(union, "geoms", [union]))
        largest = max(parts, key=lambda g: g.area)
        areas = sorted(g.area for g in parts)
        if len(areas) > 1 and areas[-1] == areas[-2]:
            continue  # a tie: either part is right
        assert shapely.Polygon(ob.points).equals(shapely.Polygon(largest.exterior))


@pytest.mark.parametrize("text, field", [
    ("type octile\nheight 2\nwidth 2\nmap\n..\n", "map"),
    ("type octile\nheight 2\nwidth 2\nmap\n..\n...\n", "map.row 1"),
    ("type octile\nheight 1\nwidth 2\nmap\n.x\n", "map.row 0"),
    ("type octile\nwidth 2\nmap\n..\n", "height"),
    ("type hex\nheight 1\nwidth 1\nmap\n.\n", "type"),
    ("type octile\nheight 1\nwidth 1\n.\n", "line 4"),
    ("type octile\nheight 1\nwidth 1\n", "header"),
])
def test_movingai_errors(tmp_path: Path, text: str, field: str) -> None:
    with pytest.raises(InputError) as ei:
        load_world(write(tmp_path, "bad.map", text))
    assert ei.value.field == field and ei.value.file.endswith("bad.map")
