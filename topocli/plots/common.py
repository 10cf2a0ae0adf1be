"""What the matplotlib-based plots share: matplotlib imported with the Agg backend (batch's
summary still draws with it; the other plots use Pillow)."""

from __future__ import annotations


def preload() -> None:
    """Import matplotlib (with the Agg backend); run in a thread while compiled code runs."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot  # noqa: F401
