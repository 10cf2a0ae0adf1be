"""`topocli separate`: exit codes 0 / 2 / 3, the run folder, --json, and the schema hook."""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

import pytest
import typer
from typer.testing import CliRunner

from topocli.commands import separate as cmd


def _run(app, tmp_path: Path, text: str, *args: str):
    tmp_path.mkdir(parents=True, exist_ok=True)
    f = tmp_path / "w.yaml"
    f.write_text(text, encoding="utf-8")
    out = tmp_path / "run"
    res = CliRunner().invoke(app, ["separate", str(f), "--out", str(out), *args])
    return res, out


def test_ok_run_writes_folder_and_json(app, tmp_path: Path, small_text: str) -> None:
    res, out = _run(app, tmp_path, small_text, "--json", "--workers", "serial", "--cost-order", "max")
    assert res.exit_code == 0, res.output
    plan = json.loads((out / "plan.json").read_text())
    assert plan["schema"] == "topocli.separate/1" and plan["status"] == "optimal"
    assert plan["verification"]["passed"] and len(plan["robots"]) == 2
    assert (out / "plot.png").stat().st_size > 10_000 and (out / "manifest.json").exists()
    assert json.loads(res.stdout[res.stdout.index("{"):])["cost"] == plan["cost"]


def test_no_plot_writes_the_same_plan_without_the_plot(app, tmp_path: Path, small_text: str) -> None:
    args = ("--workers", "serial", "--cost-order", "max")
    res, out = _run(app, tmp_path / "a", small_text, *args)
    res2, out2 = _run(app, tmp_path / "b", small_text, *args, "--no-plot")
    assert res.exit_code == 0 and res2.exit_code == 0, res2.output
    assert (out / "plot.png").exists() and not (out2 / "plot.png").exists()
    assert (out / "plan.json").read_bytes() == (out2 / "plan.json").read_bytes()
    assert json.loads((out2 / "manifest.json").read_text())["options"]["plot"] is False


def test_sequential_and_joint_run(app, tmp_path: Path, small_text: str) -> None:
    for planner in ("sequential", "joint"):
        res, out = _run(app, tmp_path / planner, small_text, "--planner", planner, "--resolution", "2")
        assert res.exit_code == 0, res.output
        assert (out / "plot.png").exists()


# Each bad variant of the small world: (text to replace, replacement), applied in order.
BAD = {
    "overlap": [("center: [11.4, 4.6], radius: 1.3", "center: [11.4, 10.0], radius: 1.3")],
    "cable": [("[8.0, 7.4]", "[4.3, 5.2]")],
    "colour": [("kind: blue", "kind: red")],
    "robot": [("start: [6.5, 8.2]", "start: [4.3, 5.6]"), ("[[6.5, 8.2]", "[[4.3, 5.6]")],
    "unreachable": [("obstacles:\n", "obstacles:\n  - {id: W, kind: blue, type: polygon, "
                     "points: [[0.2, 0.2], [0.8, 0.2], [0.8, 15.8], [0.2, 15.8]]}\n")],
    "cable_end": [("[9.5, 8.2]]", "[9.0, 8.2]]")],
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_input_exits_2(app, tmp_path: Path, small_text: str, case: str) -> None:
    text = small_text
    for old, new in BAD[case]:
        assert old in text, (case, old)
        text = text.replace(old, new)
    res, out = _run(app, tmp_path, text, "--workers", "serial")
    assert res.exit_code == 2, (case, res.output)
    assert "error" in res.output and not out.exists()


def test_bad_option_exits_2(app, tmp_path: Path, small_text: str) -> None:
    res, _ = _run(app, tmp_path, small_text, "--planner", "quantum")
    assert res.exit_code == 2 and "--planner" in res.output


def test_no_configuration_within_limits_exits_3(app, tmp_path: Path, small_text: str) -> None:
    res, out = _run(app, tmp_path, small_text, "--max-states", "20", "--workers", "serial")
    assert res.exit_code == 3, res.output
    plan = json.loads((out / "plan.json").read_text())
    # the budget, not the world, ended it: truncated (never "infeasible"), with the note to raise it
    assert plan["status"] == "truncated" and any("--max-states" in n for n in plan["notes"])
    assert plan["verification"]["passed"] is False


def test_schema_hook() -> None:
    schema = cmd.schemas()["separate-result"].model_json_schema(by_alias=True)
    assert "verification" in schema["properties"] and "schema" in schema["properties"]


def test_geojson_world_with_cable_role(app, tmp_path: Path, small_world) -> None:
    w = small_world
    feats = [{"type": "Feature", "properties": {"role": "workspace", "resolution": 1.0},
              "geometry": {"type": "Polygon", "coordinates": [[[0, 0], [16, 0], [16, 16], [0, 16], [0, 0]]]}}]
    for ob in w.obstacles:
        props = {"role": "obstacle", "id": ob.id, "kind": ob.kind}
        if ob.type == "disk":
            props["radius"] = ob.radius
            geom = {"type": "Point", "coordinates": list(ob.center)}
        else:
            geom = {"type": "Polygon", "coordinates": [[list(p) for p in ob.points] + [list(ob.points[0])]]}
        feats.append({"type": "Feature", "properties": props, "geometry": geom})
    for r in w.robots:
        feats.append({"type": "Feature", "properties": {"role": "start", "robot": r.id},
                      "geometry": {"type": "Point", "coordinates": list(r.start)}})
    feats.append({"type": "Feature", "properties": {"role": "cable"},
                  "geometry": {"type": "LineString", "coordinates": [list(p) for p in w.cable]}})
    f = tmp_path / "w.geojson"
    f.write_text(json.dumps({"type": "FeatureCollection", "features": feats}), encoding="utf-8")
    res = CliRunner().invoke(app, ["separate", str(f), "--out", str(tmp_path / "run"), "--workers", "serial"])
    assert res.exit_code == 0, res.output
    plan = json.loads((tmp_path / "run" / "plan.json").read_text())
    from topocli.separate.models import SeparateRequest
    from topocli.separate.solve import solve as separate

    ref = separate(w, SeparateRequest(workers="serial"))
    assert plan["verification"]["passed"] and abs(plan["cost"] - ref.cost) < 1e-5
    assert plan["cable"]["initial_h"] == ref.cable.initial_h


def test_objects_joined_by_blocked_cells_are_infeasible_at_once(app, tmp_path: Path, small_text: str) -> None:
    # B4 moved within 0.2 of R1: at resolution 1 their blocked cells touch, so no cable the
    # robots drag can pass between them and the two colours cannot be separated.
    text = small_text.replace("center: [11.4, 4.6], radius: 1.3", "center: [7.1, 5.2], radius: 1.2")
    res, out = _run(app, tmp_path, text, "--workers", "serial")
    assert res.exit_code == 3, res.output
    plan = json.loads((out / "plan.json").read_text())
    assert plan["status"] == "infeasible" and any("joined" in n for n in plan["notes"])
    # A finer grid opens the gap again.
    res2, out2 = _run(app, tmp_path / "fine", text, "--workers", "serial", "--resolution", "0.1", "--cost-order", "max")
    assert res2.exit_code == 0, res2.output


def _children(pid: int) -> list[int]:
    try:
        return [int(x) for x in Path(f"/proc/{pid}/task/{pid}/children").read_text().split()]
    except OSError:
        return []


def _alive(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().split(")")[-1].split()[0] != "Z"
    except OSError:
        return False


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
@pytest.mark.parametrize("sig", ["SIGKILL", "SIGTERM"])
def test_search_processes_die_with_their_parent(tmp_path: Path, sig: str) -> None:
    import signal
    import subprocess
    import time

    root = Path(__file__).resolve().parents[2]
    out = tmp_path / "run"
    proc = subprocess.Popen([sys.executable, "-m", "topocli", "separate", "maps/separate/grid400.yaml",
                             "--planner", "decoupled", "--out", str(out)], cwd=root,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    kids: list[int] = []
    try:
        deadline = time.time() + 120
        while time.time() < deadline and len(kids) < 2 and proc.poll() is None:
            time.sleep(0.2)
            kids = _children(proc.pid)
        assert len(kids) >= 2, "the search processes did not start"
        time.sleep(0.2)  # inside the search (about 1 s here with the compiled kernel), not after it
        proc.send_signal(getattr(signal, sig))
        proc.wait(timeout=20)
        deadline = time.time() + 10
        while time.time() < deadline and any(_alive(k) for k in kids):
            time.sleep(0.2)
        assert not any(_alive(k) for k in kids), "a search process outlived its parent"
        assert not out.exists() and not [p for p in tmp_path.iterdir() if p.name.startswith(".tmp")]
    finally:
        if proc.poll() is None:
            proc.kill()
        for k in kids:  # never leave an orphan behind, even when the test fails
            if _alive(k):
                os.kill(k, 9)


def test_teams_no_plot_skips_plot_and_animation(app, tmp_path: Path) -> None:
    world = Path(__file__).resolve().parents[2] / "maps" / "separate" / "teams_small.yaml"
    runs = {}
    for name, extra in (("plotted", ["--animate"]), ("plain", ["--animate", "--no-plot"])):
        out = tmp_path / name
        res = CliRunner().invoke(app, ["separate", str(world), "--teams", "--out", str(out), *extra])
        assert res.exit_code == 0, res.output
        runs[name] = out
    assert (runs["plotted"] / "plot.png").exists() and (runs["plotted"] / "animation.gif").exists()
    assert not (runs["plain"] / "plot.png").exists() and not (runs["plain"] / "animation.gif").exists()
    assert (runs["plotted"] / "plan.json").read_bytes() == (runs["plain"] / "plan.json").read_bytes()
