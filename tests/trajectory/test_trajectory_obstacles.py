"""Chapter 3's convex obstacles see a polygon's holes: a hole makes it non-convex (its hull is
used, with a note) and a bad hole is refused by the one polygon validator."""

from __future__ import annotations

import pytest

from topocli.errors import InputError
from topocli.trajectory.obstacles import convex_obstacles
from topocli.world.model import World

SQUARE = [[2.0, 2.0], [6.0, 2.0], [6.0, 6.0], [2.0, 6.0]]


def _world(holes):
    return World.model_validate({"workspace": {"xmin": 0, "ymin": 0, "xmax": 10, "ymax": 10},
                                 "obstacles": [{"id": "ring", "type": "polygon", "points": SQUARE,
                                                "holes": holes}]})


def test_a_polygon_with_a_hole_is_not_convex_and_its_hull_is_said_to_be_used() -> None:
    obs, notes = convex_obstacles(_world([[[3.0, 3.0], [5.0, 3.0], [5.0, 5.0], [3.0, 5.0]]]))
    assert obs[0].hull_of_nonconvex
    assert any("ring" in n and "convex hull" in n for n in notes)
    plain, plain_notes = convex_obstacles(_world([]))
    assert not plain[0].hull_of_nonconvex and plain_notes == []


def test_a_hole_that_crosses_the_exterior_is_refused() -> None:
    with pytest.raises(InputError) as exc:
        convex_obstacles(_world([[[3.0, 3.0], [7.0, 3.0], [7.0, 5.0], [3.0, 5.0]]]))
    assert exc.value.field.startswith("obstacles.0")
