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


def _pnm_header(data: bytes, path: Path) -> tuple[bytes, int, int, int, int]:
    """(magic, width, height, maxval, offset of the first pixel byte) of a PNM file."""
    tokens: list[bytes] = []
    pos = 0
    while len(tokens) < 4:
        while pos < len(data) and data[pos:pos + 1].isspace():
            pos += 1
        if pos >= len(data):
            raise ValueError(f"{path}: truncated PNM header")
        if data[pos:pos + 1] == b"#":
            pos = data.find(b"\n", pos) + 1 or len(data)
            continue
        start = pos
        while pos < len(data) and not data[pos:pos + 1].isspace():
            pos += 1
        tokens.append(data[start:pos])
    magic = tokens[0]
    if magic not in (b"P2", b"P5"):
        raise ValueError(f"{path}: unsupported PNM type {magic.decode(errors='replace')} (P2 and P5 are read)")
    try:
        width, height, maxval = (int(t) for t in tokens[1:])
    except ValueError:
        raise ValueError(f"{path}: malformed PNM header {b' '.join(tokens).decode(errors='replace')!r}") from None
    if width < 1 or height < 1:
        raise ValueError(f"{path}: the image is {width} x {height} pixels: a map needs at least one")
    if not 1 <= maxval <= 65535:
        raise ValueError(f"{path}: PNM maxval {maxval} outside 1..65535")
    return magic, width, height, maxval, pos + 1


def _read_pnm(path: Path) -> tuple[np.ndarray, int]:
    """The pixel values (height, width), row 0 = top of the image, as stored (no float
    copy: a map of 20000 x 20000 pixels takes 400 MB as uint8), and the maxval."""
    data = path.read_bytes()
    magic, width, height, maxval, pos = _pnm_header(data, path)
    count = width * height
    if magic == b"P5":
        dtype = np.dtype(np.uint8) if maxval < 256 else np.dtype(">u2")
        available = max(0, (len(data) - pos) // dtype.itemsize)
        pixels = np.frombuffer(data, dtype=dtype, count=min(count, available), offset=min(pos, len(data)))
    else:
        pixels = np.array(data[pos - 1:].split()[:count], dtype=np.int64)
    if pixels.size != count:
        raise ValueError(f"{path}: truncated image ({pixels.size} of {count} pixels)")
    if pixels.max(initial=0) > maxval:
        raise ValueError(f"{path}: a pixel value exceeds the header's maxval {maxval}")
    return pixels.reshape(height, width), maxval


def _read_grey(path: Path) -> np.ndarray:
    """Grey values 0..255 as float, row 0 = top of the image, from an image Pillow reads."""
    from PIL import Image  # Pillow comes with matplotlib

    with Image.open(path) as im:
        a = np.asarray(im.convert("RGBA") if im.mode in ("P", "LA") else im, dtype=np.float64)
    if a.ndim == 3:  # map_server averages the colour channels and ignores alpha
        a = a[..., :3].mean(axis=2) if a.shape[2] >= 3 else a[..., 0]
    if a.size == 0:
        raise ValueError(f"{path}: the image is {a.shape[1]} x {a.shape[0]} pixels: a map needs at least one")
    return a


@dataclass(frozen=True)
class _Interpretation:
    """How grey values become occupancy (map_server's mode, negate and thresholds)."""

    mode: str
    negate: bool
    occupied_thresh: float
    free_thresh: float

    def occupancy(self, grey: np.ndarray) -> np.ndarray:
        """Occupancy (int8: -1, or 0..100) of grey values 0..255 (float)."""
        if self.mode == "raw":
            return np.where((grey >= 0) & (grey <= 100), grey, UNKNOWN).astype(np.int8)
        p = grey / 255.0 if self.negate else (255.0 - grey) / 255.0
        occupancy = np.full(grey.shape, UNKNOWN, dtype=np.int8)
        occupancy[p > self.occupied_thresh] = OCCUPIED
        occupancy[p < self.free_thresh] = FREE
        if self.mode == "scale":
            middle = (p >= self.free_thresh) & (p <= self.occupied_thresh)
            span = self.occupied_thresh - self.free_thresh
            occupancy[middle] = np.round(99.0 * (p[middle] - self.free_thresh) / span).astype(np.int8)
        return occupancy


def _number(meta: dict, key: str, yaml_path: Path, default=None) -> float:
    value = meta.get(key, default)
    try:
        out = float(value)
    except (TypeError, ValueError):
        out = math.nan
    if not math.isfinite(out) or isinstance(value, bool):
        raise ValueError(f"{yaml_path}: {key} must be a finite number, got {value!r}")
    return out


def _interpretation(meta: dict, yaml_path: Path) -> _Interpretation:
    mode = meta.get("mode", "trinary")
    if mode not in ("trinary", "scale", "raw"):
        raise ValueError(f"{yaml_path}: unknown mode '{mode}' (trinary, scale or raw)")
    negate = _number(meta, "negate", yaml_path, 0)
    if negate not in (0, 1):
        raise ValueError(f"{yaml_path}: negate must be 0 or 1, got {meta.get('negate')!r}")
    occ_th = _number(meta, "occupied_thresh", yaml_path, 0.65)
    free_th = _number(meta, "free_thresh", yaml_path, 0.196)
    if not 0.0 <= free_th < occ_th <= 1.0:
        raise ValueError(f"{yaml_path}: thresholds must satisfy 0 <= free_thresh < occupied_thresh <= 1, got "
                         f"free_thresh {free_th:g} and occupied_thresh {occ_th:g}")
    return _Interpretation(mode, bool(negate), occ_th, free_th)


def _origin(meta: dict, yaml_path: Path) -> tuple[float, float, float]:
    values = meta["origin"]
    if not isinstance(values, (list, tuple)) or len(values) not in (2, 3):
        raise ValueError(f"{yaml_path}: origin must be [x, y] or [x, y, yaw], got {values!r}")
    named = dict(zip(("x", "y", "yaw"), values))
    return tuple(_number(named, k, yaml_path, 0.0) for k in ("x", "y", "yaw"))


def read_ros_map(yaml_path: str | Path) -> RosMap:
    """Reads a map_server YAML file and its image. Raises FileNotFoundError for a missing
    file and ValueError, naming the file and the value, for anything malformed."""
    yaml_path = Path(yaml_path)
    if not yaml_path.is_file():
        raise FileNotFoundError(f"map file not found: {yaml_path}")
    try:
        meta = yaml.safe_load(yaml_path.read_text(encoding="utf-8"))
    except UnicodeDecodeError:
        raise ValueError(f"{yaml_path}: not a text file (a map_server YAML expected)") from None
    except yaml.YAMLError as e:
        raise ValueError(f"{yaml_path}: not valid YAML: {e}") from None
    if not isinstance(meta, dict):
        raise ValueError(f"{yaml_path}: not a map_server YAML mapping")
    for key in ("image", "resolution", "origin"):
        if key not in meta:
            raise ValueError(f"{yaml_path}: missing key '{key}'")
    image_path = Path(str(meta["image"]))
    if not image_path.is_absolute():
        image_path = yaml_path.parent / image_path
    if not image_path.is_file():
        raise FileNotFoundError(f"{yaml_path}: image not found: {image_path}")
    resolution = _number(meta, "resolution", yaml_path)
    if not resolution > 0:
        raise ValueError(f"{yaml_path}: resolution must be > 0, got {resolution}")
    origin = _origin(meta, yaml_path)
    how = _interpretation(meta, yaml_path)
    if image_path.suffix.lower() in (".pgm", ".pnm", ".ppm"):
        # Each stored value once through the rule, then looked up: one byte per pixel.
        pixels, maxval = _read_pnm(image_path)
        occupancy = how.occupancy(np.arange(maxval + 1) * (255.0 / maxval))[pixels]
    else:
        occupancy = how.occupancy(_read_grey(image_path))
    return RosMap(np.ascontiguousarray(occupancy[::-1]), resolution, origin)  # world order: row 0 = lowest y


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


def ros_map_into_grid(rosmap: RosMap, grid: OccupancyGrid, band_cells: int = 1 << 18) -> int:
    """Writes a map into a grid, cell by cell at the grid's resolution (nearest pixel to
    each cell centre, so any resolution, offset and yaw work). Occupancy 0..100 becomes
    log-odds through the logit, so 0 gives ``l_min`` and 100 gives ``l_max``; unknown
    pixels leave cells untouched. The cells go in bands of whole grid rows, about
    ``band_cells`` at a time, so the temporaries stay small beside a large map (some 100
    bytes per cell of a band). Returns the number of cells written."""
    res = grid.config.resolution
    h, w = rosmap.shape
    x0, y0, yaw = rosmap.origin
    corners = np.array([[0, 0], [w, 0], [0, h], [w, h]], dtype=np.float64) * rosmap.resolution
    c, s = math.cos(yaw), math.sin(yaw)
    world = corners @ np.array([[c, s], [-s, c]]) + (x0, y0)
    cx0, cy0 = np.floor(world.min(axis=0) / res).astype(int)
    cx1, cy1 = np.floor(world.max(axis=0) / res).astype(int)
    logodds = _logodds_of_occupancy(grid.config)
    xs = (np.arange(cx0, cx1 + 1) + 0.5) * res
    band_rows = max(1, band_cells // xs.size)
    written = 0
    for row0 in range(int(cy0), int(cy1) + 1, band_rows):
        ys = (np.arange(row0, min(row0 + band_rows, int(cy1) + 1)) + 0.5) * res
        gx, gy = np.meshgrid(xs, ys)
        pix = rosmap.world_to_pixel(np.stack([gx.ravel(), gy.ravel()], axis=1))
        inside = (pix[:, 0] >= 0) & (pix[:, 0] < w) & (pix[:, 1] >= 0) & (pix[:, 1] < h)
        values = np.full(gx.size, np.nan, dtype=np.float32)
        values[inside] = logodds[rosmap.occupancy[pix[inside, 1], pix[inside, 0]].astype(np.int64) + 1]
        grid.write_array(values.reshape(gx.shape), int(cx0), row0)
        written += int(np.count_nonzero(~np.isnan(values)))
    return written


def _logodds_of_occupancy(cfg: GridConfig) -> np.ndarray:
    """Log-odds (float32) of occupancy -1..100, at index occupancy + 1; NaN for unknown."""
    p = np.clip(np.arange(101) / 100.0, 1e-6, 1 - 1e-6)
    known = np.clip(np.log(p / (1 - p)), cfg.l_min, cfg.l_max)
    return np.concatenate([[np.nan], known]).astype(np.float32)


def load_ros_map(yaml_path: str | Path, config: GridConfig | None = None) -> OccupancyGrid:
    """A new grid holding the map at ``yaml_path``."""
    grid = OccupancyGrid(config)
    ros_map_into_grid(read_ros_map(yaml_path), grid)
    return grid
