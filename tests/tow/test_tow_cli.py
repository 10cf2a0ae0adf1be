"""`topocli tow ground|aerial`: run folders, --json, exit codes, bad scenes, schemas."""

from __future__ import annotations

import json

import pytest
from tow_cli_helpers import MAPS, run

from topocli.commands import tow


def test_ground_run_folder(app, tmp_path):
    out = tmp_path / "run"
    r = run(app, "tow", "ground", MAPS / "one_robot_line.yaml", "--out", out)
    assert r.exit_code == 0, r.output
    for f in ("plan.json", "manifest.json", "plot.png", "phi.png", "inputs/one_robot_line.yaml"):
        assert (out / f).is_file(), f
    res = json.loads((out / "plan.json").read_text())
    assert res["schema"] == "topocli.tow-ground/1" and res["status"] == "ok"
    assert res["verification"]["passed"] is True
    assert abs(res["final"]["phi"][0]) < 1e-2
    man = json.loads((out / "manifest.json").read_text())
    assert man["outcome"] == {"status": "ok", "exit_code": 0}


def test_ground_goal_json(app, tmp_path):
    r = run(app, "tow", "ground", MAPS / "plan_obstacles.yaml", "--goal", "6,2.5,1.5708",
            "--out", tmp_path / "p", "--json", "--no-plot")
    assert r.exit_code == 0, r.output
    res = json.loads(r.stdout)
    assert res["mode"] == "plan" and res["plan"]["final_error_xy"] <= 0.05


def test_unreachable_tolerance_is_truncated_with_folder(app, tmp_path):
    out = tmp_path / "p"
    scene = tmp_path / "strict.yaml"
    scene.write_text("payload:\n  supports: [[0.3,0],[-0.2,0.2],[-0.2,-0.2]]\nrobots:\n"
                     "  - {anchor: [0.3, 0], cable_length: 0.5}\nsimulation: {dt: 0.1}\n"
                     "goal: {pose: [2, 1, 0.5], tolerance_theta: 1.0e-12}\n")
    r = run(app, "tow", "ground", scene, "--out", out, "--no-plot")
    assert r.exit_code == 3, r.output  # truncated: no complete answer
    res = json.loads((out / "plan.json").read_text())
    assert res["status"] == "truncated" and res["reason"] == "not_converged"


def test_aerial_fig56(app, tmp_path):
    out = tmp_path / "a"
    r = run(app, "tow", "aerial", MAPS / "aerial_fig56.yaml", "--out", out)
    assert r.exit_code == 0, r.output
    assert (out / "coupler.png").is_file() and (out / "plot.png").is_file()
    res = json.loads((out / "plan.json").read_text())
    assert res["schema"] == "topocli.tow-aerial/1"
    assert res["equilibrium_counts"]["stable"] == 6 and res["equilibrium_counts"]["unstable"] == 6


@pytest.mark.parametrize("name", ["aerial_n1.yaml", "aerial_n2_path.yaml", "aerial_n3_pose.yaml"])
def test_aerial_examples_ok(app, tmp_path, name):
    r = run(app, "tow", "aerial", MAPS / name, "--out", tmp_path / "a", "--no-plot")
    assert r.exit_code == 0, r.output


BAD = {
    "unknown field": ("ground", "payload:\n  supports: [[0.3,0],[-0.2,0.2],[-0.2,-0.2]]\n  colour: red\n"
                      "robots:\n  - {anchor: [0.3, 0], cable_length: 1}\n", "payload.colour"),
    "collinear": ("ground", "payload:\n  supports: [[0,0],[1,0],[2,0]]\nrobots:\n  - {anchor: [0.3, 0], "
                  "cable_length: 1}\n", "collinear"),
    "short cable": ("ground", "payload:\n  supports: [[0.3,0],[-0.2,0.2],[-0.2,-0.2]]\nrobots:\n  - {anchor: "
                    "[0.3, 0], cable_length: 0.5, start: [2, 0]}\n", "shorter than the distance"),
    "robot inside": ("ground", "payload:\n  supports: [[0.3,0],[-0.2,0.2],[-0.2,-0.2]]\nrobots:\n  - {anchor: "
                     "[0.3, 0], cable_length: 1, start: [0.0, 0.05]}\n", "would have to push"),
    "push": ("aerial", "n: 1\ncable_length: 1\npose: [0, 0, 0.5]\n", "pushing"),
    "too far": ("aerial", "n: 2\ncable_length: 0.4\nrobots: [[0, 0], [5, 0]]\n", "anchor distance"),
    "no motion": ("ground", "payload:\n  supports: [[0.3,0],[-0.2,0.2],[-0.2,-0.2]]\nrobots:\n  - {anchor: "
                  "[0.3, 0], cable_length: 1}\n", "no robot has a motion"),
    "bad yaml": ("ground", "payload: [1, 2\n", "not valid YAML"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_scene_exit_2_nothing_written(app, tmp_path, case):
    cmd, text, words = BAD[case]
    f = tmp_path / "scene.yaml"
    f.write_text(text)
    out = tmp_path / "run"
    r = run(app, "tow", cmd, f, "--out", out)
    assert r.exit_code == 2, r.output
    assert words in r.output
    assert "scene.yaml" in r.output
    assert not out.exists()


def test_bad_goal_option(app, tmp_path):
    r = run(app, "tow", "ground", MAPS / "plan_obstacles.yaml", "--goal", "1,2", "--out", tmp_path / "x")
    assert r.exit_code == 2 and "--goal" in r.output
    assert not (tmp_path / "x").exists()


def test_schemas_cover_scenes_and_results():
    s = tow.schemas()
    assert set(s) == {"tow-ground-scene", "tow-ground-result", "tow-aerial-scene", "tow-aerial-result"}
    for model in s.values():
        js = model.model_json_schema()
        assert js["type"] == "object"
    assert s["tow-ground-scene"].model_json_schema()["additionalProperties"] is False


def test_registered_in_the_topocli_app(tmp_path):
    from topocli.cli import app as real_app

    r = run(real_app, "tow", "aerial", MAPS / "aerial_n2.yaml", "--out", tmp_path / "r", "--no-plot")
    assert r.exit_code == 0, r.output
    assert json.loads((tmp_path / "r" / "plan.json").read_text())["direct"]["relaxation_tight"]
