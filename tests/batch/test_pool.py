"""The local executor's pool: long-lived workers run many jobs, a crashed one is replaced, a job
may start processes of its own, and each job's peak memory is its own."""

from __future__ import annotations

import multiprocessing
import os
import signal
from pathlib import Path

import pytest

from topocli.batch import worker
from topocli.batch.sweep import run_sweep

REAL_RUN_CLI = worker.run_cli
BIG_MIB = 300


def _grandchild(path: str) -> None:
    Path(path).write_text("child ran")


def _tracing(argv: list[str]) -> int:
    """``run_cli`` that notes its process id beside the world, and by the world's name kills its
    process, starts a process of its own, or holds BIG_MIB of memory for a moment."""
    world = Path(argv[1])
    world.with_suffix(".pid").write_text(str(os.getpid()))
    if world.name.startswith("kill"):
        os.kill(os.getpid(), signal.SIGKILL)
    if world.name.startswith("spawn"):
        child = multiprocessing.get_context("fork").Process(target=_grandchild, args=(str(world.with_suffix(".child")),))
        child.start()
        child.join()
    if world.name.startswith("big"):
        block = bytearray(BIG_MIB * 2**20)
        block[::4096] = b"x" * len(block[::4096])  # touch every page: resident, not just reserved
        del block
    return REAL_RUN_CLI(argv)


def _pid(world: str) -> int:
    return int(Path(world).with_suffix(".pid").read_text())


@pytest.fixture
def traced(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(worker, "run_cli", _tracing)  # the workers are forked: the patch reaches them


def test_workers_run_many_jobs_and_a_killed_one_is_replaced(traced, sweep_file, world_copy, tmp_path: Path) -> None:
    worlds = [world_copy(n) for n in ("a.yaml", "kill.yaml", "b.yaml", "c.yaml")]
    path = sweep_file([{"command": "classes", "worlds": worlds, "options": {"k": 1, "no_plot": True}}])
    report = run_sweep(path, out=tmp_path / "out", workers=1)
    status = {Path(r["world"]).name: r["status"] for r in report.rows}
    assert status == {"a.yaml": "ok", "kill.yaml": "failed", "b.yaml": "ok", "c.yaml": "ok"}
    a, killed, b, c = (_pid(w) for w in worlds)
    assert a == killed != os.getpid()  # one worker ran the first two jobs ...
    assert b == c != killed  # ... and its replacement the rest
    assert "SIGKILL" in next(r["message"] for r in report.rows if r["status"] == "failed")


def test_a_job_may_start_processes(traced, sweep_file, world_copy, tmp_path: Path) -> None:
    spawn = world_copy("spawn.yaml")
    report = run_sweep(sweep_file([{"command": "classes", "worlds": [spawn], "options": {"k": 1, "no_plot": True}}]),
                       out=tmp_path / "out", workers=1)
    assert report.exit_code == 0, report.rows[0]["message"]
    assert Path(spawn).with_suffix(".child").read_text() == "child ran"


def test_peak_memory_is_each_jobs_own(traced, sweep_file, world_copy, tmp_path: Path) -> None:
    worlds = [world_copy("big.yaml"), world_copy("small.yaml")]
    report = run_sweep(sweep_file([{"command": "classes", "worlds": worlds, "options": {"k": 1, "no_plot": True}}]),
                       out=tmp_path / "out", workers=1)
    peak = {Path(r["world"]).name: r["peak_mib"] for r in report.rows}
    assert _pid(worlds[0]) == _pid(worlds[1])  # the same worker ran both
    assert peak["big.yaml"] > BIG_MIB
    if Path("/proc/self/clear_refs").exists():
        assert peak["small.yaml"] < peak["big.yaml"] - BIG_MIB / 2
