"""Shared fixtures of the separate tests: a small two-robot world (YAML text and World) and the `separate` typer app."""

from __future__ import annotations

import pytest
import typer
import yaml

from topocli.commands import separate as cmd
from topocli.world.model import World

SMALL = """
name: small
workspace: {xmin: 0, ymin: 0, xmax: 16, ymax: 16}
grid: {resolution: 1.0, connectivity: 8}
obstacles:
  - {id: R1, kind: red, type: disk, center: [4.3, 5.2], radius: 1.4}
  - {id: R2, kind: red, type: disk, center: [11.6, 11.3], radius: 1.5}
  - {id: B3, kind: blue, type: polygon, points: [[3.0, 10.0], [6.0, 10.0], [6.0, 12.5], [3.0, 12.5]]}
  - {id: B4, kind: blue, type: disk, center: [11.4, 4.6], radius: 1.3}
robots:
  - {id: a, start: [6.5, 8.2]}
  - {id: b, start: [9.5, 8.2]}
cable: [[6.5, 8.2], [8.0, 7.4], [9.5, 8.2]]
"""


@pytest.fixture(scope="session")
def small_text() -> str:
    """The small world as YAML text (tests derive bad variants from it with str.replace)."""
    return SMALL


@pytest.fixture(scope="session")
def small_world() -> World:
    """The small world, validated (shared: tests must not mutate it)."""
    return World.model_validate(yaml.safe_load(SMALL))


@pytest.fixture(scope="session")
def app() -> typer.Typer:
    a = typer.Typer()
    cmd.register(a)

    @a.command("noop")
    def _noop() -> None:  # a second command keeps typer in multi-command mode
        pass

    return a
