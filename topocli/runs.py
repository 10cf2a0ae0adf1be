"""Versioned run folders: plan.json, plot(s), manifest.json and the inputs as read.

A folder is assembled under a hidden temporary name beside its final place and
renamed when complete, so an interrupted run never looks finished, and an
existing folder is never overwritten.
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import json
import math
import os
import platform
import re
import secrets
import shutil
import subprocess
import sys
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from pydantic import BaseModel

from topocli import __version__
from topocli.errors import InputError

FLOAT_DIGITS = 6
_PACKAGES = ("numpy", "scipy", "shapely", "networkx", "pydantic", "typer", "cvxpy", "clarabel",
             "matplotlib", "pyyaml", "pyscipopt", "numba")

INVOCATION: list[str] = []
"""The command line as the user gave it (``topocli`` and its arguments), recorded in the manifest
as ``argv``; set by the entry point (``topocli.__main__.main``) and by ``make demo``. Empty when
the app is called some other way, and then ``sys.argv`` is recorded."""


def round_floats(value: Any, digits: int = FLOAT_DIGITS) -> Any:
    """Round every float inside nested lists/dicts so that goldens are stable.

    Parameters
    ----------
    value
        A JSON-able structure.
    digits
        Decimal places kept.

    Returns
    -------
    Any
        The same structure with floats rounded (``-0.0`` written as ``0.0``; NaN and
        infinities as ``None``, since JSON has no such numbers).
    """
    if isinstance(value, float):
        if not math.isfinite(value):
            return None
        r = round(value, digits)
        return 0.0 if r == 0 else r
    if isinstance(value, dict):
        return {k: round_floats(v, digits) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [round_floats(v, digits) for v in value]
    return value


def result_json(result: "BaseModel") -> str:
    """Serialize a result model deterministically (rounded floats, fixed key order)."""
    data = round_floats(result.model_dump(mode="json", by_alias=True))
    return json.dumps(data, indent=1, ensure_ascii=False) + "\n"


def sha256_of(path: Path) -> str:
    """Hex sha256 of a file's bytes."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def _git_state(here: Path | None = None) -> dict[str, Any]:
    """The commit and dirtiness of the checkout holding ``here`` (default: the ``topocli``
    package that runs), in one git process (``status --porcelain=v2 --branch`` prints the
    commit as ``# branch.oid``)."""
    here = here or Path(__file__).resolve().parent
    try:
        proc = subprocess.run(["git", "-C", str(here), "status", "--porcelain=v2", "--branch", "--", "."],
                              capture_output=True, text=True, timeout=5)
    except (OSError, subprocess.SubprocessError):
        return {"commit": None, "dirty": None}
    if proc.returncode != 0:
        return {"commit": None, "dirty": None}
    lines = proc.stdout.splitlines()
    oid = next((ln.split()[2] for ln in lines if ln.startswith("# branch.oid ")), None)
    return {"commit": None if oid in (None, "(initial)") else oid,
            "dirty": any(not ln.startswith("#") for ln in lines)}


def _canonical(name: str) -> str:
    return re.sub(r"[-_.]+", "_", name).lower()


def _package_versions() -> dict[str, str | None]:
    """Installed versions of the packages a run may use (``None``: not installed).

    Read from the ``<name>-<version>.dist-info`` folder names on ``sys.path`` (the installed
    metadata's own naming rule, first match in path order, as ``importlib.metadata`` does):
    one directory listing per path entry instead of ``importlib.metadata.version``, which scans
    every distribution once per package (0.1-0.3 s for this list on a loaded machine).
    """
    wanted = {_canonical(n): n for n in _PACKAGES}
    versions: dict[str, str | None] = {n: None for n in _PACKAGES}
    for entry in sys.path:
        try:
            names = os.listdir(entry or ".")
        except OSError:
            continue
        for item in names:
            stem, dot, kind = item.rpartition(".")
            if kind not in ("dist-info", "egg-info") or "-" not in stem:
                continue
            name, _, version = stem.partition("-")
            key = _canonical(name)
            if key in wanted and versions[wanted[key]] is None:
                versions[wanted[key]] = version.partition("-")[0]
    return versions


def check_out_dir(out: Path | None) -> None:
    """Refuse an ``--out`` that is a file or a folder that already holds something."""
    if out is None or not out.exists():
        return
    if not out.is_dir():
        raise InputError(f"{out} is a file, not a folder", field="--out",
                         hint="give the path of a new folder; existing files are never overwritten")
    if any(out.iterdir()):
        raise InputError(f"output folder {out} already exists and is not empty", field="--out",
                         hint="choose a new folder or remove the old one; runs are never overwritten")


def check_creatable(folder: Path, field: str = "--out") -> None:
    """Raise ``InputError`` unless ``folder`` (or its missing parents) can be created.

    The nearest existing ancestor must be a folder in which a sub-folder can actually be made
    (a probe folder is created and removed: this also catches read-only mounts, immutable
    folders and permission rules that ``os.access`` does not see). Nothing is left behind.
    """
    folder = Path(os.path.abspath(folder))
    ancestor = folder if folder.exists() else folder.parent
    while not ancestor.exists():
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise InputError(f"cannot create {folder}: {ancestor} is a file, not a folder", field=field,
                         hint="choose a path whose parent folders are folders")
    probe = ancestor / f".tmp-probe-{secrets.token_hex(4)}"
    try:
        probe.mkdir()
    except OSError as exc:
        raise InputError(f"cannot create {folder}: folder {ancestor} is not writable ({exc.strerror})",
                         field=field, hint="choose a folder you can write to") from None
    probe.rmdir()


def prepare_out_dir(command: str, out: Path | None, root: Path = Path("runs")) -> Path:
    """The run folder a command will write (``out``, or a new name under ``root``), checked
    before any work: not a file, not a non-empty folder, and creatable. Nothing is created."""
    final = out if out is not None else new_run_dir(command, root)
    check_out_dir(final)
    check_creatable(final)
    return final


def new_run_dir(command: str, root: Path = Path("runs")) -> Path:
    """A fresh folder name ``root/<command>/<UTC timestamp>-<random suffix>`` (not created)."""
    stamp = _dt.datetime.now(_dt.timezone.utc).strftime("%Y%m%d-%H%M%S")
    return root / command / f"{stamp}-{secrets.token_hex(3)}"


def write_run(
    command: str,
    result: "BaseModel",
    *,
    inputs: Iterable[Path] = (),
    options: dict[str, Any] | None = None,
    seed: int | None = None,
    wall_time_s: float = 0.0,
    outcome: dict[str, Any] | None = None,
    plots: dict[str, Callable[[Path], None]] | None = None,
    out: Path | None = None,
    root: Path = Path("runs"),
) -> Path:
    """Write a complete run folder atomically and return its final path.

    Parameters
    ----------
    command
        Subcommand name (``classes``, ``separate`` ...): the folder's parent.
    result
        The result model; written as ``plan.json``.
    inputs
        Files the run read; copied into ``inputs/`` and hashed into the manifest.
    options
        The options the run used, recorded in the manifest.
    seed
        The random seed, if the run used randomness.
    wall_time_s
        Wall time of the computation.
    outcome
        Status and exit code, recorded in the manifest.
    plots
        File name -> function that renders a figure to the given path.
    out
        Exact folder to write (``--out``); must not exist or be empty.
    root
        Root of the default layout when ``out`` is None.
    """
    final = out if out is not None else new_run_dir(command, root)
    check_out_dir(final)
    final.parent.mkdir(parents=True, exist_ok=True)
    tmp = final.parent / f".tmp-{final.name}-{secrets.token_hex(4)}"
    tmp.mkdir()
    try:
        (tmp / "plan.json").write_text(result_json(result), encoding="utf-8")
        from topocli.result import measurements  # pydantic: kept out of `topocli --help`'s start-up

        measured = measurements(result)
        if measured:
            if "timings.json" in (plots or {}):
                raise ValueError("a command gave timings.json and measured fields in its result")
            (tmp / "timings.json").write_text(json.dumps(round_floats(measured), indent=1) + "\n", encoding="utf-8")
        input_rows = []
        inputs = [Path(p) for p in inputs]
        if inputs:
            (tmp / "inputs").mkdir()
        for p in inputs:
            dest = tmp / "inputs" / p.name
            shutil.copyfile(p, dest)
            input_rows.append({"path": str(p), "sha256": sha256_of(p)})
        for name, render in (plots or {}).items():
            render(tmp / name)
        manifest = {
            "schema": "topocli.manifest/1",
            "topocli_version": __version__,
            "git": _git_state(),
            "python": platform.python_version(),
            "platform": platform.platform(),
            "packages": _package_versions(),
            "command": command,
            "argv": list(INVOCATION) or list(sys.argv),
            "cwd": os.getcwd(),
            "options": round_floats(options or {}),
            "seed": seed,
            "inputs": input_rows,
            "wall_time_s": round(wall_time_s, 4),
            "created_utc": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
            "outcome": outcome or {},
        }
        (tmp / "manifest.json").write_text(json.dumps(manifest, indent=1, default=str) + "\n",
                                           encoding="utf-8")
        if final.exists():
            if any(final.iterdir()):
                raise InputError(f"output folder {final} appeared while the run was written",
                                 field="--out", hint="choose a new folder")
            final.rmdir()
        os.rename(tmp, final)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return final
