"""The camera branch of the people perception: segmenters that turn images into person
instance masks. ``UltralyticsSegmenter`` runs a YOLO segmentation model (weights from a
path, never downloaded); ``SimSegmenter`` passes on the simulator's noisy masks."""

from .segmenter import Mask, Segmenter
from .sim_segmenter import SimSegmenter
from .ultralytics_segmenter import UltralyticsSegmenter

__all__ = ["Mask", "Segmenter", "SimSegmenter", "UltralyticsSegmenter"]
