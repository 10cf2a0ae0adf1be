"""The results table: one row per job, read back from its run folder.

``results.csv`` is written with the standard library; ``results.parquet`` with pyarrow (the
``parquet`` extra; without it only the CSV is written, which holds the same rows). Both have the
columns and types of ``TYPES``: ``from_csv`` reads the CSV back into exactly the values that the
Parquet file holds.
"""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path
from typing import Any

from topocli.batch.expand import Job
from topocli.batch.folder import write_atomic

TYPES: dict[str, type] = {
    "job_id": str, "command": str, "world": str, "options": str, "seed": int, "scen_file": str, "scen_row": int,
    "bucket": int, "status": str, "exit_code": int, "cost": float, "optimal_length": float, "optimal_match": bool,
    "states": int, "seconds": float, "peak_mib": float, "attempts": int, "message": str, "path": str,
}
"""Column -> type of its values (every column may be empty: ``None``)."""
COLUMNS = tuple(TYPES)
MATCH_RTOL = 1e-6
"""Relative tolerance between a ``.scen`` row's optimal length and the cheapest class's cost."""


def _read(path: Path) -> dict[str, Any]:
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}


def _number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def cheapest_cost(plan: dict[str, Any]) -> float | None:
    """Cost of the cheapest class (``classes``) or trajectory (``plan-trajectory``), else the
    plan's own ``cost`` (``separate``); ``None`` for results without one (``tow``, ``explore``)."""
    listed = [item for key in ("classes", "trajectories") for item in plan.get(key) or [] if isinstance(item, dict)]
    costs = [item["cost"] for item in listed if _number(item.get("cost"))]
    if costs:
        return float(min(costs))
    cost = plan.get("cost")
    return float(cost) if _number(cost) else None


def states(plan: dict[str, Any]) -> int | None:
    """Expanded search states (``stats.expanded`` of ``classes``, ``stats.states_expanded`` of
    ``separate``, or their sum over per-search lists)."""
    stats = plan.get("stats") if isinstance(plan.get("stats"), dict) else {}
    value = stats.get("expanded", stats.get("states_expanded"))
    if isinstance(value, list):
        value = sum(v for v in value if isinstance(v, int))
    return value if isinstance(value, int) else None


def must_match(job: Job) -> bool:
    """A ``.scen`` row run by ``classes`` with 8-connectivity (no corner cutting), whose cheapest
    class must cost exactly the row's optimal length."""
    return job.scen is not None and job.command == ("classes",) and str(job.options.get("connectivity")) == "8"


def row(job: Job, outcome: dict[str, Any], run: Path) -> dict[str, Any]:
    """The table row of one job."""
    plan = _read(run / "plan.json") if outcome.get("completed") else {}
    manifest = _read(run / "manifest.json") if outcome.get("completed") else {}
    cost = cheapest_cost(plan)
    optimal = job.scen["optimal"] if job.scen else None
    match = None
    if must_match(job):
        match = cost is not None and abs(cost - optimal) <= MATCH_RTOL * max(1.0, abs(optimal))
    shown = {k: v for k, v in job.options.items() if not (job.scen and k in ("start", "goal"))}
    return {
        "job_id": job.id, "command": " ".join(job.command), "world": job.world,
        "options": json.dumps(shown, sort_keys=True), "seed": _int(job.options.get("seed")),
        "scen_file": job.scen["file"] if job.scen else None, "scen_row": job.scen["row"] if job.scen else None,
        "bucket": job.scen["bucket"] if job.scen else None,
        "status": plan.get("status") if outcome.get("completed") else "failed",
        "exit_code": outcome.get("exit_code"), "cost": cost, "optimal_length": optimal, "optimal_match": match,
        "states": states(plan), "seconds": manifest.get("wall_time_s"), "peak_mib": outcome.get("peak_mib"),
        "attempts": outcome.get("attempts"), "message": outcome.get("message") or None,
        "path": str(run) if outcome.get("completed") else None,
    }


def _int(value: Any) -> int | None:
    try:
        return None if value is None or isinstance(value, bool) else int(value)
    except (TypeError, ValueError):
        return None


def to_csv(rows: list[dict[str, Any]]) -> str:
    """CSV text (empty cells for missing values)."""
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=COLUMNS, lineterminator="\n")
    writer.writeheader()
    for r in rows:
        writer.writerow({k: ("" if r[k] is None else r[k]) for k in COLUMNS})
    return buffer.getvalue()


def _cell(text: str, kind: type) -> Any:
    if text == "":
        return None
    if kind is bool:
        return {"True": True, "False": False}[text]
    return kind(text)


def from_csv(text: str) -> list[dict[str, Any]]:
    """The rows of a ``results.csv``, each value of its column's type (``None`` for an empty
    cell; a text column's empty string reads as ``None`` too)."""
    return [{k: _cell(r[k], TYPES[k]) for k in COLUMNS} for r in csv.DictReader(io.StringIO(text))]


def to_parquet(rows: list[dict[str, Any]], path: Path) -> bool:
    """Write ``path`` (atomically) with pyarrow if it is installed, with the columns and types of
    ``TYPES``; ``False`` when it is not (and an older ``path`` is removed: it would be stale)."""
    try:
        import pyarrow as pa  # lazy: optional extra, and only the end of a batch needs it
        import pyarrow.parquet as pq
    except ImportError:
        path.unlink(missing_ok=True)
        return False
    arrow = {str: pa.string(), int: pa.int64(), float: pa.float64(), bool: pa.bool_()}
    schema = pa.schema([(k, arrow[t]) for k, t in TYPES.items()])
    clean = [{k: (None if r[k] == "" and TYPES[k] is str else r[k]) for k in COLUMNS} for r in rows]
    sink = pa.BufferOutputStream()
    pq.write_table(pa.Table.from_pylist(clean, schema=schema), sink)
    write_atomic(path, sink.getvalue().to_pybytes())
    return True
