"""``summary.png``: seconds against expanded states (by status), and the status counts."""

from __future__ import annotations

from collections import Counter
from pathlib import Path
from typing import Any


def plot_summary(rows: list[dict[str, Any]], path: Path, title: str) -> None:
    """Draw the two panels of a batch's summary into ``path``."""
    from topocli.plots.common import preload  # lazy: matplotlib, Agg backend

    preload()
    import matplotlib.pyplot as plt

    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    statuses = sorted({r["status"] for r in rows})
    for status in statuses:
        pts = [(r["states"], r["seconds"]) for r in rows if r["status"] == status
               and r["states"] is not None and r["seconds"] is not None]
        if pts:
            left.scatter([p[0] for p in pts], [p[1] for p in pts], s=14, label=status)
    left.set_xlabel("states expanded")
    left.set_ylabel("seconds (compute)")
    if any(r["states"] for r in rows):
        left.set_xscale("symlog")
    if left.get_legend_handles_labels()[0]:
        left.legend(fontsize=8)
    counts = Counter(r["status"] for r in rows)
    right.bar(statuses, [counts[s] for s in statuses], color="tab:gray")
    right.set_ylabel("jobs")
    right.set_title("status counts")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
