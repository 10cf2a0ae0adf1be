"""Both signatures of one polyline, as reported by `topocli signature` and the verifiers."""

from __future__ import annotations

import numpy as np
from pydantic import BaseModel, Field

from topocli.topology.homotopy import canonical_cyclic, format_word, hurewicz, reduce_word
from topocli.topology.rays import RaySet


class PathSignature(BaseModel):
    """H and h of a polyline; for a closed one, h is cyclically reduced (canonical rotation)."""

    H: list[int]
    h: list[int]
    h_text: str
    closed: bool
    crossings: int


def polyline_signature(points: np.ndarray, rays: RaySet) -> PathSignature:
    """Compute H and h of a polyline from its coordinates.

    Parameters
    ----------
    points
        (m, 2) vertices of the polyline.
    rays
        The reference rays.
    """
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    letters = rays.polyline_letters(pts)
    closed = len(pts) > 2 and bool(np.all(pts[0] == pts[-1]))
    h = canonical_cyclic(letters) if closed else reduce_word(letters)
    return PathSignature(H=list(hurewicz(letters, rays.n)), h=list(h), h_text=format_word(h),
                         closed=closed, crossings=len(letters))


class SignatureReport(PathSignature):
    """What `topocli signature --json` prints (schema topocli.signature/1)."""

    schema_: str = Field("topocli.signature/1", alias="schema")
    world: str
    reference_points: list[tuple[float, float]]
    ray_direction: tuple[float, float]
    moved_reference_points: list[str]

    model_config = {"populate_by_name": True}
