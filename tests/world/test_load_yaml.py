"""The YAML world reader, and what every format shares (missing file, bare image)."""

from __future__ import annotations

from pathlib import Path

import pytest
from world_files import ROS, WORKSPACE, write

from topocli.errors import InputError
from topocli.world.load import load_world
from topocli.world.model import DiskObstacle, PolygonObstacle


def test_yaml_world_good(tmp_path: Path) -> None:
    p = write(tmp_path, "w.yaml", WORKSPACE + """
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
    p = write(tmp_path, "w.yaml", WORKSPACE + "obstacles:\n  - {type: disk, center: [1, 1], radius: 1, colour: red}\n")
    with pytest.raises(InputError) as ei:
        load_world(p)
    assert ei.value.field == "obstacles.0.colour"
    assert ei.value.file == str(p)
    assert "colour" in str(ei.value)


def test_yaml_unknown_top_level_field(tmp_path: Path) -> None:
    p = write(tmp_path, "w.yaml", WORKSPACE + "obstacle: []\n")
    with pytest.raises(InputError) as ei:
        load_world(p)
    assert ei.value.field == "obstacle"


def test_yaml_negative_radius_names_the_dotted_path(tmp_path: Path) -> None:
    p = write(tmp_path, "w.yaml", WORKSPACE + """obstacles:
  - {type: polygon, points: [[1, 1], [2, 1], [2, 2]]}
  - {type: disk, center: [5, 5], radius: 1}
  - {type: disk, center: [7, 5], radius: -1}
""")
    with pytest.raises(InputError) as ei:
        load_world(p)
    assert ei.value.field == "obstacles.2.radius"  # no discriminator tag in the path
    assert ei.value.hint


def test_yaml_syntax_error_and_non_mapping(tmp_path: Path) -> None:
    p = write(tmp_path, "w.yaml", "workspace: {xmin: 0, ymin: 0\n")
    with pytest.raises(InputError, match="YAML syntax error at line"):
        load_world(p)
    with pytest.raises(InputError, match="mapping"):
        load_world(write(tmp_path, "l.yaml", "- 1\n- 2\n"))
    with pytest.raises(InputError, match="empty"):
        load_world(write(tmp_path, "e.yaml", ""))


def test_yaml_self_intersecting_polygon_refused(tmp_path: Path) -> None:
    p = write(tmp_path, "w.yaml", WORKSPACE + "obstacles:\n  - {type: polygon, points: [[1,1],[2,1],[1,2],[2,2]]}\n")
    with pytest.raises(InputError) as ei:
        load_world(p)
    assert ei.value.field == "obstacles.0.points"


def test_missing_file_and_bare_image() -> None:
    with pytest.raises(InputError, match="not found"):
        load_world(Path("/nonexistent/world.yaml"))
    with pytest.raises(InputError, match="map_server YAML"):
        load_world(ROS / "lse_arena.pgm")
