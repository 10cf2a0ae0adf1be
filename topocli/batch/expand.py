"""A sweep's jobs: worlds (globs), option products, seeds and ``.scen`` rows, each with a stable id.

Every job is checked against the command's own options (the typer/click command the CLI runs)
before anything is written, so a sweep either expands completely or fails with one message naming
the job. A job's id hashes its subcommand, the contents of its input files and its options, so a
job's folder name never depends on the order or the time of the run.
"""

from __future__ import annotations

import glob
import hashlib
import itertools
import json
import os
import random
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from topocli.batch.model import JobSpec, ScenSelect, Sweep
from topocli.batch.scen import ScenRow, read_scen
from topocli.batch.worker import click_app
from topocli.errors import InputError

NOT_BATCHABLE = frozenset({"signature", "validate", "schema", "batch"})
"""Subcommands that write no run folder (or would recurse)."""
RESERVED = frozenset({"out", "json"})
"""Options the batch sets itself: every job writes ``jobs/<id>/`` and prints nothing."""


@dataclass(frozen=True)
class Job:
    """One run: ``topocli <command> <world> <args> --out <batch>/jobs/<id>``."""

    id: str
    spec: int
    command: tuple[str, ...]
    world: str
    inputs: tuple[str, ...]
    input_sha256: tuple[str, ...]
    args: tuple[str, ...]
    options: dict[str, Any] = field(hash=False, compare=False)
    scen: dict[str, Any] | None = field(default=None, hash=False, compare=False)

    @property
    def argv(self) -> list[str]:
        """The command line after ``topocli``, without ``--out``."""
        return [*self.command, self.world, *self.args]

    def label(self) -> str:
        """Short human name: ``jobs[i] classes arena.map k=5``."""
        opts = " ".join(f"{k}={v}" for k, v in self.options.items())
        return f"jobs[{self.spec}] {' '.join(self.command)} {Path(self.world).name} {opts}".rstrip()


def cli_command(words: tuple[str, ...]):  # noqa: ANN201 - the click command
    """The click command that ``topocli <words>`` runs, or ``None``."""
    node: Any = click_app()
    for word in words:
        sub = getattr(node, "commands", {}).get(word)
        if sub is None:
            return None
        node = sub
    return node if not hasattr(node, "commands") else None


def _option(cmd: Any, key: str) -> Any:
    names = {f"--{key.replace('_', '-')}", f"-{key}", key if key.startswith("-") else ""}
    for param in cmd.params:
        if getattr(param, "param_type_name", "") == "option" and names & set(param.opts + param.secondary_opts):
            return param
    return None


def _flag(param: Any, key: str, value: Any) -> list[str]:
    """Command-line words for one option value (a bool flag is given or left out)."""
    name = next((o for o in param.opts if o.startswith("--")), param.opts[0])
    if getattr(param, "is_flag", False):
        if not isinstance(value, bool):
            raise ValueError(f"option {key!r} is a flag: give true or false, not {value!r}")
        off = param.secondary_opts[:1]  # a --x/--no-x pair: false is said explicitly
        return [name] if value else off
    if getattr(param, "multiple", False) and isinstance(value, list):
        return [w for v in value for w in (name, _text(v))]
    if isinstance(value, (list, dict)):
        raise ValueError(f"option {key!r} takes one value, not {value!r}")
    return [] if value is None else [name, _text(value)]


def _text(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    return repr(value) if isinstance(value, float) else str(value)


def _files(patterns: list[str], where: str) -> list[Path]:
    found: list[Path] = []
    for pattern in patterns:
        hits = sorted(glob.glob(pattern)) if glob.has_magic(pattern) else ([pattern] if Path(pattern).is_file() else [])
        if not hits:
            raise ValueError(f"{where} {pattern!r} matches no file")
        found += [Path(h) for h in hits]
    return found


def _scen_rows(select: ScenSelect) -> list[tuple[Path, ScenRow]]:
    rows = [(path, row) for path in _files([select.file], "scen") for row in read_scen(path)]
    if select.buckets is not None:
        lo, hi = select.buckets
        rows = [(p, r) for p, r in rows if lo <= r.bucket <= hi]
    if select.sample is not None and select.sample < len(rows):
        picked = sorted(random.Random(select.sample_seed).sample(range(len(rows)), select.sample))
        rows = [rows[i] for i in picked]
    if not rows:
        raise ValueError(f"scen {select.file!r} has no row in buckets {select.buckets}")
    return rows


def _map_of(row: ScenRow, scen_file: Path, worlds: list[Path]) -> Path:
    name = Path(row.map).name
    if worlds:
        for w in worlds:
            if w.name == name:
                return w
        raise ValueError(f"{scen_file} row {row.index} names map {row.map!r}, which is not among the job's worlds")
    for candidate in (scen_file.parent / row.map, scen_file.parent / name):
        if candidate.is_file():
            return Path(os.path.normpath(candidate))
    raise ValueError(f"{scen_file} row {row.index} names map {row.map!r}, not found beside the .scen file")


def _products(spec: JobSpec) -> list[dict[str, Any]]:
    options = dict(spec.options)
    if spec.seeds is not None:
        if "seed" in options:
            raise ValueError("give the seed either in `seeds` or in `options`, not both")
        options["seed"] = list(spec.seeds)
    axes = []
    for key, value in options.items():
        values = value if isinstance(value, list) else [value]
        if not values:
            raise ValueError(f"option {key!r} is an empty list: the product of the options is empty")
        axes.append([(key, v) for v in values])
    return [dict(combo) for combo in itertools.product(*axes)]


def file_inputs(world: Path) -> list[Path]:
    """The files a run on ``world`` reads (a map_server YAML's image too): hashed into the id."""
    from topocli.commands.common import world_inputs  # the CLI's own rule for the run's inputs

    return world_inputs(world)


def job_id(command: tuple[str, ...], input_sha256: list[str], options: dict[str, Any]) -> str:
    """16 hex digits of sha256 over the subcommand, the input files' contents and the options."""
    text = json.dumps({"command": list(command), "inputs": input_sha256, "options": options},
                      sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _sha256(path: Path, cache: dict[Path, str]) -> str:
    from topocli.runs import sha256_of

    if path not in cache:
        cache[path] = sha256_of(path)
    return cache[path]


def expand_spec(number: int, spec: JobSpec, cache: dict[Path, str]) -> list[Job]:
    """The jobs of one sweep entry (``ValueError`` with the reason when it is not runnable)."""
    words = tuple(spec.command.split(" "))
    cmd = None if words[0] in NOT_BATCHABLE else cli_command(words)
    if cmd is None:
        raise ValueError(f"unknown or unbatchable subcommand {spec.command!r} (e.g. classes, plan-trajectory, "
                         "separate, 'tow ground', 'tow aerial')")
    for key in spec.options:
        if key in RESERVED:
            raise ValueError(f"option {key!r} is set by the batch itself (every job writes jobs/<id>/)")
        if _option(cmd, key) is None:
            raise ValueError(f"{spec.command} has no option {key!r}")
    if spec.seeds is not None and _option(cmd, "seed") is None:
        raise ValueError(f"{spec.command} takes no --seed, so `seeds` cannot be swept")
    worlds = _files(spec.worlds, "world") if spec.worlds else []
    if spec.scen is None:
        if not worlds:
            raise ValueError("no worlds: give `worlds` (paths or globs) or `scen`")
        places: list[tuple[Path, dict[str, Any], dict[str, Any] | None]] = [(w, {}, None) for w in worlds]
    else:
        select = ScenSelect(file=spec.scen) if isinstance(spec.scen, str) else spec.scen
        if {"start", "goal"} & set(spec.options) or _option(cmd, "start") is None:
            raise ValueError("`scen` sets --start and --goal from each row: the command must take them and "
                             "the options must not")
        places = []
        for scen_file, row in _scen_rows(select):
            sx, sy = row.world_point(row.start)
            gx, gy = row.world_point(row.goal)
            places.append((_map_of(row, scen_file, worlds), {"start": f"{sx},{sy}", "goal": f"{gx},{gy}"},
                           {"file": str(scen_file), "row": row.index, "bucket": row.bucket,
                            "optimal": row.optimal}))
    jobs = []
    for world, extra, scen in places:
        inputs = file_inputs(world)
        shas = [_sha256(p, cache) for p in inputs]
        for combo in _products(spec):
            options = {**combo, **extra}
            args = [w for key, value in options.items() for w in _flag(_option(cmd, key), key, value)]
            try:  # the command's own parser and types: a bad value fails here, not in a worker
                cmd.make_context(words[-1], [str(world), *args])
            except Exception as exc:  # noqa: BLE001 - click's UsageError/BadParameter family
                message = exc.format_message() if hasattr(exc, "format_message") else str(exc)
                raise ValueError(f"{' '.join(args)}: {message}") from None
            jobs.append(Job(job_id(words, shas, options), number, words, str(world), tuple(map(str, inputs)),
                            tuple(shas), tuple(args), options, scen))
    return jobs


def expand(sweep: Sweep, sweep_file: str = "sweep") -> list[Job]:
    """Every job of a sweep, in sweep order, each id once (a repeated job runs once).

    Raises
    ------
    InputError
        A job names a missing file, an unknown subcommand or option, a bad option value, or has
        an empty product; the message names the job (``jobs[i]``).
    """
    cache: dict[Path, str] = {}
    jobs: dict[str, Job] = {}
    for number, spec in enumerate(sweep.jobs):
        try:
            for job in expand_spec(number, spec, cache):
                jobs.setdefault(job.id, job)
        except (ValueError, InputError) as exc:
            message = exc.render() if isinstance(exc, InputError) else str(exc)
            raise InputError(message, file=sweep_file, field=f"jobs[{number}] ({spec.command})",
                             hint="fix that job; nothing was run or written") from None
    return list(jobs.values())
