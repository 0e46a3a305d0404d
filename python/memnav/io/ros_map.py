"""ROS map_server maps (an image plus a YAML file) to and from memnav grids.

The format: ``image`` (PGM, or any image Pillow reads), ``resolution`` [m/pixel],
``origin`` ``[x, y, yaw]`` of the lower-left pixel's lower-left corner in the world, and
``negate``, ``occupied_thresh``, ``free_thresh``, ``mode`` (trinary, scale or raw) which
say how pixel values become occupancy. memnav writes trinary maps: 0 occupied, 254 free,
205 unknown, as ``map_saver`` does.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from ..config import GridConfig
from ..mapping import OccupancyGrid

__all__ = ["RosMap", "read_ros_map", "write_ros_map", "load_ros_map", "save_ros_map"]

UNKNOWN = -1
FREE = 0
OCCUPIED = 100


@dataclass
class RosMap:
    """Occupancy per pixel: ``occupancy[r, c]`` is -1 (unknown) or 0..100 [%].

    Row 0 is the lowest y (world order, unlike the image file). ``origin`` is
    ``(x [m], y [m], yaw [rad])`` of the lower-left corner of pixel ``[0, 0]``.
    """

    occupancy: np.ndarray
    resolution: float
    origin: tuple[float, float, float] = (0.0, 0.0, 0.0)

    @property
    def shape(self) -> tuple[int, int]:
        return self.occupancy.shape

    def world_to_pixel(self, xy: np.ndarray) -> np.ndarray:
        """(N, 2) world points [m] -> (N, 2) integer (col, row); may lie outside the map."""
        x0, y0, yaw = self.origin
        d = np.asarray(xy, dtype=np.float64) - (x0, y0)
        c, s = math.cos(yaw), math.sin(yaw)
        local = np.stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]], axis=1)
        return np.floor(local / self.resolution).astype(np.int64)

    def occupied_mask(self) -> np.ndarray:
        """Pixels at 50 % occupancy or more."""
        return self.occupancy >= 50


def _read_pnm(path: Path) -> np.ndarray:
    data = path.read_bytes()
    tokens: list[bytes] = []
    pos = 0
    while len(tokens) < 4:
        while pos < len(data) and data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            pos = data.index(b"\n", pos) + 1
            continue
        start = pos
        while pos < len(data) and not data[pos:pos + 1].isspace():
            pos += 1
        tokens.append(data[start:pos])
    magic, width, height, maxval = tokens[0], int(tokens[1]), int(tokens[2]), int(tokens[3])
    if magic == b"P5":
        dtype = np.uint8 if maxval < 256 else np.dtype(">u2")
        count = width * height
        pixels = np.frombuffer(data, dtype=dtype, count=count, offset=pos + 1)
    elif magic == b"P2":
        pixels = np.array(data[pos:].split()[: width * height], dtype=np.int64)
    else:
        raise ValueError(f"{path}: unsupported PNM type {magic.decode(errors='replace')} (P2 and P5 are read)")
    if pixels.size != width * height:
        raise ValueError(f"{path}: truncated image ({pixels.size} of {width * height} pixels)")
    scaled = pixels.astype(np.float64) * (255.0 / maxval)
    return scaled.reshape(height, width)


def _read_image(path: Path) -> np.ndarray:
    """Grey values 0..255 as float, row 0 = top of the image."""
    if path.suffix.lower() in (".pgm", ".pnm", ".ppm"):
        return _read_pnm(path)
    from PIL import Image  # Pillow comes with matplotlib

    with Image.open(path) as im:
        a = np.asarray(im.convert("RGBA") if im.mode in ("P", "LA") else im, dtype=np.float64)
    if a.ndim == 3:  # map_server averages the colour channels and ignores alpha
        a = a[..., :3].mean(axis=2) if a.shape[2] >= 3 else a[..., 0]
    return a


def read_ros_map(yaml_path: str | Path) -> RosMap:
    """Reads a map_server YAML file and its image."""
    yaml_path = Path(yaml_path)
    if not yaml_path.is_file():
        raise FileNotFoundError(f"map file not found: {yaml_path}")
    meta = yaml.safe_load(yaml_path.read_text())
    if not isinstance(meta, dict):
        raise ValueError(f"{yaml_path}: not a map_server YAML mapping")
    for key in ("image", "resolution", "origin"):
        if key not in meta:
            raise ValueError(f"{yaml_path}: missing key '{key}'")
    image_path = Path(meta["image"])
    if not image_path.is_absolute():
        image_path = yaml_path.parent / image_path
    if not image_path.is_file():
        raise FileNotFoundError(f"{yaml_path}: image not found: {image_path}")
    resolution = float(meta["resolution"])
    if not resolution > 0:
        raise ValueError(f"{yaml_path}: resolution must be > 0, got {resolution}")
    origin = tuple(float(v) for v in meta["origin"]) + (0.0,) * (3 - len(meta["origin"]))
    mode = meta.get("mode", "trinary")
    negate = int(meta.get("negate", 0))
    occ_th = float(meta.get("occupied_thresh", 0.65))
    free_th = float(meta.get("free_thresh", 0.196))

    grey = _read_image(image_path)[::-1]  # world order: row 0 = lowest y
    if mode == "raw":
        occupancy = np.where((grey >= 0) & (grey <= 100), grey, UNKNOWN).astype(np.int8)
    elif mode in ("trinary", "scale"):
        p = grey / 255.0 if negate else (255.0 - grey) / 255.0
        occupancy = np.full(grey.shape, UNKNOWN, dtype=np.int8)
        occupancy[p > occ_th] = OCCUPIED
        occupancy[p < free_th] = FREE
        if mode == "scale":
            middle = (p >= free_th) & (p <= occ_th)
            occupancy[middle] = np.round(99.0 * (p[middle] - free_th) / (occ_th - free_th)).astype(np.int8)
    else:
        raise ValueError(f"{yaml_path}: unknown mode '{mode}' (trinary, scale or raw)")
    return RosMap(occupancy, resolution, origin[:3])


def write_ros_map(rosmap: RosMap, yaml_path: str | Path) -> Path:
    """Writes a trinary map: ``<name>.pgm`` next to ``<name>.yaml``. Returns the image path."""
    yaml_path = Path(yaml_path)
    image_path = yaml_path.with_suffix(".pgm")
    occ = rosmap.occupancy
    pixels = np.full(occ.shape, 205, dtype=np.uint8)
    pixels[(occ >= 0) & (occ < 50)] = 254
    pixels[occ >= 50] = 0
    h, w = pixels.shape
    image_path.write_bytes(b"P5\n# memnav occupancy map\n%d %d\n255\n" % (w, h) + pixels[::-1].tobytes())
    meta = {
        "image": image_path.name,
        "mode": "trinary",
        "resolution": float(rosmap.resolution),
        "origin": [float(v) for v in rosmap.origin],
        "negate": 0,
        "occupied_thresh": 0.65,
        "free_thresh": 0.196,
    }
    yaml_path.write_text(yaml.safe_dump(meta, sort_keys=False))
    return image_path


def _logit(p: float) -> float:
    return math.log(p / (1.0 - p))


def grid_to_ros_map(grid: OccupancyGrid, free_thresh: float = 0.196) -> RosMap:
    """The allocated part of the grid: occupied where log-odds > ``l_thr``, free where the
    occupancy probability is below ``free_thresh`` (map_server's meaning), else unknown."""
    dense = grid.to_array()
    occupancy = np.full(dense.logodds.shape, UNKNOWN, dtype=np.int8)
    occupancy[dense.known & (dense.logodds < _logit(free_thresh))] = FREE
    occupancy[dense.known & (dense.logodds > grid.config.l_thr)] = OCCUPIED
    x0, y0 = dense.origin
    return RosMap(occupancy, dense.resolution, (x0, y0, 0.0))


def save_ros_map(grid: OccupancyGrid, yaml_path: str | Path) -> Path:
    """Saves what the grid knows as a map_server map, to reload for the next task here."""
    return write_ros_map(grid_to_ros_map(grid), yaml_path)


def ros_map_into_grid(rosmap: RosMap, grid: OccupancyGrid) -> int:
    """Writes a map into a grid, cell by cell at the grid's resolution (nearest pixel to
    each cell centre, so any resolution, offset and yaw work). Occupancy 0..100 becomes
    log-odds through the logit, so 0 gives ``l_min`` and 100 gives ``l_max``; unknown
    pixels leave cells untouched. Returns the number of cells written."""
    cfg = grid.config
    res = cfg.resolution
    h, w = rosmap.shape
    x0, y0, yaw = rosmap.origin
    corners = np.array([[0, 0], [w, 0], [0, h], [w, h]], dtype=np.float64) * rosmap.resolution
    c, s = math.cos(yaw), math.sin(yaw)
    world = corners @ np.array([[c, s], [-s, c]]) + (x0, y0)
    cx0, cy0 = np.floor(world.min(axis=0) / res).astype(int)
    cx1, cy1 = np.floor(world.max(axis=0) / res).astype(int)
    xs = (np.arange(cx0, cx1 + 1) + 0.5) * res
    ys = (np.arange(cy0, cy1 + 1) + 0.5) * res
    gx, gy = np.meshgrid(xs, ys)
    pix = rosmap.world_to_pixel(np.stack([gx.ravel(), gy.ravel()], axis=1))
    inside = (pix[:, 0] >= 0) & (pix[:, 0] < w) & (pix[:, 1] >= 0) & (pix[:, 1] < h)
    values = np.full(gx.size, np.nan, dtype=np.float32)
    occ = rosmap.occupancy[pix[inside, 1], pix[inside, 0]].astype(np.float64)
    known = occ >= 0
    p = np.clip(occ / 100.0, 1e-6, 1 - 1e-6)
    logodds = np.clip(np.log(p / (1 - p)), cfg.l_min, cfg.l_max)
    sampled = np.where(known, logodds, np.nan).astype(np.float32)
    values[inside] = sampled
    grid.write_array(values.reshape(gx.shape), int(cx0), int(cy0))
    return int(np.count_nonzero(~np.isnan(values)))


def load_ros_map(yaml_path: str | Path, config: GridConfig | None = None) -> OccupancyGrid:
    """A new grid holding the map at ``yaml_path``."""
    grid = OccupancyGrid(config)
    ros_map_into_grid(read_ros_map(yaml_path), grid)
    return grid
