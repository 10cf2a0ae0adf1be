"""The shared world drawing: a polygon's holes are drawn empty (the free space inside it)."""

from __future__ import annotations

import numpy as np

from topocli.plots.common import draw_world, new_figure
from topocli.world.model import World


def _pixel(fig, ax, x: float, y: float) -> np.ndarray:
    fig.canvas.draw()
    img = np.asarray(fig.canvas.buffer_rgba())
    px, py = ax.transData.transform((x, y))
    return img[img.shape[0] - int(round(py)), int(round(px)), :3].astype(int)


def test_a_hole_is_drawn_empty_and_the_ring_around_it_filled() -> None:
    import matplotlib.pyplot as plt

    # The hole listed counter-clockwise like the exterior: the fill rule must not fill it.
    world = World.model_validate({
        "workspace": {"xmin": 0, "ymin": 0, "xmax": 10, "ymax": 10},
        "obstacles": [{"id": "ring", "type": "polygon", "points": [[1, 1], [9, 1], [9, 9], [1, 9]],
                       "holes": [[[3, 3], [7, 3], [7, 7], [3, 7]]]}]})
    fig, ax = new_figure(world, size=3.0)
    try:
        draw_world(ax, world)
        background = _pixel(fig, ax, 0.3, 0.3)
        assert np.array_equal(_pixel(fig, ax, 5.0, 5.0), background)  # inside the hole
        assert not np.array_equal(_pixel(fig, ax, 2.0, 5.0), background)  # in the ring
    finally:
        plt.close(fig)
