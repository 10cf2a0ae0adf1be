"""Sweep expansion: products, seeds, .scen rows, stable ids, and bad input (exit 2, nothing written)."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from topocli.batch.expand import expand
from topocli.batch.model import Sweep
from topocli.cli import app
from topocli.errors import InputError


def _sweep(jobs: list[dict]) -> Sweep:
    return Sweep.model_validate({"name": "t", "jobs": jobs})


def test_product_and_flags() -> None:
    jobs = expand(_sweep([{"command": "classes", "worlds": ["maps/fig2_3.yaml", "maps/two_blocks.yaml"],
                           "options": {"k": [1, 2, 3], "invariant": ["homotopy", "homology"], "no_plot": True}}]))
    assert len(jobs) == 12
    assert len({j.id for j in jobs}) == 12
    assert jobs[0].argv == ["classes", "maps/fig2_3.yaml", "--k", "1", "--invariant", "homotopy", "--no-plot"]


def test_ids_do_not_depend_on_order_or_names(world_copy) -> None:
    a = {"command": "classes", "worlds": ["maps/fig2_3.yaml"], "options": {"k": [1, 2]}}
    b = {"command": "classes", "worlds": ["maps/two_blocks.yaml"], "options": {"k": 1}}
    forward = {j.id for j in expand(_sweep([a, b]))}
    backward = {j.id for j in expand(_sweep([b, a]))}
    assert forward == backward
    same_bytes = world_copy("other_name.yaml", distinct=False)
    assert {j.id for j in expand(_sweep([{**a, "worlds": [same_bytes]}]))} <= forward


def test_id_changes_with_file_contents(world_copy) -> None:
    path = Path(world_copy("w.yaml"))
    spec = {"command": "classes", "worlds": [str(path)], "options": {"k": 1}}
    before = expand(_sweep([spec]))[0].id
    path.write_text(path.read_text() + "\n# changed\n")
    assert expand(_sweep([spec]))[0].id != before


def test_seeds_and_scen_rows() -> None:
    jobs = expand(_sweep([{"command": "tow aerial", "worlds": ["maps/tow/aerial_n2.yaml"], "seeds": [0, 1, 2]}]))
    assert [j.options["seed"] for j in jobs] == [0, 1, 2]
    assert jobs[0].argv[:3] == ["tow", "aerial", "maps/tow/aerial_n2.yaml"]
    rows = expand(_sweep([{"command": "classes", "scen": {"file": "maps/sweeps/arena.map.scen", "buckets": [0, 5]},
                           "options": {"connectivity": 8}}]))
    assert rows and all(0 <= j.scen["bucket"] <= 5 for j in rows)
    assert all(j.world.endswith("arena.map") and "--start" in j.args for j in rows)
    sample = expand(_sweep([{"command": "classes", "scen": {"file": "maps/sweeps/*.scen", "sample": 4,
                                                              "sample_seed": 5}}]))
    assert len(sample) == 4
    assert [j.id for j in sample] == [j.id for j in expand(_sweep([{"command": "classes", "scen": {
        "file": "maps/sweeps/*.scen", "sample": 4, "sample_seed": 5}}]))]


BAD = [
    ({"command": "classes", "worlds": ["maps/nope.yaml"]}, "matches no file"),
    ({"command": "classes", "worlds": ["maps/nope*.yaml"]}, "matches no file"),
    ({"command": "frobnicate", "worlds": ["maps/fig2_3.yaml"]}, "unknown or unbatchable subcommand"),
    ({"command": "tow", "worlds": ["maps/fig2_3.yaml"]}, "unknown or unbatchable subcommand"),
    ({"command": "classes", "worlds": ["maps/fig2_3.yaml"], "options": {"kk": 2}}, "no option 'kk'"),
    ({"command": "classes", "worlds": ["maps/fig2_3.yaml"], "options": {"k": []}}, "empty"),
    ({"command": "classes", "worlds": ["maps/fig2_3.yaml"], "options": {"k": "many"}}, "valid integer"),
    ({"command": "classes", "worlds": ["maps/fig2_3.yaml"], "options": {"out": "x"}}, "set by the batch"),
    ({"command": "classes", "worlds": ["maps/fig2_3.yaml"], "seeds": [1]}, "takes no --seed"),
    ({"command": "classes", "scen": {"file": "maps/sweeps/arena.map.scen", "buckets": [900, 901]}}, "no row"),
]


@pytest.mark.parametrize("spec, words", BAD)
def test_bad_job_names_the_job(spec: dict, words: str) -> None:
    good = {"command": "classes", "worlds": ["maps/fig2_3.yaml"]}
    with pytest.raises(InputError) as err:
        expand(_sweep([good, spec]), "s.yaml")
    assert "jobs[1]" in err.value.render() and words in err.value.render()


def test_cli_bad_input_exit_2_nothing_written(sweep_file, tmp_path: Path) -> None:
    path = sweep_file([{"command": "classes", "worlds": ["maps/fig2_3.yaml"], "options": {"k": [1, 2]}},
                       {"command": "classes", "worlds": ["maps/missing.yaml"]}])
    out = tmp_path / "batch"
    res = CliRunner().invoke(app, ["batch", str(path), "--out", str(out)])
    assert res.exit_code == 2
    assert "jobs[1]" in res.output and "missing.yaml" in res.output
    assert len(res.output.strip().splitlines()) == 1
    assert not out.exists()


def test_cli_bad_sweep_field(sweep_file, tmp_path: Path) -> None:
    path = tmp_path / "s.yaml"
    path.write_text("name: t\njobs:\n  - command: classes\n    wrlds: [a]\n")
    res = CliRunner().invoke(app, ["batch", str(path), "--out", str(tmp_path / "b")])
    assert res.exit_code == 2 and "wrlds" in res.output
    assert not (tmp_path / "b").exists()


def test_dry_run_lists_jobs(sweep_file, tmp_path: Path) -> None:
    path = sweep_file([{"command": "classes", "worlds": ["maps/fig2_3.yaml"], "options": {"k": [1, 2, 3]}}])
    res = CliRunner().invoke(app, ["batch", str(path), "--dry-run", "--out", str(tmp_path / "b")])
    assert res.exit_code == 0
    assert res.output.count("to run") == 3
    assert not (tmp_path / "b").exists()
