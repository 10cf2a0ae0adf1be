"""topocli: robot motion planning under topological constraints."""

__version__ = "0.1.0"
