"""A 3-D LiDAR over a 2-D occupancy map, for examples and tests.

Occupied (and unknown) map cells are walls extruded from the floor to ``wall_height``;
the floor is the plane z = 0. Each of ``channels`` elevation rings is cast at
``horizontal_rays`` bearings: a ring that points down returns from the floor when that
is nearer than the wall. This is enough to exercise the mapping pipeline (the height band
must drop the floor returns); the closed-loop simulator with furniture heights and people
is a separate module.
"""

from __future__ import annotations

import numpy as np

from ..io.ros_map import RosMap

__all__ = ["RasterLidar"]


class RasterLidar:
    """Args (units SI, angles rad):
        world_map: the map to scan.
        channels, vertical_fov: elevation rings, evenly spread over (min, max).
        horizontal_rays: bearings per ring over 360 degrees.
        max_range: farthest return [m].
        mount_height: sensor height above the floor [m].
        wall_height: height of every occupied cell [m].
        range_noise: standard deviation of Gaussian range noise [m].
        seed: noise seed.
    """

    def __init__(self, world_map: RosMap, channels: int = 16, vertical_fov: tuple[float, float] = (-0.2618, 0.2618),
                 horizontal_rays: int = 1024, max_range: float = 30.0, mount_height: float = 0.5,
                 wall_height: float = 2.0, range_noise: float = 0.0, seed: int = 0):
        if channels < 1 or horizontal_rays < 1:
            raise ValueError("channels and horizontal_rays must be >= 1")
        self.map = world_map
        self.blocked = world_map.occupancy != 0  # occupied or unknown stops a ray
        self.elevations = np.linspace(vertical_fov[0], vertical_fov[1], channels)
        self.bearings = -np.pi + (np.arange(horizontal_rays) + 0.5) * 2 * np.pi / horizontal_rays
        self.max_range = max_range
        self.mount_height = mount_height
        self.wall_height = wall_height
        self.range_noise = range_noise
        self.rng = np.random.default_rng(seed)
        self._steps = np.arange(0.0, max_range, world_map.resolution * 0.5)

    def wall_ranges(self, x: float, y: float, yaw: float) -> np.ndarray:
        """Planar distance [m] to the first blocked cell along each bearing; inf if none."""
        ang = yaw + self.bearings
        px = x + np.cos(ang)[:, None] * self._steps[None, :]
        py = y + np.sin(ang)[:, None] * self._steps[None, :]
        pix = self.map.world_to_pixel(np.stack([px.ravel(), py.ravel()], axis=1))
        h, w = self.blocked.shape
        inside = (pix[:, 0] >= 0) & (pix[:, 0] < w) & (pix[:, 1] >= 0) & (pix[:, 1] < h)
        hit = np.zeros(len(pix), dtype=bool)
        hit[inside] = self.blocked[pix[inside, 1], pix[inside, 0]]
        hit = hit.reshape(px.shape)
        first = np.argmax(hit, axis=1)
        ranges = self._steps[first].copy()
        ranges[~hit.any(axis=1)] = np.inf
        return ranges

    def scan(self, x: float, y: float, yaw: float) -> np.ndarray:
        """(N, 3) points in the sensor frame [m] for a sensor at (x, y, yaw) in the world."""
        wall = self.wall_ranges(x, y, yaw)
        points = []
        for e in self.elevations:
            tan_e = np.tan(e)
            r = wall.copy()
            z = r * tan_e
            if tan_e < 0:
                floor = self.mount_height / -tan_e
                use_floor = floor < r
                r = np.where(use_floor, floor, r)
                z = np.where(use_floor, -self.mount_height, z)
            valid = np.isfinite(r) & (r <= self.max_range) & (z + self.mount_height <= self.wall_height)
            if self.range_noise > 0:
                r = r + self.rng.normal(0.0, self.range_noise, r.shape)
            points.append(np.stack([r * np.cos(self.bearings), r * np.sin(self.bearings), z], axis=1)[valid])
        return np.concatenate(points, axis=0)
