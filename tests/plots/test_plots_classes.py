"""The classes plot (Pillow): every class's path is drawn in its own colour, over the world."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image

from topocli.plots.classes import OBSTACLE, TAB10, _faded, _rgb, nice_ticks, plot_classes
from topocli.search.classes import ClassesRequest, find_classes
from topocli.world.load import load_world

ROOT = Path(__file__).resolve().parents[2]


def colours_in(path: Path) -> set[tuple[int, int, int]]:
    img = np.asarray(Image.open(path).convert("RGB")).reshape(-1, 3)
    return set(map(tuple, np.unique(img, axis=0).tolist()))


def test_each_class_start_goal_and_obstacles_are_drawn(tmp_path):
    world = load_world(ROOT / "maps/fig2_3.yaml")
    result = find_classes(world, ClassesRequest(k=2))
    out = tmp_path / "plot.png"
    plot_classes(result, world, out)
    seen = colours_in(out)
    assert _rgb(TAB10[0]) in seen and _rgb(TAB10[1]) in seen  # the two paths (blue, orange)
    # with two classes, green and red come only from the start marker and the goal star
    assert _rgb(TAB10[2]) in seen and _rgb(TAB10[3]) in seen
    img = np.asarray(Image.open(out).convert("RGB")).reshape(-1, 3)
    grey = np.all(img == _faded(OBSTACLE), axis=1).sum()
    assert grey > 5_000  # the six obstacles filled (grey at alpha 0.55 over white), not outlines only


def test_a_grid_map_is_drawn_as_its_raster(tmp_path):
    world = load_world(ROOT / "maps/real/movingai/room-64-64-8.map", start=(1.5, 1.5))
    result = find_classes(world, ClassesRequest(k=2, start=(1.5, 1.5), goal=(62.5, 62.5)))
    out = tmp_path / "plot.png"
    plot_classes(result, world, out)
    img = np.asarray(Image.open(out).convert("L"))
    assert (img == 95).sum() > 0.1 * 650 * 650 * world.raster.occupied.mean()  # blocked cells, scaled up


def test_nice_ticks():
    assert nice_ticks(0, 10) == [0, 2, 4, 6, 8, 10]
    assert nice_ticks(0, 400) == [0, 100, 200, 300, 400]
    assert nice_ticks(-1.5, 1.5) == [-1.5, -1.0, -0.5, 0.0, 0.5, 1.0, 1.5]
