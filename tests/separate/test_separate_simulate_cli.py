"""`topocli separate --simulate`: the run folder (plan.json with `simulation`, trajectory.npz,
snapshots, GIF), the static part unchanged, and bad input (exit 2, nothing written)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import typer
from typer.testing import CliRunner


MAPS = Path(__file__).resolve().parents[2] / "maps" / "separate"


@pytest.fixture(scope="module")
def simulated(app, tmp_path_factory):
    out = tmp_path_factory.mktemp("sim") / "run"
    res = CliRunner().invoke(app, ["separate", str(MAPS / "fig6_17.yaml"), "--planner", "sequential", "--simulate",
                                   "--animate", "--out", str(out)])
    return res, out


def test_simulate_writes_the_run_folder(simulated):
    res, out = simulated
    assert res.exit_code == 0, res.output
    plan = json.loads((out / "plan.json").read_text())
    sim = plan["simulation"]
    assert plan["schema"] == "topocli.separate/1" and plan["status"] == "optimal"
    assert sim["separated"] and sim["finished"] and sim["verification"]["passed"]
    assert len(sim["replans"]) >= 1 and {r["trigger"] for r in sim["replans"]} <= {"order", "path"}
    assert set(sim["final"]["objects"]) == {"R1", "R2", "R3", "B1", "B2", "B3"}
    assert len(sim["final"]["cable"]) == 41 and len(sim["final"]["robots"]) == 2
    assert any(c["name"] == "simulation" and c["passed"] for c in plan["verification"]["checks"])
    tr = np.load(out / "trajectory.npz")
    assert tr["joints"].shape[1:] == (41, 2) and tr["objects"].shape[1:] == (6, 2)
    assert np.allclose(tr["joints"][-1], sim["final"]["cable"], atol=1e-6)
    for name in ("plot.png", "plan.png", "animation.gif"):
        assert (out / name).stat().st_size > 10_000, name


def test_static_part_is_unchanged_by_simulate(app, simulated, tmp_path: Path):
    _, out = simulated
    static_out = tmp_path / "static"
    res = CliRunner().invoke(app, ["separate", str(MAPS / "fig6_17.yaml"), "--planner", "sequential",
                                   "--out", str(static_out)])
    assert res.exit_code == 0, res.output
    a = json.loads((out / "plan.json").read_text())
    b = json.loads((static_out / "plan.json").read_text())
    assert "simulation" not in b
    for key in ("cost", "robots", "enclosed", "cable", "reference_points", "initial_cable"):
        assert a[key] == b[key], key
    assert not (static_out / "trajectory.npz").exists()


@pytest.mark.parametrize("args, field", [
    (["--segments", "0"], "--segments"),
    (["--dt", "0"], "--dt"),
    (["--dt", "-1e-3"], "--dt"),
    (["--robot-mass", "0"], "--robot-mass"),
    (["--cable-density", "-1"], "--cable-density"),
    (["--c-s", "0"], "--c-s"),
    (["--mu", "0"], "--mu"),
    (["--segments", "2"], "--segments"),
])
def test_bad_simulation_options_exit_2_and_write_nothing(app, tmp_path: Path, args, field):
    out = tmp_path / "run"
    res = CliRunner().invoke(app, ["separate", str(MAPS / "fig6_17.yaml"), "--planner", "sequential",
                                   "--simulate", "--out", str(out), *args])
    assert res.exit_code == 2, res.output
    assert field in res.output
    assert not out.exists()


def test_animate_needs_simulate_and_polygons_are_refused(app, tmp_path: Path):
    res = CliRunner().invoke(app, ["separate", str(MAPS / "fig6_17.yaml"), "--animate", "--out",
                                   str(tmp_path / "a")])
    assert res.exit_code == 2 and "--simulate" in res.output
    res = CliRunner().invoke(app, ["separate", str(MAPS / "grid30.yaml"), "--simulate", "--out",
                                   str(tmp_path / "b")])
    assert res.exit_code == 2 and "disk" in res.output and not (tmp_path / "b").exists()
