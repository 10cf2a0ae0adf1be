"""Helpers of the batch tests: small sweeps over bundled worlds, written into tmp_path."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(autouse=True)
def _at_root(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(ROOT)  # sweep paths are relative to the working directory, as on the command line


@pytest.fixture
def sweep_file(tmp_path: Path):
    """Write a sweep (name, jobs) to tmp_path and return its path."""

    def write(jobs: list[dict], name: str = "t", file: str = "sweep.yaml") -> Path:
        path = tmp_path / file
        path.write_text(yaml.safe_dump({"name": name, "jobs": jobs}), encoding="utf-8")
        return path

    return write


@pytest.fixture
def world_copy(tmp_path: Path):
    """Copy a bundled world to tmp_path under a new name."""

    def copy(name: str, source: str = "maps/fig2_3.yaml", distinct: bool = True) -> str:
        """``distinct``: add a comment naming the copy, so that its job id differs (ids hash contents)."""
        target = tmp_path / name
        shutil.copyfile(ROOT / source, target)
        if distinct:
            target.write_text(target.read_text() + f"\n# copy {name}\n")
        return str(target)

    return copy
