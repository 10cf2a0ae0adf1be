"""load_path: the polyline reader of `topocli signature --path`."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from world_files import write

from topocli.errors import InputError
from topocli.world.load import load_path


def test_load_path_formats(tmp_path: Path) -> None:
    pts = [[0, 0], [1, 2.5], [3, 1]]
    expected = [(0.0, 0.0), (1.0, 2.5), (3.0, 1.0)]
    line = {"type": "LineString", "coordinates": pts}
    feature = {"type": "Feature", "geometry": line, "properties": {}}
    point = {"type": "Feature", "geometry": {"type": "Point", "coordinates": [0, 0]}, "properties": {}}
    coll = {"type": "FeatureCollection", "features": [point, feature]}
    for i, data in enumerate([pts, line, feature, coll]):
        assert load_path(write(tmp_path, f"p{i}.json", json.dumps(data))) == expected


@pytest.mark.parametrize("data, match", [
    ({"type": "FeatureCollection", "features": []}, "exactly one LineString"),
    ({"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {},
      "geometry": {"type": "LineString", "coordinates": [[0, 0], [1, 1]]}}] * 2}, "exactly one LineString"),
    ({"type": "Point", "coordinates": [0, 0]}, "unsupported"),
    ({"type": "Feature", "geometry": {"type": "Polygon", "coordinates": []}}, "not a LineString"),
    ([[0, 0]], "at least 2"),
    ([[0, 0], [1, "a"]], "position"),
    ([[0, 0], [1]], "position"),
    ([[0, 0], [1, 1, 5]], "third coordinate"),
    ([[0, 0], [float("nan"), 1]], "finite"),
    ({"type": "LineString", "coordinates": [[0, 0], [1, float("inf")]]}, "finite"),
    (3, "not a path"),
])
def test_load_path_errors(tmp_path: Path, data, match: str) -> None:
    with pytest.raises(InputError, match=match):
        load_path(write(tmp_path, "p.json", json.dumps(data)))


def test_load_path_not_json(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="JSON syntax error"):
        load_path(write(tmp_path, "p.json", "[[0, 0], [1, 1]"))
