"""The typer application: every module of ``topocli.commands.COMMAND_MODULES`` adds its
subcommands through ``register(app)``.

Start-up speed matters (a batch tool runs thousands of commands): command modules import only
typer at module level and load their libraries inside the command; rich help formatting is off
(importing rich costs about as much as the rest of the start-up).
"""

from __future__ import annotations

import importlib

import typer

from topocli.commands import COMMAND_MODULES

app = typer.Typer(
    name="topocli",
    help="Plan paths, trajectories and cable configurations in chosen homology/homotopy classes.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)


def command_module(name: str):  # noqa: ANN201 - a module
    """Import ``topocli.commands.<name>``; ``None`` when that module is not part of this build
    (a command still being written on another branch), never when something it imports is missing."""
    try:
        return importlib.import_module(f"topocli.commands.{name}")
    except ModuleNotFoundError as exc:
        if exc.name != f"topocli.commands.{name}":
            raise
        return None


for _name in COMMAND_MODULES:
    _module = command_module(_name)
    if _module is not None:
        _module.register(app)
