"""The simulated cable's homotopy class, from its geometry, with ``topocli.topology``.

The rays start at the disks' current centres (the reference points move with the objects)
and point along the world's ray direction. ``cable_word`` is the exact reduced word of the
joint polyline (robot 1 to robot 2); the simulator calls it whenever the compiled crossing key
or the rays' order changes (``events``), which is exactly when the word can change.
"""

from __future__ import annotations

import numpy as np

from topocli.topology.homotopy import Word, reduce_word
from topocli.topology.rays import RaySet


def cable_word(joints: np.ndarray, centres: np.ndarray, direction: tuple[float, float]) -> Word:
    """Reduced word of the cable polyline ``joints`` against rays from ``centres``.

    Raises
    ------
    ValueError
        When two rays lie on one line or the cable passes through a centre (degenerate states
        that contacts make unreachable).
    """
    rays = RaySet(points=np.asarray(centres, dtype=float), direction=direction)
    return reduce_word(rays.polyline_letters(np.asarray(joints, dtype=float)))


def order_across(centres: np.ndarray, direction: tuple[float, float]) -> list[int]:
    """Object indices in the rays' lateral order (ascending ``d x zeta``; the compiled
    ``events.lateral_order`` uses the same key)."""
    c = np.asarray(centres, dtype=float).reshape(-1, 2)
    lat = direction[0] * c[:, 1] - direction[1] * c[:, 0]
    return [int(i) for i in np.argsort(lat, kind="mergesort")]
