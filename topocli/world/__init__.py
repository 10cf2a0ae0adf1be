"""Input side: the World model, file readers and rasterization."""

from topocli.world.model import DiskObstacle, Grid, PolygonObstacle, Robot, World, Workspace

__all__ = ["DiskObstacle", "Grid", "PolygonObstacle", "Robot", "World", "Workspace"]
