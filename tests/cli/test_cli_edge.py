"""The CLI edge: status and exit codes, the output-folder checks, option validation, schema --out,
signature and validate checks (in process, through the typer app, so they stay fast)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest
from pydantic import BaseModel
from typer.testing import CliRunner

from topocli.cli import app
from topocli.commands.common import settle
from topocli.result import Check, ResultBase, Verification

ROOT = Path(__file__).resolve().parents[2]
runner = CliRunner()


def invoke(*args):
    return runner.invoke(app, [str(a) for a in args], catch_exceptions=True)


def assert_bad_input(r, needle):
    assert r.exit_code == 2, (r.exit_code, r.output, r.exception)
    assert not isinstance(r.exception, Exception) or isinstance(r.exception, SystemExit), r.exception
    assert needle in r.output, r.output
    assert "Traceback" not in r.output


def no_tmp_left(folder: Path) -> bool:
    return not any(p.name.startswith(".tmp") for p in folder.rglob("*"))


# ---------------------------------------------------------------- status and exit codes

class Envelope(ResultBase):
    answer: int = 0


class Legacy(BaseModel):
    status: str
    notes: list[str] = []


class LegacyVerification(BaseModel):
    ok: bool


class LegacyWithModel(Legacy):
    verification: LegacyVerification


class LegacyWithFlag(Legacy):
    verification_ok: bool


def test_failed_verification_is_never_success():
    failed = Verification.of([Check(name="collision", passed=False)])
    r = Envelope(schema="x/1", status="ok", verification=failed)
    assert settle(r) == ("unverified", 4) and r.status == "unverified" and "collision" in r.notes[0]
    r = LegacyWithModel(status="ok", verification=LegacyVerification(ok=False))
    assert settle(r) == ("unverified", 4) and r.status == "unverified" and r.notes
    assert settle(LegacyWithFlag(status="optimal", verification_ok=False)) == ("unverified", 4)


def test_statuses_map_to_the_documented_exit_codes():
    passed = Verification.of([Check(name="c", passed=True)])
    assert settle(Envelope(schema="x/1", status="feasible", verification=passed)) == ("feasible", 0)
    assert settle(Envelope(schema="x/1", status="truncated", verification=passed)) == ("truncated", 3)
    assert settle(LegacyWithFlag(status="ok", verification_ok=True)) == ("ok", 0)
    assert settle(LegacyWithFlag(status="infeasible", verification_ok=False)) == ("infeasible", 3)
    assert settle(Legacy(status="solver_failed")) == ("error", 5)
    assert settle(Legacy(status="not_converged")) == ("truncated", 3)
    assert settle(Legacy(status="something new")) == ("infeasible", 3)


def test_a_failed_verification_exits_4_and_says_so_in_the_run(tmp_path, monkeypatch):
    import topocli.search.classes as classes_mod

    real = classes_mod.find_classes

    def broken(world, req, progress=None):
        result = real(world, req, progress)
        if hasattr(result.verification, "passed"):  # on the envelope (topocli.result)
            result.verification.checks.append(Check(name="forced failure", passed=False))
            result.verification.passed = False
        else:
            result.verification.ok = False
        return result

    monkeypatch.setattr(classes_mod, "find_classes", broken)
    out = tmp_path / "run"
    r = invoke("classes", ROOT / "maps/two_blocks.yaml", "-k", "2", "--no-plot", "--out", out)
    assert r.exit_code == 4, r.output
    plan = json.loads((out / "plan.json").read_text())
    manifest = json.loads((out / "manifest.json").read_text())
    assert plan["status"] == "unverified" and manifest["outcome"] == {"status": "unverified", "exit_code": 4}


# ---------------------------------------------------------------- the output folder

def test_out_that_is_a_file_is_called_a_file(tmp_path):
    f = tmp_path / "plan.txt"
    f.write_text("mine")
    r = invoke("classes", ROOT / "maps/two_blocks.yaml", "--out", f)
    assert_bad_input(r, "is a file, not a folder")
    assert "non-empty" not in r.output and "not empty" not in r.output
    assert f.read_text() == "mine"


def test_out_under_a_file_is_refused_before_work(tmp_path, monkeypatch):
    import topocli.search.classes as classes_mod

    f = tmp_path / "plan.txt"
    f.write_text("mine")
    monkeypatch.setattr(classes_mod, "find_classes", lambda *a, **k: pytest.fail("work started"))
    r = invoke("classes", ROOT / "maps/two_blocks.yaml", "--out", f / "run")
    assert_bad_input(r, f"{f} is a file")


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="needs /proc")
def test_out_that_cannot_be_created_is_refused_before_work(monkeypatch):
    import topocli.search.classes as classes_mod

    monkeypatch.setattr(classes_mod, "find_classes", lambda *a, **k: pytest.fail("work started"))
    r = invoke("classes", ROOT / "maps/two_blocks.yaml", "--out", "/proc/topocli-run")
    assert_bad_input(r, "cannot create /proc/topocli-run")


def test_read_only_folder_is_refused_before_work(tmp_path, monkeypatch):
    import topocli.runs as runs
    import topocli.search.classes as classes_mod

    def no_mkdir(self, *a, **k):  # what a read-only folder does (root ignores chmod)
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(classes_mod, "find_classes", lambda *a, **k: pytest.fail("work started"))
    monkeypatch.setattr(runs.Path, "mkdir", no_mkdir)
    r = invoke("classes", ROOT / "maps/two_blocks.yaml", "--out", tmp_path / "ro" / "run")
    assert_bad_input(r, "is not writable")


def test_manifest_records_the_commands_own_argv_and_numba(tmp_path):
    from topocli import runs

    out = tmp_path / "run"
    argv = ["classes", str(ROOT / "maps/two_blocks.yaml"), "-k", "1", "--no-plot", "--out", str(out)]
    runs.INVOCATION[:] = ["topocli", *argv]
    try:
        assert invoke(*argv).exit_code == 0
    finally:
        runs.INVOCATION.clear()
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["argv"] == ["topocli", *argv]
    assert "numba" in manifest["packages"]
    assert not (out / "plot.png").exists() and manifest["options"]["plot"] is False


# ---------------------------------------------------------------- option checks

@pytest.mark.parametrize("args,needle", [
    (["--resolution", "nan"], "--resolution"),
    (["--resolution", "0"], "--resolution"),
    (["--resolution", "-0.5"], "--resolution"),
    (["--resolution", "inf"], "--resolution"),
    (["--max-states", "0"], "--max-states"),
    (["--max-states", "-3"], "--max-states"),
    (["--max-cost", "-1"], "--max-cost"),
    (["--max-cost", "nan"], "--max-cost"),
    (["--max-cost", "0"], "--max-cost"),
    (["--min-obstacle-area", "nan"], "--min-obstacle-area"),
    (["--class", ""], "--class e"),
    (["--class", "  "], "--class e"),
    (["--start", "nan,1"], "--start"),
    (["--goal", "1,inf"], "--goal"),
    (["-k", "0"], "-k"),
])
def test_bad_options_exit_2_before_any_work(tmp_path, args, needle):
    out = tmp_path / "run"
    r = invoke("classes", ROOT / "maps/two_blocks.yaml", *args, "--out", out)
    assert_bad_input(r, needle)
    assert not out.exists() and no_tmp_left(tmp_path)


def test_class_e_is_the_empty_word(tmp_path):
    out = tmp_path / "run"
    r = invoke("classes", ROOT / "maps/two_blocks.yaml", "--class", "e", "--no-plot", "--out", out)
    assert r.exit_code == 0, r.output
    plan = json.loads((out / "plan.json").read_text())
    assert [c["h"] for c in plan["classes"]] == [[]]


# ---------------------------------------------------------------- schema --out

def test_schema_never_overwrites_a_users_file(tmp_path):
    (tmp_path / "world.json").write_text("my own world")
    for extra in ([], ["--force"]):
        r = invoke("schema", "--out", tmp_path, *extra)
        assert_bad_input(r, "--out")
    assert (tmp_path / "world.json").read_text() == "my own world"
    assert [p.name for p in tmp_path.iterdir()] == ["world.json"]


def test_schema_replaces_its_own_files_only_with_force(tmp_path):
    out = tmp_path / "s"
    assert invoke("schema", "--out", out).exit_code == 0
    first = {p.name: p.read_text() for p in out.iterdir()}
    assert "world.json" in first and not any(n.startswith(".tmp") for n in first)
    assert_bad_input(invoke("schema", "--out", out), "--force")
    older = json.loads(first["world.json"])
    older["description"] = "an earlier version of the world schema"
    (out / "world.json").write_text(json.dumps(older))
    assert invoke("schema", "--out", out, "--force").exit_code == 0
    assert {p.name: p.read_text() for p in out.iterdir()} == first
    (out / "notes.md").write_text("mine")
    assert_bad_input(invoke("schema", "--out", out, "--force"), "notes.md")
    (out / "notes.md").unlink()
    (out / "world.json").write_text('{"name": "my world", "workspace": {}}')  # same name, not ours
    assert_bad_input(invoke("schema", "--out", out, "--force"), "world.json")
    assert (out / "world.json").read_text() == '{"name": "my world", "workspace": {}}'


def test_schema_out_naming_a_file_exits_2(tmp_path):
    f = tmp_path / "x.json"
    f.write_text("{}")
    assert_bad_input(invoke("schema", "--out", f), "is a file")
    assert f.read_text() == "{}"


# ---------------------------------------------------------------- signature

def write_path(tmp_path, coords, name="p.json"):
    p = tmp_path / name
    p.write_text(json.dumps(coords))
    return p


def reference_point(world_file):
    from topocli.world.geometry import reference_points
    from topocli.world.load import load_world

    return [float(c) for c in reference_points(load_world(ROOT / world_file))[0]]


@pytest.mark.parametrize("make", [
    lambda z: [[1, 1], z],                       # ends on the reference point
    lambda z: [z, [9, 9]],                       # starts on it
    lambda z: [[z[0] - 2, z[1]], [z[0] + 2, z[1]]],  # passes through it
])
def test_signature_path_through_a_reference_point_is_refused(tmp_path, make):
    z = reference_point("maps/two_blocks.yaml")
    r = invoke("signature", ROOT / "maps/two_blocks.yaml", "--path", write_path(tmp_path, make(z)))
    assert_bad_input(r, "reference point")


def test_signature_notes_outside_and_through_obstacle_refuses_third_coordinate(tmp_path):
    world = ROOT / "maps/two_blocks.yaml"
    r = invoke("signature", world, "--path", write_path(tmp_path, [[1, 1], [3.8, 6], [6, 9], [9, 9]]))
    assert r.exit_code == 0 and "note:" not in r.output, r.output
    z = reference_point("maps/two_blocks.yaml")
    through = write_path(tmp_path, [[1, 1], [z[0] + 0.01, z[1] + 0.013], [9, 9]], "t.json")
    r = invoke("signature", world, "--path", through)
    assert r.exit_code == 0 and "through an obstacle" in r.output
    r = invoke("signature", world, "--path", write_path(tmp_path, [[-5, 1], [9, 9]], "o.json"))
    assert r.exit_code == 0 and "outside the workspace" in r.output
    line3 = tmp_path / "l.geojson"
    line3.write_text(json.dumps({"type": "LineString", "coordinates": [[1, 1, 5], [3.8, 6, 5], [9, 9, 5]]}))
    assert_bad_input(invoke("signature", world, "--path", line3), "coordinates")  # refused by load_path


# ---------------------------------------------------------------- validate checks what classes checks

def small_world(tmp_path, robots, obstacles="[{type: polygon, points: [[3, 3], [5, 3], [5, 5], [3, 5]]}]"):
    p = tmp_path / "w.yaml"
    p.write_text("workspace: {xmin: 0, ymin: 0, xmax: 10, ymax: 10}\n"
                 f"obstacles: {obstacles}\nrobots: {robots}\n")
    return p


COVER = "[{type: polygon, points: [[0, 0], [10, 0], [10, 10], [0, 10]]}]"


@pytest.mark.parametrize("robots,obstacles,needle", [
    ("[{id: a, start: [4, 4], goal: [9, 9]}]", None, "inside obstacle"),
    ("[{id: a, start: [1, 1], goal: [12, 9]}]", None, "workspace"),
    ("[{id: a, start: [1, 1], goal: [9, 9], radius: 20}]", None, "radius"),
    ("[]", COVER, "free"),
])
def test_validate_refuses_what_classes_refuses(tmp_path, robots, obstacles, needle):
    world = small_world(tmp_path, robots, *([obstacles] if obstacles else []))
    v = invoke("validate", world)
    assert_bad_input(v, needle)
    c = invoke("classes", world, "--no-plot", "--out", tmp_path / "run",
               *(["--start", "1,1", "--goal", "9,9"] if robots == "[]" else []))
    assert c.exit_code == 2 and not (tmp_path / "run").exists()


def test_validate_refuses_a_start_in_a_blocked_grid_cell(tmp_path):
    # (3.2, 3.7) is 0.3 m from the square, but its 1 m cell overlaps it: classes refuses it too.
    world = small_world(tmp_path, "[{id: a, start: [3.2, 3.7], goal: [9, 9]}]",
                        "[{type: polygon, points: [[3.5, 3.5], [5, 3.5], [5, 5], [3.5, 5]]}]")
    assert invoke("validate", world).exit_code == 0
    assert_bad_input(invoke("validate", world, "--resolution", "1"), "blocked cell")
    c = invoke("classes", world, "--resolution", "1", "--no-plot", "--out", tmp_path / "run")
    assert c.exit_code == 2 and "start" in c.output and not (tmp_path / "run").exists()


def test_validate_checks_given_endpoints(tmp_path):
    world = small_world(tmp_path, "[]")
    assert invoke("validate", world).exit_code == 0
    assert "no robot" in invoke("validate", world).output
    assert_bad_input(invoke("validate", world, "--start", "4,4", "--goal", "9,9"), "inside obstacle")
    assert_bad_input(invoke("validate", world, "--resolution", "nan"), "--resolution")


def test_recorded_package_versions_match_importlib_metadata():
    import importlib.metadata as md

    from topocli import runs

    expected = {}
    for name in runs._PACKAGES:
        try:
            expected[name] = md.version(name)
        except md.PackageNotFoundError:
            expected[name] = None
    assert runs._package_versions() == expected and expected["numba"]
