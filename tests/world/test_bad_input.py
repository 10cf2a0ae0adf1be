"""Bad world input: one InputError naming the file and the field, for every format."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import shapely
from world_files import MAPS, WORKSPACE, feat, geojson, write

from topocli.errors import InputError
from topocli.world.endpoints import check_start_goal
from topocli.world.geometry import check_point, check_polygon
from topocli.world.grid import occupancy_grid
from topocli.world.load import load_world

SQUARE = "[[1, 1], [3, 1], [3, 3], [1, 3]]"


@pytest.mark.parametrize("points, field, match", [
    ([(0, 0), (1, 0), (float("nan"), 1)], "p.2", "finite"),
    ([(0, 0), (float("inf"), 0), (0, 1)], "p.1", "finite"),
    ([(0, 0), (1, 0), (0, 0)], "p", "three distinct"),
    ([(0, 0), (1, 0), (2, 0)], "p", "zero area"),
    ([(0, 0), (1, 1), (1, 0), (0, 1)], "p", "bow-tie"),
    ([(0, 0), (1, "a"), (0, 1)], "p.1", "position"),
    ("abc", "p", "list of positions"),
])
def test_check_polygon_refuses(points, field, match) -> None:
    with pytest.raises(InputError, match=match) as ei:
        check_polygon(points, file="f.yaml", field="p")
    assert ei.value.field == field and ei.value.file == "f.yaml"


def test_check_polygon_interior_rings() -> None:
    outer = [(0, 0), (4, 0), (4, 4), (0, 4)]
    poly = check_polygon(outer, file=None, field="p", holes=[[(1, 1), (2, 1), (2, 2), (1, 2)]])
    assert poly.area == 15
    with pytest.raises(InputError) as ei:
        check_polygon(outer, file=None, field="p", holes=[[(1, 1), (2, 2), (2, 1), (1, 2)]])
    assert ei.value.field == "p.holes.0"
    with pytest.raises(InputError):  # a hole crossing the exterior
        check_polygon(outer, file=None, field="p", holes=[[(3, 3), (5, 3), (5, 5), (3, 5)]])


def test_check_point() -> None:
    assert check_point([1, 2], file=None, field="x") == (1.0, 2.0)
    for bad in ([1], [1, 2, 3], [float("nan"), 0], [0, float("-inf")], "12", None, [True, 1]):
        with pytest.raises(InputError):
            check_point(bad, file=None, field="x")


@pytest.mark.parametrize("body, field", [
    ("obstacles:\n  - {type: polygon, points: [[1, 1], [3, .nan], [3, 3]]}\n", "obstacles.0.points.1.1"),
    ("obstacles:\n  - {type: disk, center: [.inf, 1], radius: 1}\n", "obstacles.0.center.0"),
    ("obstacles:\n  - {type: disk, center: [1, 1], radius: .inf}\n", "obstacles.0.radius"),
    ("obstacles:\n  - {type: disk, center: [1, 1], radius: .nan}\n", "obstacles.0.radius"),
    ("obstacles:\n  - {type: polygon, points: " + SQUARE + ", ref_point: [.nan, 2]}\n", "obstacles.0.ref_point.0"),
    ("robots:\n  - {start: [.nan, 1], goal: [2, 2]}\n", "robots.0.start.0"),
    ("robots:\n  - {start: [1, 1], goal: [2, -.inf]}\n", "robots.0.goal.1"),
    ("robots:\n  - {start: [1, 1], goal: [2, 2], radius: .nan}\n", "robots.0.radius"),
    ("ray_direction: [.nan, 1]\n", "ray_direction.0"),
    ("cable: [[0, 0], [.inf, 1]]\n", "cable.1.0"),
    ("grid: {resolution: .nan}\n", "grid.resolution"),
])
def test_yaml_nan_and_inf_name_the_field(tmp_path: Path, body: str, field: str) -> None:
    with pytest.raises(InputError) as ei:
        load_world(write(tmp_path, "w.yaml", WORKSPACE + body))
    assert ei.value.field == field and ei.value.file.endswith("w.yaml")


@pytest.mark.parametrize("ws, field", [
    ("{xmin: .nan, ymin: 0, xmax: 10, ymax: 10}", "workspace.xmin"),
    ("{xmin: 0, ymin: 0, xmax: .inf, ymax: 10}", "workspace.xmax"),
    ("{xmin: -1e308, ymin: 0, xmax: 1e308, ymax: 10}", "workspace"),
])
def test_yaml_workspace_bounds(tmp_path: Path, ws: str, field: str) -> None:
    with pytest.raises(InputError) as ei:
        load_world(write(tmp_path, "w.yaml", f"workspace: {ws}\n"))
    assert ei.value.field == field


WS = feat("Polygon", [[[0, 0], [10, 0], [10, 8], [0, 8], [0, 0]]], role="workspace")


@pytest.mark.parametrize("feature, field", [
    (feat("Polygon", [[[1, 1], [3, 1], [3, float("nan")], [1, 1]]], role="obstacle"),
     "features.1.geometry.coordinates.0.2"),
    (feat("Point", [float("inf"), 1], role="obstacle", radius=1), "features.1.geometry.coordinates"),
    (feat("Point", [1, 1], role="obstacle", radius=float("nan")), "features.1.properties.radius"),
    (feat("Point", [1, float("nan")], role="start"), "features.1.geometry.coordinates"),
    (feat("Polygon", [[[1, 1], [2, 2], [2, 1], [1, 2], [1, 1]]], role="obstacle"),
     "features.1.geometry.coordinates.0"),
])
def test_geojson_nan_inf_and_bow_tie(tmp_path: Path, feature, field) -> None:
    with pytest.raises(InputError) as ei:
        load_world(geojson(tmp_path, [WS, feature]))  # json writes NaN/Infinity, json.loads reads them
    assert ei.value.field == field


def test_geojson_polygon_with_holes_keeps_them(tmp_path: Path) -> None:
    outer = [[2, 2], [8, 2], [8, 7], [2, 7], [2, 2]]
    inner = [[4, 4], [6, 4], [6, 5], [4, 5], [4, 4]]
    w = load_world(geojson(tmp_path, [WS, feat("Polygon", [outer, inner], role="obstacle")]))
    (ob,) = w.obstacles
    assert len(ob.holes) == 1
    occ = occupancy_grid(w, 0.5)
    # The cell at (5.25, 4.25) lies in the interior ring: free; (3, 3) is in the solid part.
    assert not occ.blocked[8, 10] and occ.blocked[6, 6]
    bad = [[3, 3], [9, 3], [9, 4], [3, 4], [3, 3]]  # crosses the exterior
    with pytest.raises(InputError) as ei:
        load_world(geojson(tmp_path, [WS, feat("Polygon", [outer, bad], role="obstacle")]))
    assert ei.value.field.startswith("features.1.geometry.coordinates")
    with pytest.raises(InputError, match="interior rings"):
        load_world(geojson(tmp_path, [feat("Polygon", [WS["geometry"]["coordinates"][0], inner],
                                           role="workspace")]))


def test_obstacle_entirely_outside_the_workspace_is_refused(tmp_path: Path) -> None:
    body = "obstacles:\n  - {type: polygon, points: [[20, 20], [22, 20], [21, 22]]}\n"
    with pytest.raises(InputError, match="outside the workspace") as ei:
        load_world(write(tmp_path, "w.yaml", WORKSPACE + body))
    assert ei.value.field == "obstacles.0.points"
    disk = "obstacles:\n  - {type: disk, center: [11, 5], radius: 2}\n"  # partly inside: fine
    assert len(load_world(write(tmp_path, "d.yaml", WORKSPACE + disk)).obstacles) == 1
    far = "obstacles:\n  - {type: disk, center: [13, 5], radius: 2}\n"
    with pytest.raises(InputError, match="outside") as ei:
        load_world(write(tmp_path, "f.yaml", WORKSPACE + far))
    assert ei.value.field == "obstacles.0.center"


def test_map_server_without_image_says_image(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="image") as ei:
        load_world(write(tmp_path, "m.yaml", "resolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"))
    assert ei.value.field == "image"


@pytest.mark.parametrize("extra, field", [
    ("resolution: .nan\n", "resolution"),
    ("resolution: 1e308\norigin: [1e308, 0, 0]\n", "resolution"),
    ("resolution: 0.1\norigin: [.inf, 0, 0]\n", "origin"),
    ("resolution: 0.1\nimage: \"a\\0b.pgm\"\n", "image"),
])
def test_map_server_nan_and_overflow(tmp_path: Path, extra: str, field: str) -> None:
    (tmp_path / "ok.pgm").write_bytes(b"P5 2 2 255\n" + bytes([255, 0, 255, 255]))
    text = extra if "image" in extra else "image: ok.pgm\n" + extra
    with pytest.raises(InputError) as ei:
        load_world(write(tmp_path, "m.yaml", text))
    assert ei.value.field == field


# --------------------------------------------------------------------------- start and goal


def test_check_start_goal(tmp_path: Path) -> None:
    body = ("obstacles:\n  - {type: polygon, id: A, points: " + SQUARE + "}\n"
            "  - {type: disk, id: D, center: [7, 7], radius: 1}\n"
            "robots:\n  - {start: [0.5, 0.5], goal: [9, 9], radius: 0.2}\n")
    w = load_world(write(tmp_path, "w.yaml", WORKSPACE + body))
    assert check_start_goal(w) == ((0.5, 0.5), (9.0, 9.0))
    assert check_start_goal(w, [5, 5], (9, 1)) == ((5.0, 5.0), (9.0, 1.0))
    cases = [
        (dict(start=(float("nan"), 1)), "--start", "finite"),
        (dict(start=(11, 5)), "--start", "outside the workspace"),
        (dict(goal=(10, 5)), "--goal", "outside the workspace"),
        (dict(goal=(9.9, 5)), "--goal", "boundary"),
        (dict(start=(2, 2)), "--start", "inside obstacle 'A'"),
        (dict(start=(7, 7.5)), "--start", "inside obstacle 'D'"),
        (dict(start=(3.1, 2)), "--start", "radius"),
    ]
    for kwargs, field, match in cases:
        with pytest.raises(InputError, match=match) as ei:
            check_start_goal(w, **kwargs)
        assert ei.value.field == field
    bare = load_world(write(tmp_path, "b.yaml", WORKSPACE))
    with pytest.raises(InputError, match="no start"):
        check_start_goal(bare)
    assert check_start_goal(bare, optional=True) == (None, None)
    covered = load_world(write(tmp_path, "c.yaml", WORKSPACE + "obstacles:\n  - {type: polygon, points: "
                               "[[-1, -1], [11, -1], [11, 11], [-1, 11]]}\n"))
    with pytest.raises(InputError, match="no free space"):
        check_start_goal(covered, optional=True)


def test_check_start_goal_on_grid_maps(tmp_path: Path) -> None:
    full = load_world(write(tmp_path, "full.map", "type octile\nheight 2\nwidth 3\nmap\n@@@\n@@@\n"))
    with pytest.raises(InputError, match="no free cell"):
        check_start_goal(full, optional=True)
    ring = MAPS / "building_ring.map"
    w = load_world(ring, start=(6.5, 15.5))
    check_start_goal(w, (6.5, 15.5), (33.5, 15.5))
    with pytest.raises(InputError, match="blocked cell"):
        check_start_goal(w, (2.5, 15.5), (33.5, 15.5))  # the ring wall
    with pytest.raises(InputError, match="another free component"):
        check_start_goal(w, (0.5, 0.5), (33.5, 15.5))  # outside the ring: load with that start


def test_every_bundled_world_still_loads() -> None:
    for path in sorted(MAPS.rglob("*")):
        if path.suffix in (".yaml", ".geojson", ".map") and "tow" not in path.parts and "trajectory" not in path.parts:
            w = load_world(path)
            assert all(shapely.Polygon(ob.points).is_valid for ob in w.obstacles if ob.type == "polygon")
            assert np.isfinite([w.workspace.xmin, w.workspace.xmax]).all()


def test_json_nan_literals_are_read_and_refused(tmp_path: Path) -> None:
    text = json.dumps({"workspace": {"xmin": 0, "ymin": 0, "xmax": float("nan"), "ymax": 1}})
    assert "NaN" in text
    with pytest.raises(InputError) as ei:
        load_world(write(tmp_path, "w.json", text))
    assert ei.value.field == "workspace.xmax"
