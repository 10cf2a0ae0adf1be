"""The Dask executor: a real LocalCluster (scheduler and worker processes) gives the same
plan.json files as the local executor; a worker without the input files gets their bytes."""

from __future__ import annotations

from pathlib import Path

import pytest

from topocli.batch.dask_executor import payload, remote_job
from topocli.batch.expand import expand
from topocli.batch.sweep import load_sweep, run_sweep

pytest.importorskip("distributed")

JOBS = [{"command": "classes", "worlds": ["maps/fig2_3.yaml"], "options": {"k": [1, 2], "no_plot": True}},
        {"command": "classes", "scen": {"file": "maps/sweeps/maze-32-32-2.map.scen", "sample": 1},
         "options": {"k": 1, "connectivity": 8, "no_plot": True}},
        # separate starts processes and a SIGTERM handler of its own: in a Dask worker (daemonic,
        # not the main thread) it must run its searches as threads, with the same plan.json
        {"command": "separate", "worlds": ["maps/separate/grid30.yaml"]}]


def _run_files(folder: Path) -> dict[str, list[str]]:
    return {run.name: sorted(str(p.relative_to(run)) for p in run.rglob("*") if p.is_file())
            for run in (folder / "jobs").iterdir()}


def test_local_and_dask_give_identical_plans(sweep_file, tmp_path: Path) -> None:
    from distributed import LocalCluster

    path = sweep_file(JOBS)
    local = run_sweep(path, out=tmp_path / "local", workers=2)
    # The cheapest real cluster: the scheduler in this process, one worker process (a nanny's
    # child) running the three jobs; benchmarks/batch.py runs two workers.
    with LocalCluster(processes=True, n_workers=1, threads_per_worker=1, dashboard_address=None) as cluster:
        remote = run_sweep(path, out=tmp_path / "dask", executor="dask", scheduler=cluster.scheduler_address)
    assert local.exit_code == remote.exit_code == 0
    assert len(local.jobs) == 4 and [j.id for j in local.jobs] == [j.id for j in remote.jobs]
    assert _run_files(tmp_path / "local") == _run_files(tmp_path / "dask")
    for job in local.jobs:
        a = (tmp_path / "local" / "jobs" / job.id / "plan.json").read_bytes()
        b = (tmp_path / "dask" / "jobs" / job.id / "plan.json").read_bytes()
        assert a == b, job.label()
    assert [r["optimal_match"] for r in remote.rows if r["scen_file"]] == [True]


def test_worker_without_the_files_gets_their_bytes(sweep_file, tmp_path: Path) -> None:
    (job,) = expand(load_sweep(sweep_file([{"command": "classes", "worlds": ["maps/two_blocks.yaml"],
                                            "options": {"k": 1, "no_plot": True}}])))
    elsewhere = ["/nonexistent/place/two_blocks.yaml"]
    answer = remote_job(job.id, job.argv, len(job.command), elsewhere, list(job.input_sha256), payload(job))
    assert answer["outcome"]["completed"]
    assert {"plan.json", "manifest.json", "inputs/two_blocks.yaml"} <= set(answer["files"])
    local = run_sweep(sweep_file([{"command": "classes", "worlds": ["maps/two_blocks.yaml"],
                                   "options": {"k": 1, "no_plot": True}}]), out=tmp_path / "b", workers=1)
    assert (tmp_path / "b" / "jobs" / job.id / "plan.json").read_bytes() == answer["files"]["plan.json"]
    assert local.exit_code == 0


def test_unreachable_scheduler_is_bad_input() -> None:
    from topocli.batch.dask_executor import connect
    from topocli.errors import InputError

    with pytest.raises(InputError, match="--scheduler"):
        connect("tcp://127.0.0.1:9", timeout="2s")


@pytest.mark.slow
def test_cli_unreachable_scheduler_writes_nothing(sweep_file, tmp_path: Path) -> None:
    from typer.testing import CliRunner

    from topocli.cli import app

    path = sweep_file(JOBS[:1])
    res = CliRunner().invoke(app, ["batch", str(path), "--executor", "dask", "--scheduler", "tcp://127.0.0.1:9",
                                   "--out", str(tmp_path / "b")])
    assert res.exit_code == 2 and "--scheduler" in res.output
    assert not (tmp_path / "b").exists()
