"""Four RGB cameras around the robot (90 degrees each, 360 degrees in all) that render
instance masks of the visible people, with occlusion, through a noise model, and a
flat-shaded RGB picture (drawn when asked for). Their masks are what a YOLO segmenter
would give the perception.

Per camera: intrinsics K (3 x 3, pixels), extrinsics ``camera_to_world`` (4 x 4; optical
frame x right, y down, z forward), the masks (one boolean image per detected person) and
the RGB image (uint8, H x W x 3).

Noise model (seeded, per frame; the ``sim.camera_*`` settings):
- a visible person is missed with probability ``p_miss``;
- with probability ``p_false`` a false mask appears on a visible static object (a patch of
  its pixels the size of a person at that depth), labelled id -1;
- a mask bleeds onto neighbouring pixels (static objects or floor) by ``bleed_px`` pixels
  with probability ``p_bleed``.

With ``sim.camera_masks: detector`` each person's mask also gets a score from its size in
the image and how much of it is hidden, and a ragged edge (``memnav.sim.detector_masks``);
the segmenter's threshold then drops the low scores. Otherwise, and for false masks, the
score is 1.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property, partial
from typing import Any, Callable

import numpy as np

from .. import _core
from ..config import SimConfig
from ..raster import dilate
from .detector_masks import DetectorMasks, person_box

__all__ = ["CameraNoise", "CameraFrame", "CameraRig"]

_KIND_COLOURS = {int(_core.HitKind.FLOOR): (170, 160, 140), int(_core.HitKind.STATIC): (120, 130, 150),
                 int(_core.HitKind.NOTHING): (215, 225, 235)}


@dataclass(frozen=True)
class CameraNoise:
    """The mask noise of the ``sim.camera_*`` settings (probabilities, and pixels)."""

    p_miss: float
    p_false: float
    p_bleed: float
    bleed_px: int

    @classmethod
    def from_config(cls, sim: SimConfig) -> "CameraNoise":
        return cls(sim.camera_p_miss, sim.camera_p_false, sim.camera_p_bleed, sim.camera_bleed_px)


@dataclass
class CameraFrame:
    """One camera's picture at one instant. The masks come from the columns where people
    can be seen; ``kind``, ``object`` and ``depth`` are the whole picture, rendered on first
    use (the perception reads only the masks)."""

    K: np.ndarray                 # (3, 3) intrinsics [px]
    camera_to_world: np.ndarray   # (4, 4)
    masks: list                   # boolean (H, W) per detection
    ids: list                     # person id per mask (-1: a false positive)
    render_whole: Callable[[], Any] = field(repr=False)  # () -> _core.CameraImage of the whole picture
    truth_ids: list = field(default_factory=list)  # people visible before the noise
    scores: list = field(default_factory=list)     # the detector's score per mask

    @cached_property
    def _whole(self) -> tuple:
        img = self.render_whole()
        return np.asarray(img.kind), np.asarray(img.object), np.asarray(img.depth)

    @property
    def kind(self) -> np.ndarray:
        """(H, W) HitKind per pixel."""
        return self._whole[0]

    @property
    def object(self) -> np.ndarray:
        """(H, W) person id or prism index, -1 for none."""
        return self._whole[1]

    @property
    def depth(self) -> np.ndarray:
        """(H, W) along the optical axis [m], inf where nothing."""
        return self._whole[2]

    @cached_property
    def rgb(self) -> np.ndarray:
        """The flat-shaded picture (H, W, 3) uint8, drawn on first use."""
        return CameraRig._shade(self.kind, self.object, self.depth)


class CameraRig:
    """The ``sim.cameras`` cameras of ``sim`` (default: the default settings), evenly
    spaced in yaw, each as ``sim.camera_*`` describes, with its mask noise."""

    def __init__(self, sim: SimConfig | None = None):
        sim = sim if sim is not None else SimConfig()
        self.cameras = []
        for k in range(sim.cameras):
            cfg = sim.camera_config()
            cfg.yaw_offset = 2 * np.pi * k / sim.cameras
            self.cameras.append(_core.Camera(cfg))
        self.noise = CameraNoise.from_config(sim)
        self.detector = DetectorMasks.from_config(sim) if sim.camera_masks == "detector" else None

    @staticmethod
    def intrinsics(cfg) -> np.ndarray:
        f = cfg.focal
        return np.array([[f, 0.0, cfg.width / 2], [0.0, f, cfg.height / 2], [0.0, 0.0, 1.0]])

    @staticmethod
    def extrinsics(cfg, x: float, y: float, yaw: float) -> np.ndarray:
        """Camera (optical frame) to world: z forward along yaw + offset, x to the right."""
        a = yaw + cfg.yaw_offset
        forward = np.array([np.cos(a), np.sin(a), 0.0])
        right = np.array([np.sin(a), -np.cos(a), 0.0])
        down = np.array([0.0, 0.0, -1.0])
        T = np.eye(4)
        T[:3, :3] = np.stack([right, down, forward], axis=1)
        T[:3, 3] = (x, y, cfg.mount_height)
        return T

    def pinhole_cameras(self, sensor_height: float) -> list:
        """The cameras as the perception sees them: ``_core.PinholeCamera`` with the pose
        in the frame of a LiDAR ``sensor_height`` [m] up at the robot's centre."""
        sensor_to_robot = np.eye(4)
        sensor_to_robot[2, 3] = sensor_height
        out = []
        for cam in self.cameras:
            cfg = cam.config
            camera_to_sensor = np.linalg.inv(sensor_to_robot) @ self.extrinsics(cfg, 0.0, 0.0, 0.0)
            out.append(_core.PinholeCamera(self.intrinsics(cfg), cfg.width, cfg.height, camera_to_sensor))
        return out

    def render(self, world, people, x: float, y: float, yaw: float, rng: np.random.Generator) -> list[CameraFrame]:
        """One frame per camera for the robot at (x, y, yaw); ``people`` are _core.Cylinder."""
        frames = []
        position = np.array([x, y])
        for cam in self.cameras:
            cfg = cam.config
            # Only the columns where a person can appear are cast: they hold every person
            # pixel, so the masks are those of the whole picture.
            seen = cam.render(world.geometry, people, position, yaw, _core.CameraColumns.WITH_PEOPLE)
            frame = CameraFrame(self.intrinsics(cfg), self.extrinsics(cfg, x, y, yaw), [], [],
                                partial(cam.render, world.geometry, people, position, yaw))
            kind, obj = np.asarray(seen.kind), np.asarray(seen.object)
            frame.truth_ids = [p.id for p in seen.people]
            world_to_camera = np.linalg.inv(frame.camera_to_world)
            for pixels in seen.people:
                self._add_person_mask(frame, kind, obj, pixels, world_to_camera, people, rng)
            if rng.uniform() < self.noise.p_false:
                static = frame.kind == int(_core.HitKind.STATIC)
                if static.any():
                    frame.masks.append(self._false_mask(static, frame.object, frame.depth, cfg, rng))
                    frame.ids.append(-1)
                    frame.scores.append(1.0)
            frames.append(frame)
        return frames

    def _add_person_mask(self, frame: CameraFrame, kind: np.ndarray, obj: np.ndarray, pixels,
                         world_to_camera: np.ndarray, people: list, rng: np.random.Generator) -> None:
        """The mask of the person whose pixels ``pixels`` (_core.PersonPixels) bounds in
        ``frame`` through the noise model, unless it is missed; ``kind`` and ``obj`` are the
        frame's hit kinds and objects wherever a person can be."""
        n = self.noise
        if rng.uniform() < n.p_miss:
            return
        pid = pixels.id
        bounds = (pixels.top, pixels.bottom, pixels.left, pixels.right)
        top, bottom, left, right = bounds
        m = np.zeros(kind.shape, dtype=bool)
        m[top:bottom, left:right] = self._person_pixels(kind, obj, bounds) == pid
        score = 1.0
        if self.detector is not None:
            box = person_box([c for c in people if c.id == pid], world_to_camera, frame.K, m.shape)
            score = self.detector.score(m[top:bottom, left:right], box, rng)
            m = self.detector.jitter(m, rng, bounds)
        if rng.uniform() < n.p_bleed:
            m = self._bled(m, kind, obj, pid, bounds)
        frame.masks.append(m)
        frame.ids.append(pid)
        frame.scores.append(score)

    @staticmethod
    def _person_pixels(kind: np.ndarray, obj: np.ndarray, window: tuple) -> np.ndarray:
        """Within ``window`` (top, bottom, left, right) [px]: the person id of each pixel,
        -1 where it shows no person."""
        top, bottom, left, right = window
        person = kind[top:bottom, left:right] == int(_core.HitKind.PERSON)
        return np.where(person, obj[top:bottom, left:right], -1)

    def _bled(self, mask: np.ndarray, kind: np.ndarray, obj: np.ndarray, pid: int, bounds: tuple) -> np.ndarray:
        """``mask`` spread by ``bleed_px`` onto what is not another person. The work stays in
        the window that the mask, its ragged edge and the spread can reach."""
        reach = self.noise.bleed_px + (self.detector.edge_jitter_px if self.detector is not None else 0)
        top, left = max(bounds[0] - reach, 0), max(bounds[2] - reach, 0)
        bottom, right = bounds[1] + reach, bounds[3] + reach
        ids = self._person_pixels(kind, obj, (top, bottom, left, right))
        out = np.zeros_like(mask)
        out[top:bottom, left:right] = dilate(mask[top:bottom, left:right], self.noise.bleed_px) & ((ids < 0) | (ids == pid))
        return out

    @staticmethod
    def _false_mask(static, obj, depth, cfg, rng):
        """A person-sized patch (0.6 x 1.7 m at its depth) of one visible static object."""
        vs, us = np.nonzero(static)
        k = int(rng.integers(len(vs)))
        v, u = vs[k], us[k]
        f = cfg.focal
        half_w = max(1, int(0.3 * f / max(depth[v, u], 0.5)))
        half_h = max(1, int(0.85 * f / max(depth[v, u], 0.5)))
        patch = np.zeros_like(static)
        patch[max(0, v - half_h):v + half_h, max(0, u - half_w):u + half_w] = True
        return patch & static & (obj == obj[v, u])

    @staticmethod
    def _shade(kind, obj, depth):
        """Flat colours by what each pixel sees (people by id), darker with depth."""
        rgb = np.zeros(kind.shape + (3,), dtype=np.float64)
        for k, colour in _KIND_COLOURS.items():
            rgb[kind == k] = colour
        person = kind == int(_core.HitKind.PERSON)
        if person.any():
            hue = (obj[person] * 0.61803) % 1.0
            rgb[person] = np.stack([200 * hue + 40, 80 + 100 * (1 - hue), 60 + 150 * hue], axis=1)
        finite = np.isfinite(depth)
        shade = np.ones_like(depth)
        shade[finite] = 1.0 / (1.0 + 0.06 * depth[finite])
        return np.clip(rgb * shade[..., None], 0, 255).astype(np.uint8)
