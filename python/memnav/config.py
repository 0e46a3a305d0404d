"""Typed configuration of memnav, with units, ranges and one YAML file of defaults.

Every tunable is a field of a section dataclass below. Its metadata carries the unit, the
allowed range and a one-line meaning; ``defaults.yaml`` next to this file holds the same
defaults and is checked against them by the tests. A bad value raises :class:`ConfigError`
naming the key, the value and the allowed range.

Example::

    cfg = memnav.MemnavConfig.from_yaml("my_robot.yaml")   # overrides over the defaults
    grid = memnav.OccupancyGrid(cfg.grid)
"""

from __future__ import annotations

import dataclasses
import difflib
import math
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any, Mapping

import yaml

from . import _core

__all__ = ["ConfigError", "RobotConfig", "GridConfig", "SceneConfig", "FieldsConfig", "ControlConfig",
           "GuidanceConfig", "StagesConfig", "YieldingConfig", "RouteConfig", "PerceptionConfig", "QpConfig",
           "SimConfig", "MemnavConfig", "describe"]


class ConfigError(ValueError):
    """A configuration key has a bad value, a bad type, or does not exist."""


def _param(default: Any, unit: str, doc: str, *, ge=None, gt=None, le=None, lt=None, optional=False, rule="",
           choices=None):
    """A config field: default, unit, meaning and bounds (ge/gt/le/lt) or the allowed
    strings (choices), as dataclass metadata. ``rule`` documents a constraint against other
    keys, checked in ``_check_relations``."""
    meta = {"unit": unit, "doc": doc, "ge": ge, "gt": gt, "le": le, "lt": lt, "optional": optional, "rule": rule,
            "choices": choices}
    return field(default=default, metadata=meta)


def _allowed(meta: Mapping[str, Any]) -> str:
    if meta["choices"]:
        return " | ".join(meta["choices"])
    lo = f"[{meta['ge']}" if meta["ge"] is not None else (f"({meta['gt']}" if meta["gt"] is not None else "(-inf")
    hi = f"{meta['le']}]" if meta["le"] is not None else (f"{meta['lt']})" if meta["lt"] is not None else "inf)")
    unit = f" {meta['unit']}" if meta["unit"] else ""
    return f"{lo}, {hi}{unit}"


class _Section:
    """Shared validation and conversion for the config sections."""

    _name: str = ""

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            self._check_field(f)
        self._check_relations()

    def _check_field(self, f: dataclasses.Field) -> None:
        key = f"{self._name}.{f.name}"
        value = getattr(self, f.name)
        meta = f.metadata
        if value is None and meta.get("optional"):
            return
        want = type(f.default) if f.default is not None else float
        if want is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
            object.__setattr__(self, f.name, value)
        if want is int and isinstance(value, float) and value.is_integer():
            value = int(value)
            object.__setattr__(self, f.name, value)
        if isinstance(value, bool) != (want is bool) or not isinstance(value, want):
            raise ConfigError(f"{key} = {value!r} has type {type(value).__name__}; expected {want.__name__}")
        if meta["choices"] and value not in meta["choices"]:
            raise ConfigError(f"{key} = {value!r} is not one of: {_allowed(meta)}")
        if want in (int, float):
            if isinstance(value, float) and not math.isfinite(value):
                raise ConfigError(f"{key} = {value!r} is not finite; allowed {_allowed(meta)}")
            ok = (
                (meta["ge"] is None or value >= meta["ge"])
                and (meta["gt"] is None or value > meta["gt"])
                and (meta["le"] is None or value <= meta["le"])
                and (meta["lt"] is None or value < meta["lt"])
            )
            if not ok:
                raise ConfigError(f"{key} = {value!r} is out of range: allowed {_allowed(meta)}")

    def _check_relations(self) -> None:
        """Constraints between keys of one section; overridden where there are some."""

    def _fail(self, key: str, rule: str) -> None:
        raise ConfigError(f"{self._name}.{key} = {getattr(self, key)!r} is out of range: {rule}")

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, values: Mapping[str, Any]):
        known = {f.name for f in dataclasses.fields(cls)}
        for key in values:
            if key not in known:
                hint = difflib.get_close_matches(key, known, n=1)
                suggestion = f"; did you mean '{cls._name}.{hint[0]}'?" if hint else ""
                raise ConfigError(f"unknown key '{cls._name}.{key}'{suggestion}")
        return cls(**values)

    def _to_core(self, core_type, **overrides):
        out = core_type()
        for f in dataclasses.fields(self):
            setattr(out, f.name, overrides.get(f.name, getattr(self, f.name)))
        return out


@dataclass(frozen=True)
class RobotConfig(_Section):
    """The robot's body."""

    _name = "robot"
    radius: float = _param(0.25, "m", "radius of the disc covering the footprint", gt=0.0, le=5.0)
    v_min: float = _param(-1.0, "m/s", "most negative (reverse) speed", ge=-10.0, le=0.0)
    v_max: float = _param(1.0, "m/s", "top forward speed", gt=0.0, le=10.0)
    omega_max: float = _param(2.0, "rad/s", "turn-rate bound", gt=0.0, le=20.0)
    accel_max: float = _param(1.0, "m/s^2", "bound on dv/dt", gt=0.0, le=50.0)
    alpha_max: float = _param(3.0, "rad/s^2", "bound on domega/dt", gt=0.0, le=100.0)

    def to_core_limits(self) -> _core.UnicycleLimits:
        out = _core.UnicycleLimits()
        for key in ("v_min", "v_max", "omega_max", "accel_max", "alpha_max"):
            setattr(out, key, getattr(self, key))
        return out


@dataclass(frozen=True)
class GridConfig(_Section):
    """Occupancy grid (paper Sec. III-C): log-odds model and how a scan becomes beams."""

    _name = "grid"
    resolution: float = _param(0.05, "m", "cell side", gt=0.0, le=1.0)
    l_init: float = _param(0.0, "log-odds", "value of a cell never observed", rule="in [l_min, l_max]")
    l_free: float = _param(-0.4, "log-odds", "update of a cell a beam passes through", lt=0.0)
    l_occ: float = _param(0.85, "log-odds", "update of the cell of a return", gt=0.0)
    l_min: float = _param(-2.0, "log-odds", "clamp floor; value of a vacated cell", rule="< l_max")
    l_max: float = _param(3.5, "log-odds", "clamp ceiling")
    l_thr: float = _param(0.5, "log-odds", "a cell is occupied when its value exceeds this",
                          rule="in (l_min, l_max)")
    num_beams: int = _param(720, "", "beams over 360 degrees; the nearest return per beam is kept", ge=8, le=65536)
    z_min: float = _param(0.1, "m", "lowest kept point, world frame (drops the floor)", rule="< z_max")
    z_max: float = _param(0.7, "m", "highest kept point, world frame: the robot's height and a margin (what is "
                          "higher does not block it: the robot passes under a table top)")
    min_range: float = _param(0.2, "m", "planar returns nearer than this are the robot itself", ge=0.0,
                              rule="< max_range")
    max_range: float = _param(10.0, "m", "returns beyond this only clear space", gt=0.0, le=100.0,
                              rule="<= 4000 x resolution")
    min_scan_points: int = _param(30, "", "a scan with fewer returns (any height, beyond min_range) is a blinded "
                                  "sensor and clears nothing (a person covering the LiDAR)", ge=0, le=10**7)

    def _check_relations(self) -> None:
        if not self.l_min < self.l_max:
            self._fail("l_min", f"must be < grid.l_max = {self.l_max}")
        if not self.l_min <= self.l_init <= self.l_max:
            self._fail("l_init", f"allowed [grid.l_min, grid.l_max] = [{self.l_min}, {self.l_max}]")
        if not self.l_min < self.l_thr < self.l_max:
            self._fail("l_thr", f"allowed (grid.l_min, grid.l_max) = ({self.l_min}, {self.l_max})")
        if not self.z_min < self.z_max:
            self._fail("z_min", f"must be < grid.z_max = {self.z_max}")
        if not self.min_range < self.max_range:
            self._fail("min_range", f"must be < grid.max_range = {self.max_range}")
        if self.max_range / self.resolution > 4000:
            self._fail("max_range", f"must be <= 4000 cells, i.e. <= {4000 * self.resolution:g} m at "
                                    f"grid.resolution = {self.resolution}")

    def to_core(self) -> _core.GridConfig:
        return self._to_core(_core.GridConfig)


@dataclass(frozen=True)
class SceneConfig(_Section):
    """Scene extraction (paper Sec. III-D): crop, DBSCAN, contours, dynamic split, resampling."""

    _name = "scene"
    r_proc: float = _param(5.0, "m", "occupied cells farther from the robot are ignored", gt=0.0, le=50.0)
    eps: float | None = _param(
        None, "m", "DBSCAN radius; null means 2 x robot.radius, so gaps the robot cannot pass join clusters",
        gt=0.0, le=5.0, optional=True)
    min_pts: int = _param(3, "cells", "DBSCAN core threshold, the cell itself included", ge=1)
    r_dyn: float = _param(0.5, "m", "contour points this close to a track are dynamic", ge=0.0, le=5.0)
    n_min: int = _param(5, "points", "sets with fewer points after the split are dropped as noise", ge=1)
    n_s: int = _param(200, "points", "points per resampled set (the GPDF size)", ge=1, le=10000)
    jitter_sigma: float = _param(0.01, "m", "standard deviation of the jitter copies", ge=0.0, le=0.5)
    seed: int = _param(0, "", "base seed of every random choice", ge=0, le=2**63 - 1)

    def to_core(self, robot: RobotConfig) -> _core.SceneConfig:
        eps = self.eps if self.eps is not None else 2.0 * robot.radius
        return self._to_core(_core.SceneConfig, eps=eps)


@dataclass(frozen=True)
class FieldsConfig(_Section):
    """Distance fields (paper Sec. II-B, III-D): the GPDF fit and which obstacles get one."""

    _name = "fields"
    length_scale: float = _param(0.2, "m", "GPDF kernel length scale L", gt=0.0, le=100.0)
    noise: float = _param(1e-6, "", "GPDF sigma_o^2 on the kernel diagonal (kernel values are <= 1)", ge=0.0, le=1.0)
    offset: float = _param(0.0, "m", "added to every GPDF distance")
    min_separation: float = _param(1e-9, "m", "GPDF points closer than this are one point", ge=1e-15, le=0.1)
    min_gpdf_extent: float = _param(1.0, "m", "a dynamic set at least this wide gets a GPDF; smaller tracks are circles",
                                    ge=0.0, le=100.0)

    def to_core(self) -> _core.FieldSetConfig:
        gpdf = _core.GpdfConfig()
        for key in ("length_scale", "noise", "offset", "min_separation"):
            setattr(gpdf, key, getattr(self, key))
        out = _core.FieldSetConfig()
        out.gpdf = gpdf
        out.min_gpdf_extent = self.min_gpdf_extent
        return out


_BARRIER_FORMS = {"heading_augmented": _core.BarrierForm.HEADING_AUGMENTED, "look_ahead": _core.BarrierForm.LOOK_AHEAD}


@dataclass(frozen=True)
class ControlConfig(_Section):
    """The MCBF-QP (paper Eqs. 5-6, Sec. III-E.1): barrier form, QP weights, nominal law."""

    _name = "control"
    dt: float = _param(0.05, "s", "control period", gt=0.0, le=1.0)
    use_modulation: bool = _param(True, "", "false: no guidance row (the paper's Adaptive CBF ablation)")
    use_stages: bool = _param(True, "", "false: always the normal stage, no temporary targets")
    barrier: str = _param("heading_augmented", "", "barrier form: the paper's h = d + w <e, n> - r - delta, "
                          "or the look-ahead point's h = d(p + a e) - (r + a) - delta", choices=tuple(_BARRIER_FORMS))
    lookahead: float = _param(0.2, "m", "a: look-ahead distance (look_ahead form, guidance and yield rows)",
                              gt=0.0, le=2.0)
    heading_weight: float = _param(0.05, "m", "w of the heading_augmented form", ge=0.0, le=1.0)
    sensing_range: float = _param(3.0, "m", "fields farther than this give no CBF row", gt=0.0, le=50.0)
    weight_v: float = _param(1.0, "1/(m/s)^2", "QP weight on (v - v_nom)^2", gt=0.0)
    weight_omega: float = _param(0.05, "1/(rad/s)^2", "QP weight on (omega - omega_nom)^2", gt=0.0)
    slack_penalty: float = _param(1e4, "1/(m/s)^2", "QP cost of guidance- and yield-row slack", gt=0.0)
    k_v: float = _param(1.0, "1/s", "nominal speed per metre to the goal", gt=0.0, le=100.0)
    k_omega: float = _param(2.0, "1/s", "nominal turn rate per radian of heading error", gt=0.0, le=100.0)
    v_nominal: float = _param(1.0, "m/s", "top nominal speed", gt=0.0, le=10.0)


@dataclass(frozen=True)
class GuidanceConfig(_Section):
    """Geodesic tangential guidance phi (paper Eq. geo_approx)."""

    _name = "guidance"
    steps: int = _param(40, "", "N: rollout steps per candidate direction", ge=1, le=1000)
    activation_range: float = _param(3.0, "m", "h^phi is only taken from clusters this close", gt=0.0, le=50.0)
    clearance: float = _param(0.35, "m", "a cluster obstructs the straight path when it passes this close",
                              ge=0.0, le=5.0)
    nu_phi: float = _param(0.3, "m/s", "minimum speed along phi in the guidance row", gt=0.0, le=5.0)
    hysteresis: float = _param(0.15, "", "relative cost bonus of last cycle's direction", ge=0.0, lt=1.0)
    projection_steps: int = _param(8, "", "Newton steps onto the zero isoline (narrow stage)", ge=0, le=100)


@dataclass(frozen=True)
class StagesConfig(_Section):
    """Stage selection and adaptation (paper Sec. III-E.2, III-E.3)."""

    _name = "stages"
    r_close: float = _param(1.5, "m", "dynamic stage: a person closer than this ...", gt=0.0)
    v_close: float = _param(0.2, "m/s", "... and approaching faster than this", gt=0.0)
    rect_length: float = _param(3.0, "m", "L of the inter-cluster rectangle", gt=0.0)
    rect_width: float = _param(1.6, "m", "W of the inter-cluster rectangle", gt=0.0)
    r_narrow: float = _param(1.3, "m", "narrow stage: clusters closer than this inside the rectangle", gt=0.0)
    bins: int = _param(36, "", "N_bin: bearing bins of the confinement test", ge=4, le=3600)
    d_confined: float = _param(4.0, "m", "a bin is blocked by a point nearer than this", gt=0.0)
    confined_fraction: float = _param(0.9, "", "confined when this share of the bins is blocked", gt=0.0, le=1.0)
    opening_jump: float = _param(1.0, "m", "a d_bin change this large between neighbours marks an opening", gt=0.0)
    opening_depth: float = _param(0.8, "m", "the temporary target lies this far out through the opening", ge=0.0)
    goal_near: float = _param(2.5, "m", "a confined goal switches to the narrow stage within this", ge=0.0)
    temporary_reached: float = _param(0.5, "m", "the temporary target is dropped this close to it", gt=0.0)
    opening_clearance: float = _param(0.25, "m", "the straight way to a temporary target keeps this far from the "
                                      "environment, else it is dropped", ge=0.0)
    normal_gain: float = _param(1.0, "1/s", "class-K gain, normal stage", gt=0.0,
                                rule="dynamic_gain <= normal_gain <= narrow_gain")
    narrow_gain: float = _param(2.0, "1/s", "class-K gain, narrow stage", gt=0.0)
    dynamic_gain: float = _param(0.6, "1/s", "class-K gain, dynamic stage", gt=0.0)
    normal_margin: float = _param(0.05, "m", "delta, normal stage", ge=0.0,
                                  rule="narrow_margin <= normal_margin <= dynamic_margin")
    narrow_margin: float = _param(0.0, "m", "delta, narrow stage", ge=0.0)
    dynamic_margin: float = _param(0.2, "m", "delta, dynamic stage", ge=0.0)

    def _check_relations(self) -> None:
        if not self.dynamic_gain <= self.normal_gain <= self.narrow_gain:
            self._fail("normal_gain", f"needs stages.dynamic_gain <= stages.normal_gain <= stages.narrow_gain = "
                                      f"{self.dynamic_gain} <= {self.normal_gain} <= {self.narrow_gain}")
        if not self.narrow_margin <= self.normal_margin <= self.dynamic_margin:
            self._fail("normal_margin", f"needs stages.narrow_margin <= stages.normal_margin <= stages.dynamic_margin "
                                        f"= {self.narrow_margin} <= {self.normal_margin} <= {self.dynamic_margin}")

    def to_core(self) -> _core.StageConfig:
        out = _core.StageConfig()
        for f in dataclasses.fields(self):
            if not f.name.endswith(("_gain", "_margin")):
                setattr(out, f.name, getattr(self, f.name))
        for stage in ("normal", "narrow", "dynamic"):
            setattr(out, stage, _core.BarrierParams(getattr(self, f"{stage}_gain"), getattr(self, f"{stage}_margin")))
        return out


@dataclass(frozen=True)
class YieldingConfig(_Section):
    """Yield rows: stepping out of a moving obstacle's predicted sweep (beyond the paper)."""

    _name = "yielding"
    enabled: bool = _param(True, "", "false: only the paper's CBF rows against people")
    horizon: float = _param(3.0, "s", "T: closest approaches within this time ahead are yielded to", gt=0.0, le=10.0)
    min_speed: float = _param(0.2, "m/s", "obstacles slower than this are not predicted", gt=0.0)
    activation: float = _param(0.5, "m", "a row is added when the soft barrier is below this", ge=0.0)
    gain: float = _param(1.0, "1/s", "class-K gain of the soft barrier", gt=0.0)
    margin: float = _param(0.2, "m", "delta of the soft barrier", ge=0.0)
    samples: int = _param(8, "", "tau samples before the golden-section refinement", ge=2, le=100)

    def to_core(self) -> _core.YieldConfig:
        return self._to_core(_core.YieldConfig)


@dataclass(frozen=True)
class RouteConfig(_Section):
    """Memory-aware route: A* over the remembered grid, optimistic about unseen cells, and a
    waypoint on it for the controller (beyond the paper; see docs/route.md)."""

    _name = "route"
    enabled: bool = _param(True, "", "false: steer straight to the goal, the paper's local guidance only")
    replan_period: float = _param(0.5, "s", "the route is replanned at scans at least this far apart", ge=0.0,
                                  le=10.0)
    resolution: float = _param(0.1, "m", "planning cell side", ge=0.02, le=1.0)
    tolerance: float = _param(0.1, "m", "cells with clearance >= robot.radius - this are free",
                              ge=0.0, rule="<= robot.radius")
    comfort: float = _param(0.5, "m", "clearance beyond the free threshold that still costs extra", ge=0.0, le=10.0)
    comfort_weight: float = _param(1.0, "", "extra cost per metre where the route hugs a wall", ge=0.0, le=100.0)
    tight_cost: float = _param(50.0, "", "cost per metre below the free threshold", ge=1.0, le=1e6)
    unknown_cost: float = _param(1.0, "", "cost per metre through never-observed cells (1 = optimistic)",
                                 ge=1.0, le=100.0)
    margin: float = _param(3.0, "m", "the search raster extends this far around the explored area", ge=0.0,
                           le=100.0)
    lookahead: float = _param(3.0, "m", "the waypoint is at most this far along the route", gt=0.0, le=50.0)
    person_clearance: float = _param(0.2, "m", "occupied cells this far beyond a track's radius are not walls",
                                     ge=0.0, le=2.0)

    probe_radius: float = _param(1.5, "m", "never-observed cells this close to where the robot has been count "
                                 "as wall (shadows it could not see into)", ge=0.0, le=10.0)

    def to_core(self, robot: RobotConfig) -> _core.RouteConfig:
        out = _core.RouteConfig()
        for f in dataclasses.fields(self):
            if f.name not in ("enabled", "replan_period"):
                setattr(out, f.name, getattr(self, f.name))
        out.robot_radius = robot.radius
        return out


@dataclass(frozen=True)
class PerceptionConfig(_Section):
    """People perception (paper Sec. III-B): the LiDAR branch, the cross-checks with the
    camera masks, the tracker, and the segmenter (see docs/perception.md)."""

    _name = "perception"
    mode: str = _param("fusion", "", "fusion: LiDAR and camera masks (LiDAR alone while no images arrive); "
                       "lidar: LiDAR alone; external: tracks come from Navigator.update_tracks",
                       choices=("fusion", "lidar", "external"))
    image_timeout: float = _param(0.3, "s", "masks older than this at a scan are not used (LiDAR-only fallback); "
                                  "a person walks 0.45 m in 0.3 s", gt=0.0, le=10.0)
    # LiDAR branch
    z_min: float = _param(0.15, "m", "height band bottom above the floor: removes the floor", ge=-5.0,
                          rule="< z_max")
    z_max: float = _param(1.2, "m", "height band top: removes structure above the robot", le=10.0)
    max_range: float = _param(12.0, "m", "points farther from the sensor are not searched for people", gt=0.0,
                              le=100.0)
    cell: float = _param(0.05, "m", "floor binning of the band points before clustering", ge=0.01, le=0.5)
    cluster_tolerance: float = _param(0.2, "m", "Euclidean clustering distance", le=2.0, rule=">= cell")
    min_cluster_cells: int = _param(3, "", "smaller groups are noise", ge=1, le=10000)
    radius_min: float = _param(0.1, "m", "smallest circle that can be a person", gt=0.0, rule="< radius_max")
    radius_max: float = _param(0.6, "m", "largest circle that can be a person", le=3.0)
    circle_rms_max: float = _param(0.04, "m", "a person's circle fits its points at least this well", gt=0.0, le=1.0)
    line_ratio: float = _param(2.0, "", "and a line fits them at least this many times worse", ge=1.0, le=100.0)
    line_rms_max: float = _param(0.04, "m", "a group fitting a line this well is a wall", gt=0.0, le=1.0)
    # Cross-checks
    tau: float = _param(0.5, "", "fraction of a candidate's seen points inside a person mask to keep it", ge=0.0,
                        le=1.0)
    min_seen_points: int = _param(3, "", "a candidate fewer camera-seen points back is unverified", ge=1, le=10000)
    keep_unverified: bool = _param(True, "", "keep candidates no camera sees (false: drop them)")
    person_class: int = _param(0, "", "segmenter class id of a person (COCO: 0)", ge=0, le=10000)
    min_mask_points: int = _param(2, "", "LiDAR points a mask needs inside it to give p_image", ge=1, le=10000)
    match_distance: float = _param(0.6, "m", "p_image this close to a kept candidate is that candidate", gt=0.0,
                                   le=5.0)
    merge_distance: float = _param(0.6, "m", "recovered detections this close are one person (camera seams)",
                                   ge=0.0, le=5.0)
    person_radius: float = _param(0.3, "m", "radius of a person recovered from a mask", gt=0.0, le=3.0)
    min_person_width: float = _param(0.25, "m", "a mask narrower than this at its p_image's depth (and not cut "
                                     "by the image side) recovers no one", ge=0.0, rule="< max_person_width")
    max_person_width: float = _param(1.2, "m", "nor one wider than this", gt=0.0, le=10.0)
    # Tracker
    measurement_std: float = _param(0.1, "m", "detection position noise", gt=0.0, le=5.0)
    accel_std: float = _param(2.0, "m/s^2", "white-acceleration process noise of the constant-velocity model",
                              gt=0.0, le=50.0)
    gate: float = _param(3.5, "sigma", "Mahalanobis association gate", gt=0.0, le=100.0)
    gate_distance: float = _param(1.0, "m", "and never farther than this", gt=0.0, le=20.0)
    max_speed: float = _param(2.5, "m/s", "fastest person, for a track's second detection", gt=0.0, le=20.0)
    confirm_hits: int = _param(2, "", "detections before a track is published", ge=1, le=100)
    max_coast: float = _param(1.0, "s", "a track undetected this long, or longer than it had been seen, is "
                                "dropped", ge=0.0, le=10.0)
    radius_gain: float = _param(0.2, "", "smoothing of a track's radius per detection", gt=0.0, le=1.0)
    # Segmenter (camera branch)
    segmenter_weights: str = _param("", "", "path of the YOLO segmentation weights (.pt); nothing is downloaded")
    segmenter_conf: float = _param(0.25, "", "smallest score of a mask", ge=0.0, le=1.0)
    segmenter_device: str = _param("cpu", "", "torch device of the segmenter: cpu, cuda, cuda:0, ...")
    segmenter_imgsz: int = _param(640, "px", "inference size of the segmenter", ge=32, le=4096)

    _LIDAR = ("z_min", "z_max", "max_range", "cell", "cluster_tolerance", "min_cluster_cells", "radius_min",
              "radius_max", "circle_rms_max", "line_ratio", "line_rms_max")
    _CROSS = ("tau", "min_seen_points", "keep_unverified", "person_class", "min_mask_points", "match_distance",
              "merge_distance", "person_radius", "min_person_width", "max_person_width")
    _TRACKER = ("measurement_std", "accel_std", "gate", "gate_distance", "max_speed", "confirm_hits", "max_coast",
                "radius_gain")

    def _check_relations(self) -> None:
        if not self.z_min < self.z_max:
            self._fail("z_min", f"must be < perception.z_max = {self.z_max}")
        if not self.radius_min < self.radius_max:
            self._fail("radius_min", f"must be < perception.radius_max = {self.radius_max}")
        if not self.min_person_width < self.max_person_width:
            self._fail("min_person_width", f"must be < perception.max_person_width = {self.max_person_width}")
        if not self.cluster_tolerance >= self.cell:
            self._fail("cluster_tolerance", f"must be >= perception.cell = {self.cell}")

    def _core_section(self, core_type, keys):
        out = core_type()
        for key in keys:
            setattr(out, key, getattr(self, key))
        return out

    def to_core(self) -> tuple:
        """The C++ configs: (LidarDetectorConfig, CrossCheckConfig, TrackerConfig)."""
        return (self._core_section(_core.LidarDetectorConfig, self._LIDAR),
                self._core_section(_core.CrossCheckConfig, self._CROSS),
                self._core_section(_core.TrackerConfig, self._TRACKER))


@dataclass(frozen=True)
class QpConfig(_Section):
    """The ProxQP solve of the controller's QP."""

    _name = "qp"
    eps_coarse: float = _param(1e-4, "", "ProxQP tolerance of the first solve; its active set is then solved "
                               "exactly (polished)", gt=0.0, le=1e-1, rule=">= qp.eps_abs")
    eps_abs: float = _param(1e-9, "", "ProxQP tolerance of the second solve, when polishing the first fails",
                            gt=0.0, le=1e-2)
    max_iterations: int = _param(50, "", "ProxQP outer iterations", ge=1)
    max_inner_iterations: int = _param(30, "", "ProxQP inner iterations per outer one", ge=1)
    initial_mu_in: float = _param(1e-4, "", "ProxQP's initial inequality penalty", gt=0.0)

    def _check_relations(self) -> None:
        if not self.eps_coarse >= self.eps_abs:
            self._fail("eps_coarse", f"must be >= qp.eps_abs = {self.eps_abs}")
    feasibility_tol: float = _param(1e-7, "m/s", "largest row or bound violation accepted as solved", gt=0.0)
    active_tol: float = _param(1e-6, "m/s", "a row this close to its bound is reported active", gt=0.0)

    def to_core(self) -> _core.QpSettings:
        return self._to_core(_core.QpSettings)


@dataclass(frozen=True)
class SimConfig(_Section):
    """The simulator and the runner (paper Sec. IV-A): sensors, people, noise, timing."""

    _name = "sim"
    lidar_channels: int = _param(16, "", "LiDAR rings", ge=1, le=512)
    lidar_elevation_min: float = _param(-0.2618, "rad", "lowest ring", ge=-1.5, le=1.5,
                                        rule="<= lidar_elevation_max")
    lidar_elevation_max: float = _param(0.2618, "rad", "highest ring", ge=-1.5, le=1.5)
    lidar_rays: int = _param(1024, "", "LiDAR bearings per ring over 360 degrees", ge=1, le=16384)
    lidar_max_range: float = _param(30.0, "m", "farthest LiDAR return", gt=0.0, le=300.0)
    lidar_range_noise: float = _param(0.01, "m", "standard deviation of the LiDAR range", ge=0.0, le=1.0)
    lidar_height: float = _param(0.5, "m", "LiDAR mount height above the floor", gt=0.0, le=10.0)
    sensor_rate: float = _param(10.0, "Hz", "LiDAR (and track) rate; a divisor of the control rate", gt=0.0, le=100.0)
    timeout: float = _param(120.0, "s", "an episode that has not reached the goal by then fails", gt=0.0)
    goal_tolerance: float = _param(0.3, "m", "the goal is reached within this distance", gt=0.0)
    body_height: float = _param(0.5, "m", "robot body height: static geometry starting below it can be hit",
                                gt=0.0)
    person_height: float = _param(1.7, "m", "people are cylinders this tall", gt=0.0)
    encounter_radius: float = _param(3.0, "m", "a person this close (true centres) is an encounter", gt=0.0)
    localisation_noise_xy: float = _param(0.0, "m", "standard deviation of the position estimate", ge=0.0)
    localisation_noise_yaw: float = _param(0.0, "rad", "standard deviation of the heading estimate", ge=0.0)
    track_noise: float = _param(0.0, "m", "standard deviation of ground-truth track positions", ge=0.0)
    track_delay: float = _param(0.0, "s", "tracks reach the navigator this late", ge=0.0, le=2.0)

    def _check_relations(self) -> None:
        if not self.lidar_elevation_min <= self.lidar_elevation_max:
            self._fail("lidar_elevation_min", f"must be <= sim.lidar_elevation_max = {self.lidar_elevation_max}")

    def lidar_config(self) -> _core.LidarConfig:
        out = _core.LidarConfig()
        out.channels = self.lidar_channels
        out.elevation_min = self.lidar_elevation_min
        out.elevation_max = self.lidar_elevation_max
        out.horizontal_rays = self.lidar_rays
        out.max_range = self.lidar_max_range
        out.range_noise = self.lidar_range_noise
        out.mount_height = self.lidar_height
        return out


_SECTIONS = {"robot": RobotConfig, "grid": GridConfig, "scene": SceneConfig, "fields": FieldsConfig,
             "control": ControlConfig, "guidance": GuidanceConfig, "stages": StagesConfig,
             "yielding": YieldingConfig, "route": RouteConfig, "perception": PerceptionConfig, "qp": QpConfig,
             "sim": SimConfig}


@dataclass(frozen=True)
class MemnavConfig:
    """All of memnav's settings, one section per module."""

    robot: RobotConfig = field(default_factory=RobotConfig)
    grid: GridConfig = field(default_factory=GridConfig)
    scene: SceneConfig = field(default_factory=SceneConfig)
    fields: FieldsConfig = field(default_factory=FieldsConfig)
    control: ControlConfig = field(default_factory=ControlConfig)
    guidance: GuidanceConfig = field(default_factory=GuidanceConfig)
    stages: StagesConfig = field(default_factory=StagesConfig)
    yielding: YieldingConfig = field(default_factory=YieldingConfig)
    route: RouteConfig = field(default_factory=RouteConfig)
    perception: PerceptionConfig = field(default_factory=PerceptionConfig)
    qp: QpConfig = field(default_factory=QpConfig)
    sim: SimConfig = field(default_factory=SimConfig)

    def __post_init__(self) -> None:
        if self.route.tolerance > self.robot.radius:
            raise ConfigError(f"route.tolerance = {self.route.tolerance} must be <= robot.radius = "
                              f"{self.robot.radius}: the free threshold robot.radius - route.tolerance is a clearance")

    def controller_config(self) -> _core.ControllerConfig:
        """The C++ controller's configuration: robot limits and radius, and the control,
        guidance, stages, yielding and qp sections."""
        c = self.control
        out = _core.ControllerConfig()
        out.limits = self.robot.to_core_limits()
        barrier = _core.BarrierConfig()
        barrier.form = _BARRIER_FORMS[c.barrier]
        barrier.robot_radius = self.robot.radius
        for key in ("lookahead", "heading_weight", "sensing_range"):
            setattr(barrier, key, getattr(c, key))
        out.barrier = barrier
        nominal = _core.NominalConfig()
        for key in ("k_v", "k_omega", "v_nominal"):
            setattr(nominal, key, getattr(c, key))
        out.nominal = nominal
        out.guidance = self.guidance._to_core(_core.GuidanceConfig)
        out.stages = self.stages.to_core()
        out.yielding = self.yielding.to_core()
        out.qp = self.qp.to_core()
        for key in ("dt", "use_modulation", "use_stages", "weight_v", "weight_omega", "slack_penalty"):
            setattr(out, key, getattr(c, key))
        return out

    @classmethod
    def from_dict(cls, values: Mapping[str, Any] | None) -> "MemnavConfig":
        """Overrides over the defaults: ``{"grid": {"resolution": 0.1}}``."""
        values = dict(values or {})
        for section in values:
            if section not in _SECTIONS:
                hint = difflib.get_close_matches(section, _SECTIONS, n=1)
                raise ConfigError(f"unknown section '{section}'" + (f"; did you mean '{hint[0]}'?" if hint else ""))
            if not isinstance(values[section], Mapping):
                raise ConfigError(f"section '{section}' must be a mapping, got {type(values[section]).__name__}")
        return cls(**{name: kind.from_dict(values.get(name, {})) for name, kind in _SECTIONS.items()})

    @classmethod
    def from_yaml(cls, path: str | Path) -> "MemnavConfig":
        path = Path(path)
        if not path.is_file():
            raise ConfigError(f"config file not found: {path}")
        with path.open() as f:
            try:
                values = yaml.safe_load(f)
            except yaml.YAMLError as e:
                raise ConfigError(f"{path}: not valid YAML: {e}") from None
        if values is not None and not isinstance(values, Mapping):
            raise ConfigError(f"{path}: the top level must be a mapping of sections")
        return cls.from_dict(values)

    @classmethod
    def defaults_yaml(cls) -> dict:
        """The packaged defaults file, parsed."""
        text = resources.files("memnav").joinpath("defaults.yaml").read_text()
        return yaml.safe_load(text)

    def to_dict(self) -> dict:
        return {name: getattr(self, name).to_dict() for name in _SECTIONS}

    def to_yaml(self, path: str | Path) -> None:
        Path(path).write_text(yaml.safe_dump(self.to_dict(), sort_keys=False))


def describe() -> str:
    """A table of every key: default, unit, allowed range and meaning."""
    rows = ["| key | default | unit | allowed | meaning |", "|---|---|---|---|---|"]
    for name, kind in _SECTIONS.items():
        for f in dataclasses.fields(kind):
            m = f.metadata
            allowed = _allowed(m) + (f"; {m['rule']}" if m["rule"] else "")
            default = "null" if f.default is None else str(f.default).lower() if isinstance(f.default, bool) else f.default
            rows.append(f"| {name}.{f.name} | {default} | {m['unit']} | {allowed} | {m['doc']} |")
    return "\n".join(rows)
