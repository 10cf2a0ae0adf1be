"""Independent checks of returned geometry: signatures recomputed from coordinates (not from the
search's edge tables) and collisions checked with shapely. Every result carries their outcome."""

from __future__ import annotations

import numpy as np
from pydantic import BaseModel

from topocli.topology.homology import winding_numbers
from topocli.topology.rays import RaySet
from topocli.topology.signature import polyline_signature
from topocli.world.geometry import path_clearance
from topocli.world.model import World


class PathCheck(BaseModel):
    """Outcome of checking one path."""

    signature_ok: bool
    H_recomputed: list[int]
    h_recomputed: list[int]
    clearance: float
    collision_free: bool
    winding_check_ok: bool | None = None

    @property
    def ok(self) -> bool:
        return self.signature_ok and self.collision_free and self.winding_check_ok is not False


def check_path(world: World, rays: RaySet, path: np.ndarray, expected_H: list[int],
               expected_h: list[int] | None, robot_radius: float) -> PathCheck:
    """Recompute a path's H and h from its coordinates and its clearance with shapely.

    ``expected_h`` is None when only the homology class was asked for.
    """
    clearance = path_clearance(world, path)
    tol = 1e-9 * max(world.workspace.width, world.workspace.height)
    try:
        sig = polyline_signature(path, rays)
    except ValueError:  # the path runs through a reference point, i.e. through an obstacle
        return PathCheck(signature_ok=False, H_recomputed=[], h_recomputed=[], clearance=clearance,
                         collision_free=False)
    h_ok = expected_h is None or list(sig.h) == list(expected_h)
    return PathCheck(signature_ok=(list(sig.H) == list(expected_H) and h_ok), H_recomputed=sig.H,
                     h_recomputed=sig.h, clearance=clearance,
                     collision_free=clearance >= robot_radius - tol)


def winding_check(path: np.ndarray, reference: np.ndarray, rays: RaySet, H_path: list[int],
                  H_reference: list[int]) -> bool:
    """Check H with the complex form (eq. 2.2.1): the loop ``path`` then ``reference`` reversed
    winds about each reference point minus the difference of their ray-count H-signatures."""
    loop = np.vstack([np.asarray(path, float), np.asarray(reference, float)[::-1][1:]])
    w = winding_numbers(loop, rays.points)
    return list(w) == [-(a - b) for a, b in zip(H_path, H_reference)]
