"""`topocli plan-trajectory` end to end: run folders and exit codes."""

from __future__ import annotations

import json
from pathlib import Path

import typer
from typer.testing import CliRunner

from topocli.commands import trajectory

MAPS = Path(__file__).resolve().parents[2] / "maps" / "trajectory"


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
    assert (out / "plot.png").stat().st_size > 0 and not (out / "anytime.png").exists()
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
    assert (tmp_path / "run2" / "plot.png").is_file()


def test_two_identical_runs_give_byte_identical_plans(tmp_path: Path) -> None:
    # The QP budget, not a clock, ends the time allocation: nothing in plan.json depends on time.
    args = ["plan-trajectory", str(MAPS / "fig3_6.yaml"), "--class", "all", "-k", "2", "--qp-budget", "16"]
    for name in ("a", "b"):
        r = CliRunner().invoke(_app(), args + ["--out", str(tmp_path / name)])
        assert r.exit_code == 0, r.output
    a, b = (tmp_path / "a" / "plan.json").read_bytes(), (tmp_path / "b" / "plan.json").read_bytes()
    assert a == b
    t = json.loads(a)["trajectories"][0]
    assert t["solver"]["qp_solves"] <= 16 and all(float(s).is_integer() for s, _ in t["anytime"])


def _block_map(folder: Path) -> Path:
    """A 40 x 40 map_server map (10 m x 10 m) with one square block."""
    import numpy as np

    img = np.full((40, 40), 254, np.uint8)
    img[15:25, 12:22] = 0
    (folder / "block.pgm").write_bytes(b"P5\n40 40\n255\n" + img.tobytes())
    y = folder / "block.yaml"
    y.write_text("image: block.pgm\nresolution: 0.25\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                 "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
    return y


def test_map_server_image_is_copied_and_hashed(tmp_path: Path) -> None:
    world = _block_map(tmp_path)
    out = tmp_path / "run"
    r = CliRunner().invoke(_app(), ["plan-trajectory", str(world), "--start", "1,1", "--goal", "9,9",
                                    "--class", "[0]", "--qp-budget", "8", "--out", str(out)])
    assert r.exit_code == 0, r.output
    assert (out / "inputs" / "block.pgm").read_bytes() == (tmp_path / "block.pgm").read_bytes()
    manifest = json.loads((out / "manifest.json").read_text())
    assert sorted(Path(i["path"]).name for i in manifest["inputs"]) == ["block.pgm", "block.yaml"]


def test_non_finite_velocities_are_bad_input(tmp_path: Path) -> None:
    w = str(MAPS / "fig3_6.yaml")
    for option, value in (("--start-vel", "inf,0"), ("--start-vel", "nan,0"), ("--goal-vel", "0,-inf"),
                          ("--tf", "nan"), ("--start", "nan,1")):
        out = tmp_path / option.strip("-")
        r = CliRunner().invoke(_app(), ["plan-trajectory", w, "--class", "[0,0]", option, value, "--out", str(out)])
        assert r.exit_code == 2, (option, value, r.output)
        assert option in r.output and not out.exists()


def test_more_segments_than_the_guide_allows_is_bad_input(tmp_path: Path) -> None:
    # Was a ValueError traceback (exit 1) from the corridor's guide split.
    out = tmp_path / "run"
    r = CliRunner().invoke(_app(), ["plan-trajectory", str(MAPS / "fig3_6.yaml"), "--class", "[0,0]",
                                    "--segments", "100000", "--no-plot", "--out", str(out)])
    assert r.exit_code == 2, r.output
    assert "--segments" in r.output and "more than this class's guide path" in r.output
    assert not out.exists()
