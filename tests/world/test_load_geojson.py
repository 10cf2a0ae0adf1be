"""The GeoJSON world reader."""

from __future__ import annotations

from pathlib import Path

import pytest
import shapely
from world_files import feat, geojson

from topocli.errors import InputError
from topocli.world.load import load_world
from topocli.world.model import DiskObstacle


WS = feat("Polygon", [[[0, 0], [10, 0], [10, 8], [0, 8], [0, 0]]], role="workspace", resolution=0.5)


def test_geojson_orientations_disks_robots_cable(tmp_path: Path) -> None:
    ccw = [[1, 1], [4, 1], [4, 2], [2, 3], [1, 1]]
    cw = ccw[::-1]
    feats = [
        WS,
        feat("Polygon", [ccw], role="obstacle", id="P", kind="blue"),
        {**feat("Polygon", [cw], role="obstacle"), "id": "Q"},  # RFC 7946 Feature id member
        feat("Point", [7, 6], role="obstacle", radius=0.5, ref_point=[7, 6.2]),
        feat("Point", [0.5, 0.5], role="start", robot="b", radius=0.3),
        feat("Point", [9, 7], role="goal", robot="a"),
        feat("Point", [9.5, 0.5], role="goal", robot="b"),
        feat("Point", [0.5, 7], role="start", robot="a"),
        feat("LineString", [[0, 4], [5, 4], [10, 4]], role="cable"),
    ]
    w = load_world(geojson(tmp_path, feats, ray_direction=[1, 0], name="g"))
    p, q, d = w.obstacles
    assert (p.id, p.kind, q.id) == ("P", "blue", "Q")
    assert shapely.Polygon(p.points).equals(shapely.Polygon(q.points))
    assert shapely.Polygon(p.points).area == pytest.approx(4.0)  # 3x1 + triangle-ish part
    assert isinstance(d, DiskObstacle) and d.radius == 0.5 and d.ref_point == (7.0, 6.2)
    assert [r.id for r in w.robots] == ["b", "a"]  # first appearance
    b, a = w.robots
    assert b.start == (0.5, 0.5) and b.goal == (9.5, 0.5) and b.radius == 0.3
    assert a.start == (0.5, 7.0) and a.goal == (9.0, 7.0) and a.radius == 0.0
    assert w.cable == [(0.0, 4.0), (5.0, 4.0), (10.0, 4.0)]
    assert (w.workspace.xmax, w.workspace.ymax) == (10.0, 8.0)
    assert w.grid.resolution == 0.5
    assert w.ray_direction == (1.0, 0.0)
    assert w.name == "g"


def test_geojson_json_extension_and_default_robot(tmp_path: Path) -> None:
    feats = [WS, feat("Point", [1, 1], role="start"), feat("Point", [2, 2], role="goal")]
    w = load_world(geojson(tmp_path, feats, name="w.json"))
    assert len(w.robots) == 1 and w.robots[0].start == (1.0, 1.0) and w.robots[0].goal == (2.0, 2.0)


def test_geojson_missing_workspace(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="no workspace") as ei:
        load_world(geojson(tmp_path, [feat("Point", [1, 1], role="obstacle", radius=1)]))
    assert ei.value.hint and "workspace" in ei.value.hint


@pytest.mark.parametrize("ring, match", [
    ([[0, 0], [10, 0], [12, 8], [0, 8], [0, 0]], "axis-aligned rectangle"),
    ([[0, 0], [10, 0], [10, 8], [0, 8]], "not closed"),
])
def test_geojson_bad_workspace(tmp_path: Path, ring, match) -> None:
    with pytest.raises(InputError, match=match):
        load_world(geojson(tmp_path, [feat("Polygon", [ring], role="workspace")]))


def test_geojson_errors_name_the_feature(tmp_path: Path) -> None:
    with pytest.raises(InputError) as ei:
        load_world(geojson(tmp_path, [WS, feat("Point", [1, 1], role="obstacle")]))
    assert ei.value.field == "features.1.properties.radius"
    with pytest.raises(InputError) as ei:
        load_world(geojson(tmp_path, [WS, feat("Point", [1, 1], role="obstacle", radius=-2)]))
    assert ei.value.field == "features.1.properties.radius"
    with pytest.raises(InputError) as ei:
        load_world(geojson(tmp_path, [WS, feat("Point", [1, 1], role="tree")]))
    assert ei.value.field == "features.1.properties.role"
    with pytest.raises(InputError) as ei:
        load_world(geojson(tmp_path, [WS, feat("Point", [1, 1], role="start"),
                                       feat("Point", [2, 1], role="start")]))
    assert "second start" in str(ei.value)
    with pytest.raises(InputError) as ei:
        load_world(geojson(tmp_path, [WS], connectivity=6))
    assert ei.value.field == "connectivity"
    with pytest.raises(InputError) as ei:
        load_world(geojson(tmp_path, [WS], properties={"ray_direction": [0, 0]}))
    assert ei.value.field == "properties.ray_direction"
