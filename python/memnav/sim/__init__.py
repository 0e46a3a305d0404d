"""Simulation helpers."""

from .raster_lidar import RasterLidar

__all__ = ["RasterLidar"]
