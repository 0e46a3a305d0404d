"""Camera masks as an instance segmenter gives them (``sim.camera_masks: detector``): a
score per person that falls with the person's size in the image and with how much of it
is hidden, and a ragged mask edge.

The score of a person whose unoccluded silhouette is ``h`` pixels tall and of which a
fraction ``f`` is visible is

    score = sigmoid(slope * min(ln(h / h50), ln(f / f50)) + e),   e ~ N(0, noise^2),

so the weaker cue decides: a fully visible person ``h50`` pixels tall
(``sim.camera_score_height``), or a large one of which ``f50`` is visible
(``sim.camera_score_visible``), scores 0.5 on average. The
segmenter's threshold (``perception.segmenter_conf``) then drops the low scores: far,
small and mostly hidden people are missed more often, as a detector misses them.

The visible fraction is that of the rows times that of the columns the person's mask
spans, against the rows and columns its unoccluded bounding box would span within the
image: a desk hiding the legs takes rows, a door jamb takes columns, and a person cut by the
image border is not counted as hidden (the next camera sees the rest).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..config import SimConfig
from ..raster import dilate

__all__ = ["DetectorMasks", "person_box"]


def person_box(cylinders: list, world_to_camera: np.ndarray, K: np.ndarray, shape: tuple) -> tuple | None:
    """The unoccluded image box of one person's cylinders: (height_px, rows, cols), the
    full apparent height [px] and the rows and columns the box spans inside the image; None
    when the person is behind the camera. ``world_to_camera``: the camera's pose inverted."""
    f, cx, cy = K[0, 0], K[0, 2], K[1, 2]
    u_lo = v_lo = np.inf
    u_hi = v_hi = -np.inf
    for c in cylinders:
        x, y, z = world_to_camera[:3, :3] @ np.array([c.center[0], c.center[1], 0.0]) + world_to_camera[:3, 3]
        if z <= c.radius:
            return None
        u_lo, u_hi = min(u_lo, cx + f * (x - c.radius) / z), max(u_hi, cx + f * (x + c.radius) / z)
        # y points down in the optical frame: the floor is at +y, a height b at y - b.
        v_lo, v_hi = min(v_lo, cy + f * (y - c.height) / z), max(v_hi, cy + f * (y - c.bottom) / z)
    height, width = shape
    rows = max(0.0, min(v_hi, height) - max(v_lo, 0.0))
    cols = max(0.0, min(u_hi, width) - max(u_lo, 0.0))
    return v_hi - v_lo, rows, cols


@dataclass(frozen=True)
class DetectorMasks:
    """The ``sim.camera_score_*`` and ``sim.camera_edge_jitter_px`` settings."""

    height_px: float
    visible: float
    slope: float
    noise: float
    edge_jitter_px: int

    @classmethod
    def from_config(cls, sim: SimConfig) -> "DetectorMasks":
        return cls(sim.camera_score_height, sim.camera_score_visible, sim.camera_score_slope, sim.camera_score_noise,
                   sim.camera_edge_jitter_px)

    def score(self, mask: np.ndarray, box: tuple | None, rng: np.random.Generator) -> float:
        """The detector's score in (0, 1) of a person seen as ``mask`` (the whole image, or a
        part of it that holds all the mask's pixels) whose unoccluded box is ``box``
        (``person_box``)."""
        if box is None or not mask.any():
            return 0.0
        full_height, rows, cols = box
        seen_rows = np.count_nonzero(mask.any(axis=1))
        seen_cols = np.count_nonzero(mask.any(axis=0))
        visible = min(1.0, seen_rows / max(rows, 1.0)) * min(1.0, seen_cols / max(cols, 1.0))
        z = self.slope * min(np.log(full_height / self.height_px), np.log(visible / self.visible))
        z += rng.normal(0.0, self.noise) if self.noise else 0.0
        return float(1.0 / (1.0 + np.exp(-z)))

    def jitter(self, mask: np.ndarray, rng: np.random.Generator, bounds: tuple | None = None) -> np.ndarray:
        """The mask with each pixel within ``edge_jitter_px`` of its edge, inside or out, set
        at random (half of them on). ``bounds`` (top, bottom, left, right) [px, end
        exclusive], where the caller knows them, are the rows and columns that hold all of
        the mask's pixels, and spare a search of the whole image."""
        r = self.edge_jitter_px
        if r == 0 or (bounds is None and not mask.any()):
            return mask
        if bounds is None:
            rows, cols = np.nonzero(mask)
            bounds = (rows.min(), rows.max() + 1, cols.min(), cols.max() + 1)
        top, left = max(bounds[0] - r, 0), max(bounds[2] - r, 0)
        bottom, right = bounds[1] + r, bounds[3] + r
        window = mask[top:bottom, left:right]
        band = dilate(window, r) & dilate(~window, r)
        ragged = np.where(band, rng.uniform(size=window.shape) < 0.5, window)
        out = mask.copy()
        out[top:bottom, left:right] = ragged
        return out
