"""The simulator's stand-in for YOLO: the masks the camera rig rendered, with the rig's
noise model already applied (missed people, false masks on static objects, masks that
bleed onto their surroundings; see ``memnav.sim.cameras``)."""

from __future__ import annotations

from typing import Sequence

from .segmenter import Mask

__all__ = ["SimSegmenter"]


class SimSegmenter:
    """``segment(frames)`` takes the rig's ``CameraFrame`` list in place of images and
    returns their masks with their scores, those below ``conf`` dropped as a segmenter's
    threshold drops them."""

    def __init__(self, person_class: int = 0, conf: float = 0.0):
        self.person_class = int(person_class)
        self.conf = float(conf)

    def segment(self, images: Sequence) -> list[Mask]:
        out = []
        for camera, frame in enumerate(images):
            if not hasattr(frame, "masks"):
                raise TypeError(f"SimSegmenter needs the camera rig's CameraFrames; image {camera} is a "
                                f"{type(frame).__name__}")
            out.extend(Mask(camera, m, self.person_class, score)
                       for m, score in zip(frame.masks, frame.scores) if score >= self.conf)
        return out
