"""What every segmenter returns, and the protocol it follows."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol, Sequence, runtime_checkable

import numpy as np

from .. import _core

__all__ = ["Mask", "Segmenter"]


@dataclass
class Mask:
    """One instance: the index of the camera whose image it is in, its pixels (a boolean
    H x W image, rows = v), the class id (COCO: 0 = person) and the score in [0, 1]."""

    camera: int
    pixels: np.ndarray
    class_id: int = 0
    score: float = 1.0

    def to_core(self) -> _core.InstanceMask:
        return _core.InstanceMask(int(self.camera), np.ascontiguousarray(self.pixels, dtype=bool), int(self.class_id),
                                  float(self.score))


@runtime_checkable
class Segmenter(Protocol):
    """Instance segmentation of one image per camera, taken at one instant."""

    def segment(self, images: Sequence[Any]) -> list[Mask]:
        """Masks of every image; ``Mask.camera`` is the image's index in ``images``."""
        ...
