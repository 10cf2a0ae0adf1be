"""`topocli plan-trajectory` end to end: run folders and exit codes."""

from __future__ import annotations

import json
from pathlib import Path

import typer
from typer.testing import CliRunner

from topocli.commands import trajectory

MAPS = Path(__file__).resolve().parents[1] / "maps" / "trajectory"


def _app() -> typer.Typer:
    app = typer.Typer()

    @app.callback()
    def _main() -> None:
        pass

    trajectory.register(app)
    return app


def test_cli_writes_run_folder_and_json(tmp_path: Path) -> None:
    out = tmp_path / "run"
    r = CliRunner().invoke(_app(), ["plan-trajectory", str(MAPS / "fig3_6.yaml"), "--class", "[1,1]",
                                    "--qp-budget", "12", "--out", str(out), "--json"])
    assert r.exit_code == 0, r.output
    data = json.loads((out / "plan.json").read_text())
    assert data["schema"] == "topocli.trajectory/1" and data["status"] == "ok"
    t = data["trajectories"][0]
    assert t["H"] == [1, 1] and t["verification"]["ok"]
    assert len(t["samples"][0]) == 7
    assert (out / "plot.png").stat().st_size > 0 and (out / "anytime.png").is_file()
    assert (out / "manifest.json").is_file()


def test_cli_exit_codes(tmp_path: Path) -> None:
    app = _app()
    w = str(MAPS / "fig3_6.yaml")
    bad = CliRunner().invoke(app, ["plan-trajectory", w, "--class", "[1,5]", "--out", str(tmp_path / "a")])
    assert bad.exit_code == 2 and not (tmp_path / "a").exists()
    few = CliRunner().invoke(app, ["plan-trajectory", w, "--class", "[1,0]", "--segments", "2",
                                   "--out", str(tmp_path / "b")])
    assert few.exit_code == 2 and "Proposition 3.2.1" in few.output
    inside = CliRunner().invoke(app, ["plan-trajectory", w, "--start", "4,4", "--out", str(tmp_path / "c")])
    assert inside.exit_code == 2
    missing = CliRunner().invoke(app, ["plan-trajectory", str(tmp_path / "nope.yaml"), "--out", str(tmp_path / "d")])
    assert missing.exit_code == 2
    assert trajectory.schemas()["trajectory-result"].model_json_schema(by_alias=True)["title"] == "TrajectoryResult"


def test_cli_unreachable_class_is_infeasible_exit_3(tmp_path: Path) -> None:
    world = tmp_path / "wall.yaml"
    world.write_text("workspace: {xmin: 0, ymin: 0, xmax: 10, ymax: 10}\n"
                     "grid: {resolution: 0.2}\n"
                     "obstacles:\n  - {type: polygon, points: [[4, 0], [6, 0], [6, 8], [4, 8]]}\n"
                     "robots:\n  - {start: [1, 1], goal: [9, 1]}\n")
    out = tmp_path / "run"
    r = CliRunner().invoke(_app(), ["plan-trajectory", str(world), "--class", "[0]", "--out", str(out)])
    assert r.exit_code == 3, r.output
    data = json.loads((out / "plan.json").read_text())
    assert data["status"] == "infeasible" and data["trajectories"] == []
    ok = CliRunner().invoke(_app(), ["plan-trajectory", str(world), "--class", "all", "--qp-budget", "12",
                                     "--out", str(tmp_path / "run2")])
    assert ok.exit_code == 0, ok.output
    assert (tmp_path / "run2" / "speed.png").is_file()
