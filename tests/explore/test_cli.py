"""`topocli explore` on the command line: run folder, determinism under --seed, bad input."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from topocli.cli import app

WORLD = (Path(__file__).resolve().parents[2] / "maps" / "explore" / "box.yaml").read_text()

FAST = ["--range", "2.5", "--beams", "120", "--max-iterations", "400", "--no-plot"]


@pytest.fixture()
def world(tmp_path) -> Path:
    p = tmp_path / "box.yaml"
    p.write_text(WORLD)
    return p


def run(args):
    return CliRunner().invoke(app, ["explore", *map(str, args)])


def test_run_folder_and_both_strategies(world, tmp_path):
    out = tmp_path / "run"
    r = run([world, *FAST, "--out", out])
    assert r.exit_code in (0, 3), r.output
    plan = json.loads((out / "plan.json").read_text())
    assert plan["schema"] == "topocli.explore/1"
    assert set(plan["strategies"]) == {"topological", "frontier"}
    for s in plan["strategies"].values():
        assert s["status"] == "complete" and s["verification"]["passed"]
        assert s["coverage"][0][0] == 0 and s["coverage"][-1][0] == s["iterations"]
    for name in ("map_topological.pgm", "map_topological.yaml", "map_frontier.pgm", "trajectory.npz",
                 "timings.json", "manifest.json"):
        assert (out / name).is_file(), name
    # The explored map is a map_server pair the core reads back.
    from topocli.world.load import load_world

    back = load_world(out / "map_frontier.yaml")
    assert back.raster is not None and back.raster.shape == (40, 60)
    assert (out / "map_frontier.pgm").read_bytes().startswith(b"P5\n60 40\n255\n")


def test_same_seed_same_plan_with_noise(world, tmp_path):
    noisy = [*FAST, "--strategy", "frontier", "--range-noise", "0.02", "--miss-rate", "0.05"]
    texts = []
    for i, seed in enumerate((3, 3, 4)):
        out = tmp_path / f"r{i}"
        r = run([world, *noisy, "--seed", seed, "--out", out])
        assert r.exit_code in (0, 3), r.output
        texts.append((out / "plan.json").read_text())
    assert texts[0] == texts[1]
    assert texts[0] != texts[2]
    plan = json.loads(texts[0])
    assert "scans_match_truth" in {c["name"] for c in plan["verification"]["checks"]}


@pytest.mark.parametrize("extra, text", [
    (["--robots", "2", "--start", "3.0,2.0"], "in an obstacle"),
    (["--robots", "2", "--start", "9,9"], "outside the workspace"),
    (["--range", "0"], "--range"),
    (["--speed", "-1"], "--speed"),
    (["--strategy", "greedy"], "--strategy"),
])
def test_bad_input_exits_2_and_writes_nothing(world, tmp_path, extra, text):
    out = tmp_path / "never"
    r = run([world, *FAST, *extra, "--out", out])
    assert r.exit_code == 2, r.output
    assert text in r.output
    assert not out.exists() or not any(out.iterdir())


def test_overlapping_robots_and_bad_known_region(tmp_path):
    p = tmp_path / "w.yaml"
    p.write_text(WORLD.replace("[1.0, 2.5]", "[1.0, 2.2]"))
    r = run([p, *FAST, "--out", tmp_path / "o1"])
    assert r.exit_code == 2 and "overlap" in r.output
    q = tmp_path / "k.yaml"
    q.write_text(WORLD.replace("known: [[0.3, 1.3], [1.7, 1.3], [1.7, 3.2], [0.3, 3.2]]",
                               "known: [[0.3, 1.3], [1.7, 3.2], [1.7, 1.3], [0.3, 3.2]]"))
    r = run([q, *FAST, "--out", tmp_path / "o2"])
    assert r.exit_code == 2 and "explore.known" in r.output
    q.write_text(WORLD.replace("explore:", "explore:\n  seen: 1"))
    r = run([q, *FAST, "--out", tmp_path / "o3"])
    assert r.exit_code == 2 and "explore.seen" in r.output
    q.write_text(WORLD[:WORLD.index("explore:")])
    r = run([q, *FAST, "--known-radius", "0.3", "--out", tmp_path / "o4"])
    assert r.exit_code == 2 and "does not hold the start" in r.output
    for o in ("o1", "o2", "o3", "o4"):
        assert not (tmp_path / o).exists()
