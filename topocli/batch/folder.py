"""The batch folder: where it goes, when an existing one may be resumed, which jobs are done.

```
<batch>/batch.json     the sweep manifest (schema topocli.batch/1)
<batch>/sweep.yaml     the sweep file as read
<batch>/jobs/<id>/     one run folder per job, exactly as the CLI writes it
<batch>/results.csv    one row per job (results.parquet too when pyarrow is installed)
<batch>/summary.png
```
"""

from __future__ import annotations

import datetime as _dt
import json
import os
import secrets
import shutil
from pathlib import Path
from typing import Any

from topocli.batch.expand import Job
from topocli.errors import InputError

MANIFEST = "batch.json"


def default_folder(name: str, root: Path = Path("runs")) -> Path:
    """``runs/batch/<sweep name>-<UTC timestamp>``."""
    stamp = _dt.datetime.now(_dt.timezone.utc).strftime("%Y%m%d-%H%M%S")
    return root / "batch" / f"{name}-{stamp}"


def check_folder(folder: Path, name: str) -> bool:
    """Refuse a folder the batch may not write; ``True`` when it is an earlier run of the same
    sweep (to be resumed). Nothing is created."""
    from topocli.runs import check_creatable

    if folder.exists() and not folder.is_dir():
        raise InputError(f"{folder} is a file, not a folder", field="--out", hint="give the batch folder's path")
    check_creatable(folder)
    if not folder.exists() or not any(folder.iterdir()):
        return False
    manifest = folder / MANIFEST
    try:
        previous = json.loads(manifest.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        raise InputError(f"folder {folder} is not empty and holds no {MANIFEST}", field="--out",
                         hint="choose a new folder, or the batch folder of an earlier run of this sweep") from None
    if previous.get("name") != name:
        raise InputError(f"folder {folder} holds the batch {previous.get('name')!r}, not {name!r}", field="--out",
                         hint="choose a new folder; batch folders are resumed only by the same sweep")
    return True


def previous_outcomes(folder: Path) -> dict[str, dict[str, Any]]:
    """Job id -> outcome record of an earlier run of this batch folder (empty if none)."""
    try:
        data = json.loads((folder / MANIFEST).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    return {j["id"]: j.get("outcome") or {} for j in data.get("jobs", []) if isinstance(j, dict)}


def _normal_argv(argv: list[str], words: int) -> list[str]:
    """argv without ``topocli``, ``--out DIR`` and the world path (which a Dask worker may have
    placed elsewhere): what must match for a run folder to be this job's."""
    rest = list(argv[1:])
    if "--out" in rest:
        i = rest.index("--out")
        del rest[i:i + 2]
    if len(rest) > words:
        rest[words] = "<world>"
    return rest


def is_complete(job: Job, run: Path) -> bool:
    """Whether ``run`` is a complete run folder of ``job``: plan.json and manifest.json exist and
    the manifest's command line and input hashes are the job's."""
    try:
        manifest = json.loads((run / "manifest.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return False
    if not (run / "plan.json").is_file():
        return False
    shas = [row.get("sha256") for row in manifest.get("inputs", [])]
    expected = _normal_argv(["topocli", *job.argv], len(job.command))
    return shas == list(job.input_sha256) and _normal_argv(manifest.get("argv", []), len(job.command)) == expected


def clear_partial(jobs_dir: Path, job: Job) -> None:
    """Remove what a failed or killed attempt of ``job`` left: an incomplete ``jobs/<id>`` and
    ``.tmp-<id>-*`` folders (a SIGKILLed run cannot remove its own)."""
    run = jobs_dir / job.id
    if run.exists() and not is_complete(job, run):
        shutil.rmtree(run)
    for tmp in jobs_dir.glob(f".tmp-{job.id}-*"):
        shutil.rmtree(tmp, ignore_errors=True)


def write_atomic(path: Path, data: bytes | str) -> None:
    """Write ``path`` beside its final name and rename it, so it is never half-written."""
    tmp = path.parent / f".tmp-{path.name}-{secrets.token_hex(4)}"
    try:
        tmp.write_bytes(data.encode("utf-8") if isinstance(data, str) else data)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_run_files(jobs_dir: Path, job_id: str, files: dict[str, bytes]) -> Path:
    """Write a run folder returned by a remote worker (relative path -> bytes) as ``jobs/<id>``,
    assembled under a temporary name and renamed when complete."""
    final = jobs_dir / job_id
    tmp = jobs_dir / f".tmp-{job_id}-{secrets.token_hex(4)}"
    try:
        for rel, data in files.items():
            target = tmp / rel
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_bytes(data)
        os.rename(tmp, final)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return final
