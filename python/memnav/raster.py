"""Binary raster morphology shared by the simulator and the pictures."""

from __future__ import annotations

import numpy as np

__all__ = ["dilate"]


def dilate(mask: np.ndarray, steps: int = 1) -> np.ndarray:
    """The boolean image grown by ``steps`` cells into its 4-neighbours (a copy)."""
    out = np.asarray(mask, dtype=bool).copy()
    for _ in range(steps):
        grown = out.copy()
        grown[1:] |= out[:-1]
        grown[:-1] |= out[1:]
        grown[:, 1:] |= out[:, :-1]
        grown[:, :-1] |= out[:, 1:]
        out = grown
    return out
