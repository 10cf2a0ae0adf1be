"""The core CLI end to end: run folders, goldens, exit codes, schemas."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
GOLDEN = ROOT / "tests" / "golden"


def run(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "topocli", *map(str, args)], capture_output=True,
                          text=True, cwd=cwd or ROOT)


def close(a, b, tol=1e-6, where="$"):
    if isinstance(a, float) or isinstance(b, float):
        assert a == pytest.approx(b, abs=tol), where
    elif isinstance(a, dict):
        assert a.keys() == b.keys(), where
        for k in a:
            close(a[k], b[k], tol, f"{where}.{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b)):
            close(x, y, tol, f"{where}[{i}]")
    else:
        assert a == b, where


def assert_same_classes(plan, expected, tol=1e-6):
    """What a class search defines: the set of classes with their costs (within ``tol``), the
    verification of each, and everything else of the plan but the search's incidental counters,
    the order of classes tied in cost and the paths chosen among equal-cost ones."""
    def key(c):
        return (round(c["cost"] / tol), c["h_text"], tuple(c["H"]))

    got, want = sorted(plan["classes"], key=key), sorted(expected["classes"], key=key)
    assert [c["cost"] for c in plan["classes"]] == sorted(c["cost"] for c in plan["classes"])
    assert len(got) == len(want)
    for a, b in zip(got, want):
        assert a["cost"] == pytest.approx(b["cost"], abs=tol)
        assert (a["h_text"], a["H"], a["h"]) == (b["h_text"], b["H"], b["h"])
        assert a["verification"]["ok"] and b["verification"]["ok"]
    rest = {k: v for k, v in plan.items() if k not in ("classes", "stats", "verification")}
    close(rest, {k: v for k, v in expected.items() if k not in ("classes", "stats", "verification")}, tol)
    assert plan["verification"]["checked"] == len(want)


@pytest.mark.parametrize("world,args,golden", [
    ("maps/two_blocks.yaml", ["-k", "4"], "two_blocks_k4.json"),
    ("maps/fig2_3.yaml", ["-k", "3", "--invariant", "homology"], "fig2_3_homology_k3.json"),
])
def test_classes_golden(tmp_path, world, args, golden):
    out = tmp_path / "run"
    r = run("classes", world, *args, "--out", out)
    assert r.returncode == 0, r.stderr
    assert {"plan.json", "manifest.json", "plot.png", "inputs"} <= {p.name for p in out.iterdir()}
    plan = json.loads((out / "plan.json").read_text())
    assert plan["schema"] == "topocli.classes/1" and plan["verification"]["passed"]
    expected = json.loads((GOLDEN / golden).read_text())
    assert_same_classes(plan, expected)
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["outcome"] == {"status": "ok", "exit_code": 0}
    assert manifest["inputs"][0]["sha256"] and manifest["packages"]["shapely"]


def test_plan_is_byte_identical_across_runs(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    assert run("classes", "maps/fig2_2.yaml", "-k", "3", "--out", a).returncode == 0
    assert run("classes", "maps/fig2_2.yaml", "-k", "3", "--out", b).returncode == 0
    assert (a / "plan.json").read_bytes() == (b / "plan.json").read_bytes()


def test_default_run_folder_layout_and_json_stdout(tmp_path):
    world = ROOT / "maps" / "single_obstacle.yaml"
    r = run("classes", world, "-k", "2", "--json", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    assert [c["h_text"] for c in data["classes"]] == ["r1+", "e"]
    folders = list((tmp_path / "runs" / "classes").iterdir())
    assert len(folders) == 1 and not folders[0].name.startswith(".tmp")
    assert (folders[0] / "plan.json").is_file()


def test_out_folder_is_never_overwritten(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    (out / "mine.txt").write_text("precious")
    r = run("classes", "maps/two_blocks.yaml", "--out", out)
    assert r.returncode == 2 and "--out" in r.stderr
    assert (out / "mine.txt").read_text() == "precious" and len(list(out.iterdir())) == 1


@pytest.mark.parametrize("args,needle", [
    (["--start", "3.5,3.5"], "inside an obstacle"),
    (["--start", "30,3"], "outside the workspace"),
    (["--start", "abc"], "--start"),
    (["--class", "r9+"], "beyond r2"),
    (["--invariant", "knot"], "--invariant"),
])
def test_bad_input_exits_2_with_one_message_and_no_folder(tmp_path, args, needle):
    out = tmp_path / "run"
    r = run("classes", "maps/two_blocks.yaml", *args, "--out", out)
    assert r.returncode == 2, r.stderr
    assert needle in r.stderr and "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1
    assert not out.exists()
    assert not any(p.name.startswith(".tmp") for p in tmp_path.iterdir())


def test_bad_world_file_names_file_and_field(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("workspace: {xmin: 0, ymin: 0, xmax: 1, ymax: 1}\nobstacles:\n  - {type: disk, center: [0.5, 0.5], radius: -1}\n")
    r = run("validate", bad)
    assert r.returncode == 2 and "bad.yaml" in r.stderr and "obstacles.0.radius" in r.stderr
    unknown = tmp_path / "unknown.yaml"
    unknown.write_text("workspace: {xmin: 0, ymin: 0, xmax: 1, ymax: 1}\nobstacels: []\n")
    r = run("classes", unknown, "--start", "0.1,0.1", "--goal", "0.9,0.9")
    assert r.returncode == 2 and "obstacels" in r.stderr


def test_infeasible_class_exits_3_and_is_written(tmp_path):
    out = tmp_path / "run"
    r = run("classes", "maps/single_obstacle.yaml", "--class", "r1+ r1+", "--no-repeat", "--out", out)
    assert r.returncode == 3, r.stderr
    plan = json.loads((out / "plan.json").read_text())
    assert plan["status"] == "infeasible" and plan["classes"] == []


def test_signature_command(tmp_path):
    path = tmp_path / "p.json"
    path.write_text(json.dumps([[1, 1], [3.8, 6], [9, 9]]))
    r = run("signature", "maps/two_blocks.yaml", "--path", path, "--json")
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    assert data["h"] == [1, 2] and data["H"] == [1, 1] and data["closed"] is False
    loop = tmp_path / "loop.geojson"
    loop.write_text(json.dumps({"type": "LineString", "coordinates": [[2, 2], [5, 2], [5, 5], [2, 5], [2, 2]]}))
    r = run("signature", "maps/two_blocks.yaml", "--path", loop)
    assert r.returncode == 0 and "H = [-1, 0]" in r.stdout and "closed = true" in r.stdout


def test_validate_summarises_a_real_map():
    r = run("validate", "maps/real/ros/willow-full.yaml")
    assert r.returncode == 0, r.stderr
    assert "holes with reference points" in r.stdout and "584 x 526" in r.stdout


def test_committed_schemas_match_the_models(tmp_path):
    r = run("schema", "--out", tmp_path)
    assert r.returncode == 0, r.stderr
    fresh = {p.name: p.read_text() for p in tmp_path.glob("*.json")}
    committed = {p.name: p.read_text() for p in (ROOT / "schemas").glob("*.json")}
    assert fresh.keys() == committed.keys(), "run `make schemas` and commit schemas/"
    for name in fresh:
        assert fresh[name] == committed[name], f"schemas/{name} drifted: run `make schemas`"
