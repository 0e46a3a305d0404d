"""Other settings of the people perception, scored on an episode's own sensor data.

Beside the navigator's perception, which steers the robot, each variant is a
``PeoplePerception`` of its own settings that gets the same scans and the same camera masks
along the same path, and a ``DetectionScore`` against the same truth. Their scores differ
only by what the settings do, not by where each would have driven the robot.
"""

from __future__ import annotations

from ..config import MemnavConfig
from ..perception import PeoplePerception
from .detection_score import DetectionScore

__all__ = ["PerceptionVariants"]


class PerceptionVariants:
    """Named perception settings (``{name: MemnavConfig}``, each read for its
    ``perception`` section), fed and scored scan by scan."""

    def __init__(self, variants: dict):
        for name, config in variants.items():
            if not isinstance(config, MemnavConfig):
                raise TypeError(f"perception variant '{name}' must be a MemnavConfig, got {type(config).__name__}")
        self._runs = {name: (PeoplePerception(config.perception), DetectionScore())
                      for name, config in variants.items()}

    def set_masks(self, masks, cameras, stamp: float, sensor_pose) -> None:
        """The masks the navigator's segmenter made of images taken at ``stamp`` [s]."""
        for perception, _ in self._runs.values():
            perception.set_masks(masks, cameras, stamp, sensor_pose)

    def update(self, points, sensor_pose, stamp: float, truth_xy, truth_v, visible, lags=None) -> None:
        """One scan ((N, 3) in the LiDAR frame [m], 4 x 4 LiDAR -> world) at ``stamp`` [s],
        with each point's lag [s] for a de-skewed sweep (``memnav.sweep.point_lags``),
        scored against the true people's centres [m], velocities [m/s] and visibility."""
        for perception, score in self._runs.values():
            score.add(truth_xy, truth_v, visible, perception.update(points, sensor_pose, stamp, lags))

    def summaries(self) -> dict:
        """``{name: DetectionScore.summary()}``."""
        return {name: score.summary() for name, (_, score) in self._runs.items()}
