"""Tests of the world readers (topocli.world.load) on small hand-made files and on maps/real/."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
import shapely
from PIL import Image

from topocli.errors import InputError
from topocli.world.load import load_path, load_world
from topocli.world.model import DiskObstacle, PolygonObstacle, World

REAL = Path(__file__).resolve().parent.parent / "maps" / "real"
ROS = REAL / "ros"
MOVINGAI = REAL / "movingai"


def _write(tmp_path: Path, name: str, text: str) -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def _geojson(tmp_path: Path, features: list[dict], name: str = "w.geojson", **top) -> Path:
    p = tmp_path / name
    p.write_text(json.dumps({"type": "FeatureCollection", "features": features, **top}))
    return p


def _feat(geom_type: str, coords, **props) -> dict:
    return {"type": "Feature", "geometry": {"type": geom_type, "coordinates": coords}, "properties": props}


def _blocked_at(world: World, x: float, y: float) -> bool:
    r = world.raster
    assert r is not None
    col = int(np.floor((x - r.origin[0]) / r.resolution))
    row = int(np.floor((y - r.origin[1]) / r.resolution))
    return bool(r.occupied[row, col])


def _note_counts(world: World) -> tuple[int, int]:
    text = "\n".join(world.notes)
    holes = re.search(r"holes: (\d+)", text)
    ignored = re.search(r"ignored: (\d+)", text)
    assert holes and ignored, world.notes
    return int(holes.group(1)), int(ignored.group(1))


WORKSPACE = "workspace: {xmin: 0, ymin: 0, xmax: 10, ymax: 10}\n"


# --------------------------------------------------------------------------- YAML


def test_yaml_world_good(tmp_path: Path) -> None:
    p = _write(tmp_path, "w.yaml", WORKSPACE + """
name: demo
obstacles:
  - {type: polygon, id: A, kind: red, points: [[1, 1], [3, 1], [3, 3], [1, 3]]}
  - {type: disk, center: [6, 6], radius: 1.5}
robots:
  - {id: r1, start: [0.5, 0.5], goal: [9, 9], radius: 0.2}
ray_direction: [3, 4]
grid: {resolution: 0.25, connectivity: 4}
""")
    w = load_world(p)
    assert w.name == "demo"
    assert isinstance(w.obstacles[0], PolygonObstacle) and w.obstacles[0].kind == "red"
    assert isinstance(w.obstacles[1], DiskObstacle) and w.obstacles[1].id == "O2"
    assert w.robots[0].goal == (9.0, 9.0)
    assert w.ray_direction == pytest.approx((0.6, 0.8))
    assert w.grid.connectivity == 4 and w.grid.resolution == 0.25
    assert w.raster is None


def test_yaml_unknown_field(tmp_path: Path) -> None:
    p = _write(tmp_path, "w.yaml", WORKSPACE + "obstacles:\n  - {type: disk, center: [1, 1], radius: 1, colour: red}\n")
    with pytest.raises(InputError) as ei:
        load_world(p)
    assert ei.value.field == "obstacles.0.colour"
    assert ei.value.file == str(p)
    assert "colour" in str(ei.value)


def test_yaml_unknown_top_level_field(tmp_path: Path) -> None:
    p = _write(tmp_path, "w.yaml", WORKSPACE + "obstacle: []\n")
    with pytest.raises(InputError) as ei:
        load_world(p)
    assert ei.value.field == "obstacle"


def test_yaml_negative_radius_names_the_dotted_path(tmp_path: Path) -> None:
    p = _write(tmp_path, "w.yaml", WORKSPACE + """obstacles:
  - {type: polygon, points: [[1, 1], [2, 1], [2, 2]]}
  - {type: disk, center: [5, 5], radius: 1}
  - {type: disk, center: [7, 5], radius: -1}
""")
    with pytest.raises(InputError) as ei:
        load_world(p)
    assert ei.value.field == "obstacles.2.radius"  # no discriminator tag in the path
    assert ei.value.hint


def test_yaml_syntax_error_and_non_mapping(tmp_path: Path) -> None:
    p = _write(tmp_path, "w.yaml", "workspace: {xmin: 0, ymin: 0\n")
    with pytest.raises(InputError, match="YAML syntax error at line"):
        load_world(p)
    with pytest.raises(InputError, match="mapping"):
        load_world(_write(tmp_path, "l.yaml", "- 1\n- 2\n"))
    with pytest.raises(InputError, match="empty"):
        load_world(_write(tmp_path, "e.yaml", ""))


def test_yaml_self_intersecting_polygon_refused(tmp_path: Path) -> None:
    p = _write(tmp_path, "w.yaml", WORKSPACE + "obstacles:\n  - {type: polygon, points: [[1,1],[2,1],[1,2],[2,2]]}\n")
    with pytest.raises(InputError) as ei:
        load_world(p)
    assert ei.value.field == "obstacles.0.points"


def test_missing_file_and_bare_image() -> None:
    with pytest.raises(InputError, match="not found"):
        load_world(Path("/nonexistent/world.yaml"))
    with pytest.raises(InputError, match="map_server YAML"):
        load_world(ROS / "lse_arena.pgm")


# --------------------------------------------------------------------------- GeoJSON

WS = _feat("Polygon", [[[0, 0], [10, 0], [10, 8], [0, 8], [0, 0]]], role="workspace", resolution=0.5)


def test_geojson_orientations_disks_robots_cable(tmp_path: Path) -> None:
    ccw = [[1, 1], [4, 1], [4, 2], [2, 3], [1, 1]]
    cw = ccw[::-1]
    feats = [
        WS,
        _feat("Polygon", [ccw], role="obstacle", id="P", kind="blue"),
        {**_feat("Polygon", [cw], role="obstacle"), "id": "Q"},  # RFC 7946 Feature id member
        _feat("Point", [7, 6], role="obstacle", radius=0.5, ref_point=[7, 6.2]),
        _feat("Point", [0.5, 0.5], role="start", robot="b", radius=0.3),
        _feat("Point", [9, 7], role="goal", robot="a"),
        _feat("Point", [9.5, 0.5], role="goal", robot="b"),
        _feat("Point", [0.5, 7], role="start", robot="a"),
        _feat("LineString", [[0, 4], [5, 4], [10, 4]], role="cable"),
    ]
    w = load_world(_geojson(tmp_path, feats, ray_direction=[1, 0], name="g"))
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
    feats = [WS, _feat("Point", [1, 1], role="start"), _feat("Point", [2, 2], role="goal")]
    w = load_world(_geojson(tmp_path, feats, name="w.json"))
    assert len(w.robots) == 1 and w.robots[0].start == (1.0, 1.0) and w.robots[0].goal == (2.0, 2.0)


def test_geojson_missing_workspace(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="no workspace") as ei:
        load_world(_geojson(tmp_path, [_feat("Point", [1, 1], role="obstacle", radius=1)]))
    assert ei.value.hint and "workspace" in ei.value.hint


@pytest.mark.parametrize("ring, match", [
    ([[0, 0], [10, 0], [12, 8], [0, 8], [0, 0]], "axis-aligned rectangle"),
    ([[0, 0], [10, 0], [10, 8], [0, 8]], "not closed"),
])
def test_geojson_bad_workspace(tmp_path: Path, ring, match) -> None:
    with pytest.raises(InputError, match=match):
        load_world(_geojson(tmp_path, [_feat("Polygon", [ring], role="workspace")]))


def test_geojson_errors_name_the_feature(tmp_path: Path) -> None:
    with pytest.raises(InputError) as ei:
        load_world(_geojson(tmp_path, [WS, _feat("Point", [1, 1], role="obstacle")]))
    assert ei.value.field == "features.1.properties.radius"
    with pytest.raises(InputError) as ei:
        load_world(_geojson(tmp_path, [WS, _feat("Point", [1, 1], role="obstacle", radius=-2)]))
    assert ei.value.field == "features.1.properties.radius"
    with pytest.raises(InputError) as ei:
        load_world(_geojson(tmp_path, [WS, _feat("Point", [1, 1], role="tree")]))
    assert ei.value.field == "features.1.properties.role"
    with pytest.raises(InputError) as ei:
        load_world(_geojson(tmp_path, [WS, _feat("Point", [1, 1], role="start"),
                                       _feat("Point", [2, 1], role="start")]))
    assert "second start" in str(ei.value)
    with pytest.raises(InputError) as ei:
        load_world(_geojson(tmp_path, [WS], connectivity=6))
    assert ei.value.field == "connectivity"
    with pytest.raises(InputError) as ei:
        load_world(_geojson(tmp_path, [WS], properties={"ray_direction": [0, 0]}))
    assert ei.value.field == "properties.ray_direction"


# --------------------------------------------------------------------------- map_server


def _image_occupied_pixel(pgm: Path) -> tuple[int, int, int]:
    """An occupied pixel (image row, col) whose vertical mirror is free; and the image height."""
    img = np.asarray(Image.open(pgm))
    h = img.shape[0]
    mirror = img[::-1]
    rows, cols = np.nonzero((img == 0) & (mirror >= 254))
    return int(rows[0]), int(cols[0]), h


@pytest.mark.parametrize("name, shape, origin, res, holes", [
    ("lse_arena", (60, 80), (0.0, 0.0), 0.05, 0),
    ("turtlebot3_world", (384, 384), (-10.0, -10.0), 0.05, 9),
    ("willow-full", (526, 584), (0.0, 0.0), 0.1, None),
    ("intel", (848, 888), (0.0, 0.0), 0.05, None),
])
def test_map_server_real(name: str, shape, origin, res, holes) -> None:
    w = load_world(ROS / f"{name}.yaml")
    r = w.raster
    assert r is not None and r.shape == shape and r.origin == origin and r.resolution == res
    assert w.workspace.xmin == origin[0] and w.workspace.ymin == origin[1]
    assert w.workspace.xmax == pytest.approx(origin[0] + shape[1] * res)
    assert w.workspace.ymax == pytest.approx(origin[1] + shape[0] * res)
    assert w.grid.resolution == res and w.grid.connectivity == 8
    n_holes, _ = _note_counts(w)
    assert n_holes == len(w.obstacles)
    if holes is None:
        assert len(w.obstacles) > 10
    else:
        assert len(w.obstacles) == holes
    # The image's row 0 is the top: an occupied pixel lands at the mirrored raster row.
    i, j, h = _image_occupied_pixel(ROS / f"{name}.pgm")
    x = origin[0] + (j + 0.5) * res
    y = origin[1] + (h - i - 0.5) * res
    assert _blocked_at(w, x, y)
    assert not _blocked_at(w, x, origin[1] + (i + 0.5) * res)
    # Every hole's reference point is in a blocked cell inside its own polygon.
    for ob in w.obstacles:
        assert ob.ref_point is not None and _blocked_at(w, *ob.ref_point)
        assert shapely.Polygon(ob.points).contains(shapely.Point(ob.ref_point))
    assert [ob.id for ob in w.obstacles[:3]] == ["H1", "H2", "H3"][: len(w.obstacles[:3])]


def test_map_server_unknown_is_blocked_free_thresh_strict(tmp_path: Path) -> None:
    # 4x1 image: 0 (occupied), 205 (p = 0.19608: unknown under ROS 1's strict comparison),
    # 254 (free), 204 (p = 0.2: unknown; with free_thresh 0.2 still not free, as p < 0.2 fails).
    data = bytes([0, 205, 254, 204])
    (tmp_path / "m.pgm").write_bytes(b"P5\n# c\n4 1\n255\n" + data)
    p = _write(tmp_path, "m.yaml", "image: m.pgm\nresolution: 0.5\norigin: [1, 2, 0]\nnegate: 0\n"
                                   "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
    w = load_world(p)
    assert w.raster.occupied.tolist() == [[True, True, False, True]]
    assert (w.workspace.xmin, w.workspace.ymin, w.workspace.xmax, w.workspace.ymax) == (1, 2, 3, 2.5)
    p2 = _write(tmp_path, "m2.yaml", "image: m.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nnegate: 0\n"
                                    "occupied_thresh: 0.65\nfree_thresh: 0.2\n")
    assert load_world(p2).raster.occupied.tolist() == [[True, False, False, True]]
    p3 = _write(tmp_path, "m3.yaml", "image: m.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nnegate: 1\n")
    assert load_world(p3).raster.occupied.tolist() == [[False, True, True, True]]


def _ring_pgm(tmp_path: Path, ascii_16bit: bool) -> Path:
    """6 wide x 5 high: a 2x2 occupied block whose top-left pixel is (row 1, col 1)."""
    img = np.full((5, 6), 254, dtype=np.int64)
    img[1:3, 1:3] = 0
    img[1, 3] = 0  # makes the hole asymmetric under a vertical flip
    if ascii_16bit:
        vals = img * 257  # 254 -> 65278, scale to 16 bits
        body = "\n".join(" ".join(str(v) for v in row) for row in vals)
        (tmp_path / "r.pgm").write_text(f"P2\n# ascii\n6 5\n65535\n{body}\n")
    else:
        (tmp_path / "r.pgm").write_bytes(b"P5 6 5 255\n" + img.astype(np.uint8).tobytes())
    return _write(tmp_path, "r.yaml", "image: r.pgm\nresolution: 1.0\norigin: [0.0, 0.0, 0.0]\n")


@pytest.mark.parametrize("ascii_16bit", [False, True])
def test_map_server_pgm_variants_and_hole_polygon(tmp_path: Path, ascii_16bit: bool) -> None:
    w = load_world(_ring_pgm(tmp_path, ascii_16bit))
    assert len(w.obstacles) == 1
    hole = w.obstacles[0]
    # image rows 1-2 -> y in [2, 4]; the extra pixel (row 1, col 3) -> cell [3, 4] x [3, 4]
    expected = shapely.union_all([shapely.box(1, 2, 3, 4), shapely.box(3, 3, 4, 4)])
    assert shapely.Polygon(hole.points).equals(expected)
    assert len(hole.points) == 6  # no collinear vertices
    assert hole.ref_point == (2.5, 3.5)  # the cell nearest the centroid (2.3, 3.1)
    assert hole.id == "H1"


def test_map_server_errors(tmp_path: Path) -> None:
    (tmp_path / "ok.pgm").write_bytes(b"P5\n2 2\n255\n" + bytes([0, 254, 254, 254]))
    with pytest.raises(InputError) as ei:
        load_world(_write(tmp_path, "a.yaml", "image: missing.pgm\nresolution: 0.1\n"))
    assert ei.value.field == "image" and "not found" in ei.value.message
    with pytest.raises(InputError) as ei:
        load_world(_write(tmp_path, "b.yaml", "image: ok.pgm\nresolution: 0.1\norigin: [0, 0, 0.5]\n"))
    assert ei.value.field == "origin.2" and "yaw" in ei.value.message
    with pytest.raises(InputError) as ei:
        load_world(_write(tmp_path, "c.yaml", "image: ok.pgm\n"))
    assert ei.value.field == "resolution"
    (tmp_path / "bad.pgm").write_bytes(b"P5\nxx 2\n255\n")
    with pytest.raises(InputError) as ei:
        load_world(_write(tmp_path, "d.yaml", "image: bad.pgm\nresolution: 0.1\n"))
    assert ei.value.field == "header" and ei.value.file.endswith("bad.pgm")
    (tmp_path / "short.pgm").write_bytes(b"P5\n4 4\n255\n" + bytes(3))
    with pytest.raises(InputError, match="truncated"):
        load_world(_write(tmp_path, "e.yaml", "image: short.pgm\nresolution: 0.1\n"))
    (tmp_path / "junk.png").write_bytes(b"not an image at all")
    with pytest.raises(InputError, match="cannot read the image"):
        load_world(_write(tmp_path, "f.yaml", "image: junk.png\nresolution: 0.1\n"))
    with pytest.raises(InputError) as ei:
        load_world(_write(tmp_path, "g.yaml", "image: ok.pgm\nresolution: 0.1\nmode: fancy\n"))
    assert ei.value.field == "mode"
    w = load_world(_write(tmp_path, "h.yaml", "image: ok.pgm\nresolution: 0.1\nextra_key: 1\n"))
    assert w.notes[-1] == "unused map_server fields: extra_key"


# --------------------------------------------------------------------------- MovingAI

L_MAP = """type octile
height 6
width 7
map
.......
.@@@...
.@.....
.......
.....T.
.......
"""


def test_movingai_cell_centres_and_hole(tmp_path: Path) -> None:
    w = load_world(_write(tmp_path, "l.map", L_MAP))
    assert (w.workspace.xmax, w.workspace.ymax) == (7.0, 6.0)
    assert w.raster.origin == (0.0, 0.0) and w.raster.resolution == 1.0
    # cell (col, row) has its centre at (col + 0.5, height - row - 0.5)
    for col, row in [(1, 1), (2, 1), (3, 1), (1, 2), (5, 4)]:
        assert _blocked_at(w, col + 0.5, 6 - row - 0.5)
    assert not _blocked_at(w, 1.5, 1.5)  # (col 1, row 4) is free; a wrong flip would block it
    (hole,) = w.obstacles  # the single T cell is below the default 4-cell minimum
    expected = shapely.union_all([shapely.box(1, 4, 4, 5), shapely.box(1, 3, 2, 4)])
    assert shapely.Polygon(hole.points).equals(expected)
    # cell centres (1.5,4.5) (2.5,4.5) (3.5,4.5) (1.5,3.5): centroid (2.25, 4.25)
    assert hole.ref_point == (2.5, 4.5)
    assert _note_counts(w) == (1, 1)
    w0 = load_world(_write(tmp_path, "l.map", L_MAP), min_obstacle_area=0.0)
    assert len(w0.obstacles) == 2 and _note_counts(w0) == (2, 0)


def test_movingai_hole_order_is_bottom_up(tmp_path: Path) -> None:
    w = load_world(_write(tmp_path, "l.map", L_MAP), min_obstacle_area=0.0)
    # Raster row 0 is the bottom; the T cell (y = 1.5) comes before the L (lowest y = 3.5).
    assert [ob.ref_point for ob in w.obstacles] == [(5.5, 1.5), (2.5, 4.5)]
    assert [ob.id for ob in w.obstacles] == ["H1", "H2"]


def test_movingai_real_maps() -> None:
    maze = load_world(MOVINGAI / "maze-32-32-2.map")
    assert maze.raster.shape == (32, 32) and maze.obstacles == []
    rnd = load_world(MOVINGAI / "random-32-32-20.map")
    n_holes, n_ignored = _note_counts(rnd)
    assert n_holes == len(rnd.obstacles) >= 10 and n_ignored > 0
    rnd0 = load_world(MOVINGAI / "random-32-32-20.map", min_obstacle_area=0)
    assert _note_counts(rnd0) == (n_holes + n_ignored, 0)
    big = load_world(MOVINGAI / "random-32-32-20.map", min_obstacle_area=1e6)
    assert big.obstacles == [] and _note_counts(big) == (0, n_holes + n_ignored)
    # The text's first row (top) is row 31 of the raster.
    text = (MOVINGAI / "random-32-32-20.map").read_text().splitlines()[4:]
    top = [c in "@OTW" for c in text[0]]
    assert rnd.raster.occupied[31].tolist() == top
    assert rnd.raster.occupied[0].tolist() == [c in "@OTW" for c in text[31]]
    for f in ("room-64-64-8", "arena", "den312d"):
        assert len(load_world(MOVINGAI / f"{f}.map").obstacles) > 0


def test_hole_polygons_match_shapely_union() -> None:
    from scipy import ndimage

    w = load_world(MOVINGAI / "random-32-32-20.map", min_obstacle_area=0)
    labels, _ = ndimage.label(w.raster.occupied, structure=np.ones((3, 3)))
    for ob in w.obstacles:
        lab = labels[int(ob.ref_point[1]), int(ob.ref_point[0])]
        rows, cols = np.nonzero(labels == lab)
        union = shapely.union_all(shapely.box(cols, rows, cols + 1, rows + 1))
        parts = list(getattr(union, "geoms", [union]))
        largest = max(parts, key=lambda g: g.area)
        areas = sorted(g.area for g in parts)
        if len(areas) > 1 and areas[-1] == areas[-2]:
            continue  # a tie: either part is right
        assert shapely.Polygon(ob.points).equals(shapely.Polygon(largest.exterior))


@pytest.mark.parametrize("text, field", [
    ("type octile\nheight 2\nwidth 2\nmap\n..\n", "map"),
    ("type octile\nheight 2\nwidth 2\nmap\n..\n...\n", "map.row 1"),
    ("type octile\nheight 1\nwidth 2\nmap\n.x\n", "map.row 0"),
    ("type octile\nwidth 2\nmap\n..\n", "height"),
    ("type hex\nheight 1\nwidth 1\nmap\n.\n", "type"),
    ("type octile\nheight 1\nwidth 1\n.\n", "line 4"),
    ("type octile\nheight 1\nwidth 1\n", "header"),
])
def test_movingai_errors(tmp_path: Path, text: str, field: str) -> None:
    with pytest.raises(InputError) as ei:
        load_world(_write(tmp_path, "bad.map", text))
    assert ei.value.field == field and ei.value.file.endswith("bad.map")


# --------------------------------------------------------------------------- load_path


def test_load_path_formats(tmp_path: Path) -> None:
    pts = [[0, 0], [1, 2.5], [3, 1]]
    expected = [(0.0, 0.0), (1.0, 2.5), (3.0, 1.0)]
    line = {"type": "LineString", "coordinates": pts}
    feature = {"type": "Feature", "geometry": line, "properties": {}}
    point = {"type": "Feature", "geometry": {"type": "Point", "coordinates": [0, 0]}, "properties": {}}
    coll = {"type": "FeatureCollection", "features": [point, feature]}
    for i, data in enumerate([pts, line, feature, coll]):
        assert load_path(_write(tmp_path, f"p{i}.json", json.dumps(data))) == expected


@pytest.mark.parametrize("data, match", [
    ({"type": "FeatureCollection", "features": []}, "exactly one LineString"),
    ({"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {},
      "geometry": {"type": "LineString", "coordinates": [[0, 0], [1, 1]]}}] * 2}, "exactly one LineString"),
    ({"type": "Point", "coordinates": [0, 0]}, "unsupported"),
    ({"type": "Feature", "geometry": {"type": "Polygon", "coordinates": []}}, "not a LineString"),
    ([[0, 0]], "at least 2"),
    ([[0, 0], [1, "a"]], "position"),
    ([[0, 0], [1]], "position"),
    (3, "not a path"),
])
def test_load_path_errors(tmp_path: Path, data, match: str) -> None:
    with pytest.raises(InputError, match=match):
        load_path(_write(tmp_path, "p.json", json.dumps(data)))


def test_load_path_not_json(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="JSON syntax error"):
        load_path(_write(tmp_path, "p.json", "[[0, 0], [1, 1]"))
