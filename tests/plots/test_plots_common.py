"""The Pillow world drawing: a polygon's holes are drawn empty (the free space inside it)."""

from __future__ import annotations

import numpy as np
from PIL import Image, ImageDraw

from topocli.plots.classes import _draw_world, _Frame
from topocli.world.model import World


def test_a_hole_is_drawn_empty_and_the_ring_around_it_filled() -> None:
    world = World.model_validate({
        "workspace": {"xmin": 0, "ymin": 0, "xmax": 10, "ymax": 10},
        "obstacles": [{"id": "ring", "type": "polygon", "points": [[1, 1], [9, 1], [9, 9], [1, 9]],
                       "holes": [[[3, 3], [7, 3], [7, 7], [3, 7]]]}]})
    frame = _Frame(world)
    img = Image.new("RGB", (frame.left + frame.w + 40, frame.top + frame.h + 40), "white")
    _draw_world(img, ImageDraw.Draw(img), frame, world)
    pixels = np.asarray(img)

    def at(x: float, y: float) -> np.ndarray:
        (px, py), = frame.px(np.array([[x, y]]))
        return pixels[int(round(py)), int(round(px))].astype(int)

    background = at(0.3, 0.3)
    assert np.array_equal(at(5.0, 5.0), background)   # inside the hole: free space
    assert not np.array_equal(at(2.0, 5.0), background)  # the ring itself is filled
    assert not np.array_equal(at(8.0, 2.0), background)
