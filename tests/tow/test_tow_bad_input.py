"""`tow ground|aerial` on bad scenes and options: exit 2 naming the field, nothing written; runs
that would not end: a step budget ending in ``truncated``. One test per class of defect."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
from tow_cli_helpers import MAPS, run
import yaml


def _scene(tmp_path: Path, name: str, edit) -> Path:  # noqa: ANN001
    data = yaml.safe_load((MAPS / name).read_text())
    edit(data)
    path = tmp_path / f"edited_{name}"
    path.write_text(yaml.safe_dump(data))
    return path


def _put(data: dict, path: tuple, value: object) -> None:
    node = data
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value


def _bad(app, tmp_path: Path, *args, field: str) -> None:  # noqa: ANN001
    out = tmp_path / "run"
    r = run(app, *args, "--out", out, "--no-plot")
    assert r.exit_code == 2, r.output
    assert field in r.output and "Traceback" not in r.output
    assert not out.exists()


def test_bow_tie_obstacle_is_refused(app, tmp_path):
    # Before: cut to one triangle by buffer(0), the plan was ok with collision_free true.
    def bow_tie(d):
        d["obstacles"][0]["points"] = [[2.0, -1.0], [3.0, 1.2], [3.0, -1.0], [2.0, 1.2]]

    scene = _scene(tmp_path, "plan_obstacles.yaml", bow_tie)
    _bad(app, tmp_path, "tow", "ground", scene, field="obstacles.0.points")
    out = tmp_path / "run"
    assert "crosses itself" in run(app, "tow", "ground", scene, "--out", out).output


@pytest.mark.parametrize("path,value", [
    (("payload", "pose", 0), float("nan")), (("payload", "supports", 1, 0), float("inf")),
    (("robots", 0, "anchor", 1), float("nan")), (("robots", 0, "cable_length"), float("inf")),
    (("goal", "pose", 2), float("nan")), (("obstacles", 1, "center", 0), float("-inf")),
    (("obstacles", 0, "points", 2, 1), float("nan")), (("payload", "mass"), float("inf")),
])
def test_non_finite_ground_scene_values_are_refused(app, tmp_path, path, value):
    scene = _scene(tmp_path, "plan_obstacles.yaml", lambda d: _put(d, path, value))
    _bad(app, tmp_path, "tow", "ground", scene, field=".".join(str(p) for p in path[:2]))


@pytest.mark.parametrize("name,path", [("aerial_n2.yaml", ("robots", 1, 0)),
                                       ("aerial_n3_pose.yaml", ("pose", 3)),
                                       ("aerial_n2_path.yaml", ("path", 0, 1))])
def test_non_finite_aerial_robots_and_poses_are_refused(app, tmp_path, name, path):
    _bad(app, tmp_path, "tow", "aerial", _scene(tmp_path, name, lambda d: _put(d, path, float("nan"))),
         field=path[0])


@pytest.mark.parametrize("option,value", [("--goal", "nan,2,0"), ("--goal", "1,inf,0"), ("--dt", "nan"),
                                          ("--tolerance", "inf"), ("--max-steps", "0")])
def test_non_finite_or_bad_ground_options_are_refused(app, tmp_path, option, value):
    _bad(app, tmp_path, "tow", "ground", MAPS / "plan_obstacles.yaml", option, value, field=option)


def test_a_tiny_time_step_ends_truncated_with_a_note(app, tmp_path):
    # Before: --dt 1e-7 ran for minutes (and allocated the whole robot trajectory) with no output.
    out = tmp_path / "run"
    r = run(app, "tow", "ground", MAPS / "one_robot_line.yaml", "--dt", "1e-7", "--max-steps", "300",
            "--out", out, "--no-plot")
    res = json.loads((out / "plan.json").read_text())
    assert res["status"] == "truncated" and res["reason"] == "step_budget", r.output
    assert res["steps"] == 300 and any("--max-steps" in n for n in res["notes"])
    assert res["verification"]["passed"]  # the steps that ran are still checked


def test_a_far_goal_ends_truncated_not_unbounded(app, tmp_path):
    out = tmp_path / "run"
    r = run(app, "tow", "ground", MAPS / "one_robot_line.yaml", "--goal", "1e6,0,0", "--max-steps", "400",
            "--out", out, "--no-plot")
    res = json.loads((out / "plan.json").read_text())
    assert res["status"] == "truncated" and res["reason"] == "step_budget", r.output
    assert res["mode"] == "plan" and res["steps"] <= 400


def test_the_default_step_budget_is_finite_and_raisable():
    from topocli.tow.ground_model import GroundRequest, GroundScene
    from topocli.tow.scene import load_scene
    from topocli.tow.solve import solve_ground

    sc = load_scene(MAPS / "one_robot_line.yaml", GroundScene)
    assert sc.simulation.max_steps == 20_000
    full = solve_ground(sc)
    assert full.status == "ok" and full.steps < 20_000
    cut = solve_ground(sc, GroundRequest(max_steps=full.steps - 1))
    assert cut.status == "truncated" and cut.steps == full.steps - 1
    assert solve_ground(sc, GroundRequest(max_steps=full.steps)).status == "ok"


def test_obstacles_are_used_as_given():
    # A concave polygon keeps its notch: collision checks see the polygon of the file.
    from topocli.tow.ground_model import GroundScene
    from topocli.tow.planning import obstacle_shapes

    data = yaml.safe_load((MAPS / "plan_obstacles.yaml").read_text())
    u = [[2.0, -1.0], [3.0, -1.0], [3.0, 1.2], [2.8, 1.2], [2.8, -0.5], [2.2, -0.5], [2.2, 1.2], [2.0, 1.2]]
    data["obstacles"][0]["points"] = u
    shape = obstacle_shapes(GroundScene.model_validate(data))[0]
    area = 0.5 * abs(sum(a[0] * b[1] - b[0] * a[1] for a, b in zip(u, u[1:] + u[:1])))
    assert math.isclose(shape.area, area) and len(shape.exterior.coords) == len(u) + 1
