"""Pictures."""

from .grid_plot import plot_grid

__all__ = ["plot_grid"]
