"""Small helpers shared by the world tests: writing hand-made world files and reading notes."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np

from topocli.world.model import World

ROOT = Path(__file__).resolve().parents[2]
MAPS = ROOT / "maps"
REAL = MAPS / "real"
ROS = REAL / "ros"
MOVINGAI = REAL / "movingai"
WORKSPACE = "workspace: {xmin: 0, ymin: 0, xmax: 10, ymax: 10}\n"


def write(tmp_path: Path, name: str, text: str) -> Path:
    """Write ``text`` to ``tmp_path/name`` and return the path."""
    p = tmp_path / name
    p.write_text(text)
    return p


def geojson(tmp_path: Path, features: list[dict], name: str = "w.geojson", **top) -> Path:
    """Write a FeatureCollection of ``features`` (plus top-level members) and return its path."""
    p = tmp_path / name
    p.write_text(json.dumps({"type": "FeatureCollection", "features": features, **top}))
    return p


def feat(geom_type: str, coords, **props) -> dict:
    """A GeoJSON Feature."""
    return {"type": "Feature", "geometry": {"type": geom_type, "coordinates": coords}, "properties": props}


def blocked_at(world: World, x: float, y: float) -> bool:
    """Whether the raster cell holding (x, y) is blocked."""
    r = world.raster
    assert r is not None
    col = int(np.floor((x - r.origin[0]) / r.resolution))
    row = int(np.floor((y - r.origin[1]) / r.resolution))
    return bool(r.occupied[row, col])


def note_counts(world: World) -> tuple[int, int]:
    """(holes, ignored) as the grid loader's notes report them."""
    text = "\n".join(world.notes)
    holes = re.search(r"holes: (\d+)", text)
    ignored = re.search(r"ignored: (\d+)", text)
    assert holes and ignored, world.notes
    return int(holes.group(1)), int(ignored.group(1))
