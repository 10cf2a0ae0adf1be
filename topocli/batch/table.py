"""The results table: one row per job, read back from its run folder.

``results.csv`` is written with the standard library; ``results.parquet`` only when pyarrow is
installed (it is not a dependency: the CSV holds the same rows).
"""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path
from typing import Any

from topocli.batch.expand import Job

COLUMNS = ("job_id", "command", "world", "options", "seed", "scen_file", "scen_row", "bucket", "status",
           "exit_code", "cost", "optimal_length", "optimal_match", "states", "seconds", "peak_mib", "attempts",
           "message", "path")
MATCH_RTOL = 1e-6
"""Relative tolerance between a ``.scen`` row's optimal length and the cheapest class's cost."""


def _read(path: Path) -> dict[str, Any]:
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}


def cheapest_cost(plan: dict[str, Any]) -> float | None:
    """Cost of the cheapest class (``classes``), else the plan's own ``cost``."""
    costs = [c.get("cost") for c in plan.get("classes") or [] if isinstance(c.get("cost"), (int, float))]
    if costs:
        return min(costs)
    cost = plan.get("cost")
    return cost if isinstance(cost, (int, float)) and not isinstance(cost, bool) else None


def states(plan: dict[str, Any]) -> int | None:
    """Expanded search states (``stats.expanded``, or their sum over per-search lists)."""
    value = (plan.get("stats") or {}).get("expanded")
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
        "options": json.dumps(shown, sort_keys=True), "seed": job.options.get("seed"),
        "scen_file": job.scen["file"] if job.scen else None, "scen_row": job.scen["row"] if job.scen else None,
        "bucket": job.scen["bucket"] if job.scen else None,
        "status": plan.get("status") if outcome.get("completed") else "failed",
        "exit_code": outcome.get("exit_code"), "cost": cost, "optimal_length": optimal, "optimal_match": match,
        "states": states(plan), "seconds": manifest.get("wall_time_s"), "peak_mib": outcome.get("peak_mib"),
        "attempts": outcome.get("attempts"), "message": outcome.get("message") or None,
        "path": str(run) if outcome.get("completed") else None,
    }


def to_csv(rows: list[dict[str, Any]]) -> str:
    """CSV text (empty cells for missing values)."""
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=COLUMNS, lineterminator="\n")
    writer.writeheader()
    for r in rows:
        writer.writerow({k: ("" if r[k] is None else r[k]) for k in COLUMNS})
    return buffer.getvalue()


def to_parquet(rows: list[dict[str, Any]], path: Path) -> bool:
    """Write ``path`` with pyarrow if it is installed; ``False`` (nothing written) otherwise."""
    try:
        import pyarrow as pa  # lazy and optional
        import pyarrow.parquet as pq
    except ImportError:
        return False
    pq.write_table(pa.Table.from_pylist(rows), path)
    return True
