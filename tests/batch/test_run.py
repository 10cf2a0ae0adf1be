"""Running sweeps with the local executor: run folders as the CLI writes them, crashed and killed
jobs recorded as failed, retries, resuming, the results table and the .scen optimality check."""

from __future__ import annotations

import csv
import json
import os
import signal
from pathlib import Path

import pytest
from typer.testing import CliRunner

from topocli.batch import worker
from topocli.batch.sweep import run_sweep
from topocli.batch.table import COLUMNS, TYPES, from_csv
from topocli.cli import app

REAL_RUN_CLI = worker.run_cli


def _crashing(argv: list[str]) -> int:
    """``run_cli`` with jobs that crash by their world's name (the children are forked, so the
    patch reaches them)."""
    world = Path(argv[1]).name
    if world.startswith("exit"):
        os._exit(7)
    if world.startswith("kill"):
        os.kill(os.getpid(), signal.SIGKILL)
    if world.startswith("raise"):
        raise RuntimeError("boom in the job")
    if world.startswith("flaky"):
        marker = Path(argv[1]).with_suffix(".tried")
        if not marker.exists():
            marker.write_text("1")
            os._exit(9)
    return REAL_RUN_CLI(argv)


def _rows(folder: Path) -> list[dict]:
    with open(folder / "results.csv", newline="") as f:
        return list(csv.DictReader(f))


def _parquet_is_the_csv(folder: Path) -> list[dict]:
    """results.parquet holds the CSV's rows with the columns' types; returns the typed rows."""
    pq = pytest.importorskip("pyarrow.parquet")
    table = pq.read_table(folder / "results.parquet")
    assert table.column_names == list(COLUMNS)
    kinds = {str: "string", int: "int64", float: "double", bool: "bool"}
    assert [str(f.type) for f in table.schema] == [kinds[TYPES[c]] for c in COLUMNS]
    typed = from_csv((folder / "results.csv").read_text(encoding="utf-8"))
    assert table.to_pylist() == typed
    return typed


def test_run_folders_are_the_clis(sweep_file, tmp_path: Path) -> None:
    path = sweep_file([{"command": "classes", "worlds": ["maps/fig2_3.yaml"], "options": {"k": [1, 2], "no_plot": True}}])
    report = run_sweep(path, out=tmp_path / "b", workers=2)
    assert report.exit_code == 0 and report.counts["run"] == 2
    direct = tmp_path / "direct"
    res = CliRunner().invoke(app, ["classes", "maps/fig2_3.yaml", "-k", "2", "--no-plot", "--out", str(direct)])
    assert res.exit_code == 0
    job = next(j for j in report.jobs if j.options["k"] == 2)
    assert (tmp_path / "b" / "jobs" / job.id / "plan.json").read_bytes() == (direct / "plan.json").read_bytes()
    manifest = json.loads((tmp_path / "b" / "jobs" / job.id / "manifest.json").read_text())
    assert manifest["argv"] == ["topocli", *job.argv, "--out", str(tmp_path / "b" / "jobs" / job.id)]
    rows = _rows(tmp_path / "b")
    assert {r["status"] for r in rows} == {"ok"}
    assert all(float(r["cost"]) > 0 and int(r["states"]) > 0 and float(r["peak_mib"]) > 10 for r in rows)
    batch = json.loads((tmp_path / "b" / "batch.json").read_text())
    assert batch["schema"] == "topocli.batch/1" and len(batch["jobs"]) == 2
    assert (tmp_path / "b" / "summary.png").stat().st_size > 1000


def test_crashes_are_failed_jobs_and_resume_reruns_them(sweep_file, world_copy, tmp_path: Path,
                                                        monkeypatch: pytest.MonkeyPatch) -> None:
    worlds = [world_copy(n) for n in ("exit.yaml", "kill.yaml", "raise.yaml")]
    good = "maps/two_blocks.yaml"
    path = sweep_file([{"command": "classes", "worlds": [*worlds, good], "options": {"k": 1, "no_plot": True}}])
    monkeypatch.setattr(worker, "run_cli", _crashing)
    out = tmp_path / "b"
    report = run_sweep(path, out=out, workers=2)
    assert report.exit_code == 5
    by_world = {Path(r["world"]).name: r for r in _rows(out)}
    assert by_world["two_blocks.yaml"]["status"] == "ok"
    assert "exited with code 7" in by_world["exit.yaml"]["message"]
    assert "SIGKILL" in by_world["kill.yaml"]["message"]
    assert "boom in the job" in by_world["raise.yaml"]["message"] and by_world["raise.yaml"]["exit_code"] == "1"
    assert all(by_world[w]["status"] == "failed" for w in ("exit.yaml", "kill.yaml", "raise.yaml"))
    typed = {Path(r["world"]).name: r for r in _parquet_is_the_csv(out)}
    assert typed["kill.yaml"]["exit_code"] == -signal.SIGKILL and typed["kill.yaml"]["cost"] is None
    assert isinstance(typed["two_blocks.yaml"]["cost"], float) and typed["two_blocks.yaml"]["states"] > 0
    assert sorted(p.name for p in (out / "jobs").iterdir()) == [by_world["two_blocks.yaml"]["job_id"]]
    done = out / "jobs" / by_world["two_blocks.yaml"]["job_id"] / "manifest.json"
    stamp = done.stat().st_mtime_ns

    monkeypatch.setattr(worker, "run_cli", REAL_RUN_CLI)
    again = run_sweep(path, out=out, workers=2)
    assert again.exit_code == 0
    assert again.counts == {**again.counts, "run": 3, "skipped": 1, "failed": 0}
    assert done.stat().st_mtime_ns == stamp  # the complete job was not run again
    assert {r["status"] for r in _rows(out)} == {"ok"}


def test_retries(sweep_file, world_copy, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = sweep_file([{"command": "classes", "worlds": [world_copy("flaky.yaml")], "options": {"k": 1, "no_plot": True}}])
    monkeypatch.setattr(worker, "run_cli", _crashing)
    report = run_sweep(path, out=tmp_path / "b", workers=1, retries=1)
    (r,) = _rows(tmp_path / "b")
    assert report.exit_code == 0 and r["status"] == "ok" and r["attempts"] == "2"


def test_tampered_run_folder_is_rerun(sweep_file, tmp_path: Path) -> None:
    path = sweep_file([{"command": "classes", "worlds": ["maps/two_blocks.yaml"], "options": {"k": 1, "no_plot": True}}])
    out = tmp_path / "b"
    (job,) = run_sweep(path, out=out, workers=1).jobs
    manifest = out / "jobs" / job.id / "manifest.json"
    data = json.loads(manifest.read_text())
    data["argv"][data["argv"].index("1")] = "2"
    manifest.write_text(json.dumps(data))
    assert run_sweep(path, out=out, workers=1).counts["run"] == 1
    assert json.loads(manifest.read_text())["argv"] == ["topocli", *job.argv, "--out", str(out / "jobs" / job.id)]


def test_other_folder_refused(sweep_file, tmp_path: Path) -> None:
    path = sweep_file([{"command": "classes", "worlds": ["maps/two_blocks.yaml"]}])
    (tmp_path / "b").mkdir()
    (tmp_path / "b" / "mine.txt").write_text("keep")
    res = CliRunner().invoke(app, ["batch", str(path), "--out", str(tmp_path / "b")])
    assert res.exit_code == 2 and "batch.json" in res.output
    assert sorted(p.name for p in (tmp_path / "b").iterdir()) == ["mine.txt"]


def test_scen_rows_match_their_optimal_length(sweep_file, tmp_path: Path) -> None:
    lines = Path("maps/sweeps/maze-32-32-2.map.scen").read_text().splitlines()
    good, bad = lines[1], lines[2].rsplit("\t", 1)[0] + "\t1.00000000"
    scen = tmp_path / "maze.scen"
    scen.write_text("\n".join(["version 1", good, bad]) + "\n")
    path = sweep_file([{"command": "classes", "worlds": ["maps/real/movingai/maze-32-32-2.map"], "scen": str(scen),
                        "options": {"k": 1, "connectivity": 8, "no_plot": True}}])
    report = run_sweep(path, out=tmp_path / "b", workers=2)
    rows = _rows(tmp_path / "b")
    assert [r["optimal_match"] for r in rows] == ["True", "False"]
    typed = _parquet_is_the_csv(tmp_path / "b")
    assert [r["optimal_match"] for r in typed] == [True, False] and typed[0]["scen_row"] == 0
    assert float(rows[0]["cost"]) == pytest.approx(float(good.split("\t")[-1]), rel=1e-6)
    assert report.exit_code == 4 and report.counts["scen_mismatched"] == 1


def test_progress_line(capsys: pytest.CaptureFixture[str]) -> None:
    from topocli.batch.sweep import Progress
    from topocli.batch.worker import Outcome

    progress = Progress(4)
    progress.active = True  # as on a terminal
    progress.tick(Outcome("a", 0, True, "", 0.1, 1.0))
    progress.tick(Outcome("b", 5, False, "boom", 0.1, 1.0))
    progress.close()
    err = capsys.readouterr().err
    assert "1/4 done, 0 failed" in err and "2/4 done, 1 failed" in err and "s left" in err
    quiet = Progress(4)  # stderr is not a terminal here: nothing is drawn
    quiet.tick(Outcome("a", 0, True, "", 0.1, 1.0))
    assert capsys.readouterr().err == ""
