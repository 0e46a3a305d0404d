"""Typed configuration of memnav: one section per module, every key with a unit, a range
and a meaning, described once.

The keys of the C++ core are described by its settings tables, next to each C++ struct
(``_core.settings_schema()``); the keys only Python reads (the perception mode and the
segmenter, the route's replanning, the simulator's runner and cameras) are described in
``_PYTHON_SETTINGS`` below, in the same form. From these descriptions come the section
classes, their validation, the C++ structs the core runs on, the YAML of the defaults
(``defaults_yaml``, ``memnav config --yaml``) and the table of ``describe``
(``memnav config``). A bad value raises :class:`ConfigError` naming the key, the value and
the allowed range.

Example::

    cfg = memnav.MemnavConfig.from_yaml("my_robot.yaml")      # overrides over the defaults
    cfg = cfg.replace("perception.mode", "external")          # settings are immutable
    cfg = cfg.with_overrides({"grid": {"resolution": 0.1}, "robot.radius": 0.3})
    grid = memnav.OccupancyGrid(cfg.grid)
"""

from __future__ import annotations

import dataclasses
import difflib
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping

import yaml

from . import _core

__all__ = ["ConfigError", "Setting", "RobotConfig", "GridConfig", "SceneConfig", "FieldsConfig", "ControlConfig",
           "GuidanceConfig", "StagesConfig", "YieldingConfig", "PeoplePreviewConfig", "RouteConfig",
           "PerceptionConfig", "QpConfig", "DwaConfig", "CeCbfConfig", "MpcCbfConfig", "OrcaConfig", "SimConfig",
           "MemnavConfig", "settings", "describe"]


class ConfigError(ValueError):
    """A configuration key has a bad value, a bad type, or does not exist."""


_INF = math.inf
# libyaml's C parser and emitter where PyYAML was built with them: six times faster.
_YAML_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
_YAML_DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)


@dataclass(frozen=True)
class Setting:
    """One key: where it lives, its type, default, unit, allowed values and meaning.

    ``owner`` and ``member`` name the C++ struct and member it fills (None for keys only
    Python reads); ``rule`` a constraint against other keys, checked by the owner's
    ``validate()``; ``optional`` keys may be null, meaning what ``doc`` says."""

    section: str
    key: str
    type: str  # float | int | bool | choice | str
    default: Any
    unit: str = ""
    lo: float = -_INF
    hi: float = _INF
    lo_closed: bool = False
    hi_closed: bool = False
    choices: tuple = ()
    doc: str = ""
    rule: str = ""
    owner: str | None = None
    member: str | None = None
    optional: bool = False

    @property
    def name(self) -> str:
        return f"{self.section}.{self.key}"

    def allowed(self) -> str:
        if self.type == "bool":
            return "true | false"
        if self.type == "choice":
            return " | ".join(self.choices)
        if self.type == "str":
            return "text"
        number = (lambda x: str(int(x))) if self.type == "int" else (lambda x: f"{x:g}")
        lo = "-inf" if self.lo == -_INF else number(self.lo)
        hi = "inf" if self.hi == _INF else number(self.hi)
        text = f"{'[' if self.lo_closed else '('}{lo}, {hi}{']' if self.hi_closed else ')'}"
        return f"{text} {self.unit}" if self.unit else text

    def check(self, value: Any) -> Any:
        """The value, as this key's type (an int for a float key becomes a float), or ConfigError."""
        if value is None and self.optional:
            return None
        value = self._coerce(value)
        if self.type == "choice" and value not in self.choices:
            raise ConfigError(f"{self.name} = {value!r} is not one of: {self.allowed()}")
        if self.type in ("float", "int"):
            if not math.isfinite(value):
                raise ConfigError(f"{self.name} = {value!r} is not finite; allowed {self.allowed()}")
            above = value >= self.lo if self.lo_closed else value > self.lo
            below = value <= self.hi if self.hi_closed else value < self.hi
            if not (above and below):
                raise ConfigError(f"{self.name} = {value!r} is out of range: allowed {self.allowed()}")
        return value

    def _coerce(self, value: Any) -> Any:
        want = {"float": float, "int": int, "bool": bool, "choice": str, "str": str}[self.type]
        if want is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        if want is int and isinstance(value, float) and value.is_integer():
            value = int(value)
        if isinstance(value, bool) != (want is bool) or not isinstance(value, want):
            raise ConfigError(f"{self.name} = {value!r} has type {type(value).__name__}; expected {want.__name__}")
        return value


def _from_core(info) -> Setting:
    r = info.range
    return Setting(section=info.section, key=info.key, type=info.type, default=info.default, unit=info.unit,
                   lo=r.lo, hi=r.hi, lo_closed=r.lo_closed, hi_closed=r.hi_closed, choices=tuple(info.choices),
                   doc=info.doc, rule=info.rule, owner=info.owner, member=info.member)


def _py(section: str, key: str, default: Any, unit: str, doc: str, *, ge=None, gt=None, le=None, lt=None,
        choices: tuple = ()) -> Setting:
    """A key only Python reads."""
    kind = "choice" if choices else {bool: "bool", int: "int", float: "float", str: "str"}[type(default)]
    lo, lo_closed = (ge, True) if ge is not None else (gt if gt is not None else -_INF, False)
    hi, hi_closed = (le, True) if le is not None else (lt if lt is not None else _INF, False)
    return Setting(section=section, key=key, type=kind, default=default, unit=unit, lo=lo, hi=hi,
                   lo_closed=lo_closed, hi_closed=hi_closed, choices=choices, doc=doc)


_PYTHON_SETTINGS = (
    _py("robot", "height", 1.0, "m", "top of the robot's body, the camera mount: static geometry that starts below "
        "it can be hit, so grid.z_max must reach it; the simulator collides the body over this height "
        "(bench/short_robot.yaml: a 0.5 m body that drives under desk tops and shelves, on the planar grid)",
        gt=0.0, le=10.0),
    _py("control", "controller", "mcbf", "", "the local controller the navigator runs (memnav.controllers): mcbf, "
        "the paper's stage-adaptive MCBF-QP on memnav's fields; dwa, the dynamic window approach as Nav2's DWB "
        "with its default critics on the remembered grid; ce-cbf, the circulation-embedded CBF-QP on a GP "
        "of the current scan (section ce_cbf); mpc-cbf, the MPC-CBF baseline on ellipses of the current "
        "scan (needs memnav[baselines]); orca, an ORCA robot among the people's tracks that ignores static "
        "geometry, the reference of CrowdNav's protocol (section orca; needs memnav[baselines])",
        choices=("mcbf", "dwa", "ce-cbf", "mpc-cbf", "orca")),
    _py("control", "sensor_timeout", 0.5, "s", "the navigator drives only on a view this recent: with no scan (and, "
        "with perception.mode external, no tracks) for longer, control() brakes to a stop at the robot's limits and "
        "says why (NavCommand.fault) until they come again", gt=0.0, le=60.0),
    _py("control", "pose_jump_distance", 0.3, "m", "a scan's sensor pose farther from the last trusted scan's than "
        "the robot can drive in the time between (the larger of robot.v_max and -robot.v_min times it) plus this "
        "has jumped: the scan is kept out of the memory (memnav.pose_check)", gt=0.0, le=100.0),
    _py("control", "pose_jump_angle", 0.35, "rad", "the same for the heading, over robot.omega_max times the time "
        "between", gt=0.0, le=6.3),
    _py("control", "pose_settle_scans", 5, "", "a jump that holds for this many scans in a row, each reachable "
        "from the one before, is a new frame: trusted from then on, with the memory of the old frame dropped",
        ge=1, le=1000),
    _py("control", "untrusted_pose_speed", 0.2, "m/s", "while the last scan's pose is untrusted (a jump, or "
        "update_scan(pose_ok=False)) the speed is held to this, reached at the deceleration limit; after "
        "control.sensor_timeout without a trusted scan the robot brakes to a stop", ge=0.0, le=10.0),
    _py("orca", "neighbor_dist", 10.0, "m", "people farther than this are ignored (CrowdNav's ORCA)", gt=0.0,
        le=1000.0),
    _py("orca", "max_neighbors", 10, "", "at most this many people are taken into account", ge=1, le=1000),
    _py("orca", "time_horizon", 5.0, "s", "the chosen velocity stays collision-free with the people, were they "
        "to keep theirs, for this long", gt=0.0, le=100.0),
    _py("orca", "safety_space", 0.0, "m", "added to the robot's radius in ORCA (CrowdNav's safety_space)",
        ge=0.0, le=5.0),
    _py("orca", "heading_gain", 3.0, "1/s", "the unicycle turns toward ORCA's velocity at this many rad/s per rad "
        "of heading error (held to robot.omega_max)", gt=0.0, le=1000.0),
    *(_py("mpc_cbf", *row[:4], **row[4]) for row in (
        # The baseline's code (jianzhuozhuTHU/MPC-D-CBF) gives every value unless the doc says otherwise.
        ("horizon", 25, "steps", "N: states of the MPC horizon (local_planner.py)", {"ge": 3, "le": 200}),
        ("step", 0.1, "s", "T: time step of the MPC model", {"gt": 0.0, "le": 1.0}),
        ("gamma", 0.3, "", "decay of the discrete CBF: h(x_{k+1}) >= (1 - gamma) h(x_k)", {"gt": 0.0, "le": 1.0}),
        ("margin", 0.25, "m", "the barrier's safe distance is robot.radius + margin (their safe_dist 0.5 m for "
         "a Jackal, here 0.25 + 0.25)", {"ge": 0.0, "le": 5.0}),
        ("replan_period", 0.05, "s", "the plan is solved again this often (their replan timer); between solves "
         "the robot follows the plan", {"gt": 0.0, "le": 1.0}),
        ("reference_spacing", 0.1, "m", "spacing of the straight reference path from the robot to the target; "
         "reference state i is i points ahead of the nearest (their global path step)", {"gt": 0.0, "le": 1.0}),
        ("v_floor", 0.1, "m/s", "lowest speed farther than near_goal from the path's end; within it the speed "
         "may go down to -v_floor (their v_min)", {"ge": 0.0, "le": 10.0}),
        ("near_goal", 1.0, "m", "distance to the path's end within which reversing is allowed", {"ge": 0.0, "le": 100.0}),
        ("stage_weight", 0.1, "", "w_s: weight of the stage state costs", {"ge": 0.0, "le": 1e6}),
        ("q_position", 1.0, "1/m^2", "Q_0 on x and y (also the terminal Q_t)", {"ge": 0.0, "le": 1e6}),
        ("q_position_growth", 0.05, "1/m^2", "increase of Q_i on x and y per step", {"ge": 0.0, "le": 1e6}),
        ("q_heading", 0.02, "1/rad^2", "Q_0 on the heading (also the terminal Q_t)", {"ge": 0.0, "le": 1e6}),
        ("q_heading_growth", 0.005, "1/rad^2", "increase of Q_i on the heading per step", {"ge": 0.0, "le": 1e6}),
        ("terminal_weight", 5.0, "", "w_t: weight of the terminal cost on the last state", {"ge": 0.0, "le": 1e6}),
        ("r_v", 0.1, "s^2/m^2", "R on the speed", {"ge": 0.0, "le": 1e6}),
        ("r_omega", 0.02, "s^2/rad^2", "R on the turn rate", {"ge": 0.0, "le": 1e6}),
        ("ipopt_max_iter", 200, "", "IPOPT iteration limit, so a hard solve cannot stall the control loop: about "
         "0.1 s of IPOPT (0.46 ms per iteration on the 2-core VM), one MPC step. A limit in iterations, not in time, "
         "keeps a run independent of how busy the machine is", {"ge": 1, "le": 100000}),
        ("ipopt_max_cpu_time", 10.0, "s", "IPOPT CPU-time limit, a last guard against a runaway solve on a robot; far "
         "above what ipopt_max_iter allows, so that it never binds in the benchmark", {"gt": 0.0, "le": 100.0}),
        ("ipopt_acceptable_tol", 1e-3, "", "IPOPT acceptable_tol and acceptable_obj_change_tol", {"gt": 0.0, "le": 1.0}),
        ("grid_size", 14.0, "m", "side of the square local grid around the robot (for_simulation.launch)",
         {"gt": 0.0, "le": 100.0}),
        ("grid_resolution", 0.1, "m", "cell size of the local grid", {"gt": 0.0, "le": 1.0}),
        ("dbscan_eps", 0.5, "m", "DBSCAN radius (their DBSCAN_R: 5 cells)", {"gt": 0.0, "le": 10.0}),
        ("dbscan_min_points", 5, "cells", "DBSCAN core size, the cell itself included (their DBSCAN_N 4 "
         "neighbours)", {"ge": 1, "le": 1000}),
        ("max_cluster_cells", 500, "cells", "larger clusters get no ellipse", {"ge": 1, "le": 1000000}),
        ("max_cluster_extent", 3.0, "m", "clusters wider than this along x or y get no ellipse (walls)",
         {"gt": 0.0, "le": 100.0}),
        ("max_semi_axis", 20.0, "m", "ellipses with a longer semi-axis are dropped", {"gt": 0.0, "le": 1000.0}),
        ("ellipse_tolerance", 1e-3, "", "Khachiyan's stopping tolerance: the area is within about this fraction "
         "of the minimum (memnav's; their CGAL fit is exact)", {"gt": 0.0, "le": 0.1}),
        ("kf_period", 0.1, "s", "the period the Kalman filter's process noise is given per (their T)",
         {"gt": 0.0, "le": 10.0}),
        ("kf_initial_var", 0.025, "", "initial covariance of every state (m^2, rad^2, m^2/s^2)", {"gt": 0.0, "le": 1e6}),
        ("kf_process_var", 8e-5, "", "process noise of every state per kf_period", {"ge": 0.0, "le": 1e6}),
        ("kf_position_var", 8e-4, "m^2", "measurement noise of the centre, before the shape gain", {"gt": 0.0, "le": 1e6}),
        ("kf_axes_var", 8e-3, "m^2", "measurement noise of the semi-axes", {"gt": 0.0, "le": 1e6}),
        ("kf_heading_var", 8e-12, "rad^2", "measurement noise of the heading", {"gt": 0.0, "le": 1e6}),
        ("kf_confidence", 0.95, "", "the predicted semi-axes grow by this times the predicted standard "
         "deviations (centre + semi-axes)", {"ge": 0.0, "le": 100.0}),
        ("kf_shape_window", 10, "scans", "semi-axes measurements kept to judge a track's shape", {"ge": 1, "le": 1000}),
        ("kf_shape_var_lo", 0.005, "", "shape spread at or below which the centre is trusted fully",
         {"gt": 0.0, "le": 1e3}),
        ("kf_shape_var_span", 10.0, "", "the centre's noise is kf_position_gain_max times larger from a shape "
         "spread of kf_shape_var_lo x this on (their 0.05 = 0.005 x 10)", {"gt": 1.0, "le": 1e6}),
        ("kf_position_gain_max", 3000.0, "", "largest factor on the centre's measurement noise", {"ge": 1.0, "le": 1e9}),
        ("match_distance", 1.0, "m", "an ellipse continues the last scan's track it is assigned to when their "
         "centres are closer than this", {"gt": 0.0, "le": 100.0}),
        ("history_distance", 0.2, "m", "otherwise it continues an earlier track closer than this", {"ge": 0.0, "le": 100.0}),
    )),
    _py("route", "enabled", True, "", "false: steer straight to the goal, the paper's local guidance only"),
    _py("route", "replan_period", 0.5, "s", "the route is replanned at scans at least this far apart", ge=0.0, le=10.0),
    _py("perception", "mode", "fusion", "", "fusion: LiDAR and camera masks (LiDAR alone while no images arrive); "
        "lidar: LiDAR alone; external: tracks come from Navigator.update_tracks",
        choices=("fusion", "lidar", "external")),
    _py("perception", "max_tracks", 200, "", "external tracks kept: beyond this many, the nearest to the robot "
        "(each one costs a safety row and its place in the preview), with a warning", ge=1, le=100000),
    _py("perception", "image_timeout", 0.3, "s", "masks older than this at a scan are not used (LiDAR-only "
        "fallback); a person walks 0.45 m in 0.3 s", gt=0.0, le=10.0),
    _py("perception", "segmenter_weights", "", "", "path of the YOLO segmentation weights (.pt); nothing is "
        "downloaded"),
    _py("perception", "segmenter_conf", 0.25, "", "smallest score of a mask", ge=0.0, le=1.0),
    _py("perception", "segmenter_device", "cpu", "", "torch device of the segmenter: cpu, cuda, cuda:0, ..."),
    _py("perception", "segmenter_imgsz", 640, "px", "inference size of the segmenter", ge=32, le=4096),
    _py("sim", "sensor_rate", 10.0, "Hz", "LiDAR (and track) rate; a divisor of the control rate", gt=0.0, le=100.0),
    _py("sim", "timeout", 120.0, "s", "an episode that has not reached the goal by then fails", gt=0.0, le=1e6),
    _py("sim", "goal_tolerance", 0.3, "m", "the goal is reached within this distance", gt=0.0, le=10.0),
    _py("sim", "lidar_sweep", True, "", "the LiDAR takes each scan over its period (1 / sensor_rate) while the "
        "robot and the people move, each return in the sensor frame of its instant, as a spinning LiDAR's driver "
        "delivers it, and the navigator de-skews it (memnav.sweep); false: the whole scan at one instant"),
    _py("sim", "contact_ends_episode", True, "", "the first static collision ends the episode as a failure, as a "
        "wall stops a real base (people still pass through the robot); false: the disc drives on through"),
    _py("sim", "person_contact_ends_episode", False, "", "the first contact with a person ends the episode as a "
        "collision (CrowdNav's protocol); false: people pass through the robot, as Gazebo's actors do, and each "
        "contact is counted"),
    _py("sim", "person_height", 1.7, "m", "people are this tall", gt=0.0, le=10.0),
    _py("sim", "person_legs", True, "", "people as a torso on two legs that swing with the gait (the "
        "sim.person_* shape keys), as a 3-D LiDAR sees them; false: one cylinder of the person's radius"),
    _py("sim", "encounter_radius", 3.0, "m", "an encounter starts when a person comes this close (true centres)",
        gt=0.0, le=100.0),
    _py("sim", "encounter_hysteresis", 0.5, "m", "and ends when they are farther apart than encounter_radius + this",
        ge=0.0, le=100.0),
    _py("sim", "ghost_cell_distance", 0.2, "m", "a ghost cell is an occupied grid cell farther than this from all "
        "static geometry in the grid's band, and from where a person stood (radius + this) within ghost_cell_after",
        gt=0.0, le=10.0),
    _py("sim", "ghost_cell_after", 2.0, "s", "a person's cells count as ghosts once the person has been gone this long",
        ge=0.0, le=60.0),
    _py("sim", "localisation_noise_xy", 0.0, "m", "standard deviation of the position estimate", ge=0.0, le=10.0),
    _py("sim", "localisation_noise_yaw", 0.0, "rad", "standard deviation of the heading estimate", ge=0.0, le=3.2),
    _py("sim", "localisation", "truth", "", "the pose the navigator is given (memnav.sim.localisation): truth, "
        "with the noise of sim.localisation_noise_*; ekf, the pose EKF (section estimation) predicted to the "
        "control time, fed by the simulated LIO (sim.lio_*) and wheel odometry (sim.wheel_*)",
        choices=("truth", "ekf")),
    _py("sim", "lio_rate", 10.0, "Hz", "LIO poses per second (FAST-LIO2 publishes at the LiDAR's rate)",
        gt=0.0, le=1000.0),
    _py("sim", "lio_noise_xy", 0.02, "m", "standard deviation of a LIO position, also its reported covariance",
        gt=0.0, le=10.0),
    _py("sim", "lio_noise_yaw", 0.005, "rad", "standard deviation of a LIO heading, also its reported covariance",
        gt=0.0, le=3.2),
    _py("sim", "lio_drift_xy", 0.005, "m/sqrt(s)", "random walk of the LIO's position drift (about 1 cm in 4 s)",
        ge=0.0, le=10.0),
    _py("sim", "lio_drift_yaw", 0.001, "rad/sqrt(s)", "random walk of the LIO's heading drift", ge=0.0, le=1.0),
    _py("sim", "lio_dropouts", 1.0, "1/min", "LIO dropouts per minute of driving, on average", ge=0.0, le=600.0),
    _py("sim", "lio_dropout_min", 1.0, "s", "shortest LIO dropout", ge=0.0, le=600.0),
    _py("sim", "lio_dropout_max", 3.0, "s", "longest LIO dropout", ge=0.0, le=600.0),
    _py("sim", "lio_jumps", 0.5, "1/min", "wrong LIO relocalisations per minute, on average: its poses sit "
        "sim.lio_jump off for sim.lio_jump_duration", ge=0.0, le=600.0),
    _py("sim", "lio_jump", 0.5, "m", "how far a wrong relocalisation moves the LIO's position", ge=0.0, le=100.0),
    _py("sim", "lio_jump_duration", 2.0, "s", "how long a wrong relocalisation lasts", ge=0.0, le=600.0),
    _py("sim", "wheel_rate", 50.0, "Hz", "wheel odometry readings per second", gt=0.0, le=10000.0),
    _py("sim", "wheel_noise", 0.02, "m/s", "standard deviation of one wheel's speed reading", ge=0.0, le=10.0),
    _py("sim", "wheel_slip", 1.5, "", "the simulated skid-steer base's effective track width over "
        "estimation.track_width: it turns this much slower than its wheel speeds say", ge=1.0, le=10.0),
    _py("sim", "track_noise", 0.0, "m", "standard deviation of ground-truth track positions", ge=0.0, le=10.0),
    _py("sim", "track_delay", 0.0, "s", "tracks reach the navigator this late", ge=0.0, le=2.0),
    _py("sim", "cameras", 4, "", "simulated cameras, evenly spaced in yaw", ge=1, le=64),
    _py("sim", "camera_p_miss", 0.05, "", "probability that a visible person gets no mask", ge=0.0, le=1.0),
    _py("sim", "camera_p_false", 0.02, "", "probability of a false mask on a visible static object per frame",
        ge=0.0, le=1.0),
    _py("sim", "camera_p_bleed", 0.2, "", "probability that a mask bleeds onto its neighbours", ge=0.0, le=1.0),
    _py("sim", "camera_bleed_px", 3, "px", "how far a bleeding mask spreads", ge=0, le=100),
    _py("sim", "camera_masks", "detector", "", "exact: each visible person's silhouette, through the noise above; "
        "detector: also a score per person that falls with its size in the image and the share of it hidden, "
        "which perception.segmenter_conf thresholds, and a ragged edge (memnav.sim.detector_masks)",
        choices=("exact", "detector")),
    _py("sim", "camera_score_height", 30.0, "px", "detector masks: apparent height of an unoccluded person "
        "that scores 0.5 on average (at 320 x 240 and 90 degrees, a 1.7 m person 9 m away)", gt=0.0, le=10000.0),
    _py("sim", "camera_score_visible", 0.4, "", "detector masks: visible share of a large person that scores 0.5 "
        "on average", gt=0.0, le=1.0),
    _py("sim", "camera_score_slope", 3.0, "", "detector masks: the score's logit per unit of ln(size) and of "
        "ln(visible share)", gt=0.0, le=100.0),
    _py("sim", "camera_score_noise", 0.5, "", "detector masks: standard deviation of the score's logit per "
        "frame", ge=0.0, le=10.0),
    _py("sim", "camera_edge_jitter_px", 1, "px", "detector masks: pixels this near a mask's edge are set at "
        "random", ge=0, le=20),
)

# Optional C++ keys: null in the config means the value derived here from the others.
_DERIVED_DEFAULTS: dict[str, tuple[str, Callable[["MemnavConfig"], Any]]] = {
    "scene.eps": ("null means 2 x robot.radius, so gaps the robot cannot pass join clusters",
                  lambda cfg: _robot_diameter(cfg.robot)),
}


def _robot_diameter(robot) -> float:
    return 2.0 * robot.radius
# C++ members that are no key of their own: they repeat another key.
_COPIED_MEMBERS: dict[tuple[str, str], str] = {("RouteConfig", "robot_radius"): "robot.radius",
                                                ("CeCbfConfig", "robot_radius"): "robot.radius",
                                                ("CeCbfConfig", "dt"): "control.dt",
                                                ("GuidanceConfig", "toward_target"): "route.enabled"}

# Section name -> what it configures, in the order of the YAML and the docs table.
_SECTIONS = {
    "robot": "The robot's body and command limits.",
    "grid": "Occupancy grid (paper Sec. III-C): log-odds model and how a scan becomes beams.",
    "scene": "Scene extraction (paper Sec. III-D): crop, DBSCAN, contours, dynamic split, resampling.",
    "fields": "Distance fields (paper Sec. II-B, III-D): the GPDF fit and which obstacles get one.",
    "control": "The MCBF-QP (paper Eqs. 5-6, Sec. III-E.1): barrier form, QP weights, nominal law.",
    "guidance": "Geodesic tangential guidance phi (paper Eq. geo_approx).",
    "stages": "Stage selection and adaptation (paper Sec. III-E.2, III-E.3).",
    "yielding": "Yield rows: stepping out of a moving obstacle's predicted sweep (beyond the paper).",
    "preview": "The people preview: the nominal command chosen by rolling candidate motions out a few seconds "
               "against the people's predicted discs (beyond the paper; docs/control.md).",
    "route": "Memory-aware route: A* over the remembered grid, optimistic about unseen cells, and a waypoint "
             "on it for the controller (beyond the paper; docs/route.md).",
    "perception": "People perception (paper Sec. III-B): the LiDAR branch, the cross-checks with the camera "
                  "masks, the tracker, and the segmenter (docs/perception.md).",
    "qp": "The ProxQP solve of the controller's QP.",
    "dwa": "The DWA baseline (Fox et al. 1997) as Nav2's DWB local planner with its default critics and "
           "local costmap (Nav2's default configuration; docs of memnav.controllers.dwa).",
    "ce_cbf": "The circulation-embedded CBF baseline (control.controller: ce-cbf; Keyumarsi et al.): a GP "
              "safety function of the current scan, a CBF row and a circulation row on a single integrator at a "
              "look-ahead point. Defaults from the authors' code.",
    "mpc_cbf": "The MPC-CBF baseline (Table I, [mpc_cbf_ellipse_lidar]; values from its code, "
               "jianzhuozhuTHU/MPC-D-CBF): ellipses of the current scan, their Kalman tracks, an MPC "
               "with discrete CBF rows solved by IPOPT.",
    "orca": "The ORCA robot (control.controller: orca; van den Berg et al. 2011, RVO2 from pyrvo), the "
            "reference row of CrowdNav's protocol: the holonomic velocity ORCA picks among the people's tracks, "
            "followed by the unicycle.",
    "estimation": "The planar pose EKF (paper Sec. III-A): skid-steer wheel odometry and LIO poses "
                  "(memnav/estimation/pose_ekf.hpp, `_core.PoseEkf`); the simulator's sim.localisation: ekf steers the "
                  "navigator by it.",
    "sim": "The simulator and the runner (paper Sec. IV-A): sensors, cameras, people, noise, timing.",
}


def _collect_settings() -> dict[str, list[Setting]]:
    by_section: dict[str, list[Setting]] = {name: [] for name in _SECTIONS}
    for s in _PYTHON_SETTINGS:
        by_section[s.section].append(s)
    for info in _core.settings_schema():
        s = _from_core(info)
        if s.name in _DERIVED_DEFAULTS:
            s = dataclasses.replace(s, default=None, optional=True, doc=f"{s.doc}; {_DERIVED_DEFAULTS[s.name][0]}")
        by_section[s.section].append(s)
    return by_section


_SETTINGS = _collect_settings()


def settings() -> list[Setting]:
    """Every key, section by section."""
    return [s for section in _SETTINGS.values() for s in section]


def _fill(core_obj, owner: str, value: Callable[[Setting], Any]):
    """Sets each member of the C++ struct ``core_obj`` (of type ``owner``) that a key
    describes to ``value(key)``; None leaves the member at its C++ default."""
    for s in settings():
        if s.owner != owner or (v := value(s)) is None:
            continue
        if s.type == "choice":
            v = type(getattr(core_obj, s.member))(s.choices.index(v))  # the bound enum, by its index
        setattr(core_obj, s.member, v)
    return core_obj


class _Section:
    """Validation and conversion shared by the generated section classes."""

    _name: str = ""

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            object.__setattr__(self, f.name, f.metadata["setting"].check(getattr(self, f.name)))
        # A struct that also holds another section's key is checked whole by MemnavConfig.
        owners = {f.metadata["setting"].owner for f in dataclasses.fields(self)} - {None}
        for owner in owners - {owner for owner, _ in _COPIED_MEMBERS}:
            _validate(self._core(owner))

    def _core(self, owner: str):
        """The C++ struct ``owner`` with this section's values; the keys of other sections
        (and null optional ones) keep the C++ defaults."""
        return _fill(getattr(_core, owner)(), owner,
                     lambda s: getattr(self, s.key) if s.section == self._name else None)

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, values: Mapping[str, Any]):
        known = [f.name for f in dataclasses.fields(cls)]
        for key in values:
            if key not in known:
                hint = difflib.get_close_matches(str(key), known, n=1)  # a YAML key can be a number
                suggestion = f"; did you mean '{cls._name}.{hint[0]}'?" if hint else ""
                raise ConfigError(f"unknown key '{cls._name}.{key}'{suggestion}")
        return cls(**values)


def _validate(core_obj) -> None:
    try:
        core_obj.validate()
    except ValueError as e:
        raise ConfigError(str(e)) from None


_SECTION_CLASSES: dict[str, type] = {}


def _section(name: str):
    """Makes ``cls`` the frozen dataclass of section ``name``, one field per described key."""

    def build(cls):
        cls._name = name
        cls.__doc__ = _SECTIONS[name] + "\n\nKeys: " + ", ".join(s.key for s in _SETTINGS[name]) + "."
        annotations = {}
        for s in _SETTINGS[name]:
            py_type = {"float": float, "int": int, "bool": bool, "choice": str, "str": str}[s.type]
            annotations[s.key] = py_type | None if s.optional else py_type
            setattr(cls, s.key, field(default=s.default, metadata={"setting": s, "unit": s.unit, "doc": s.doc}))
        cls.__annotations__ = annotations
        _SECTION_CLASSES[name] = dataclass(frozen=True)(cls)
        return _SECTION_CLASSES[name]

    return build


@_section("robot")
class RobotConfig(_Section):
    def to_core_limits(self) -> _core.UnicycleLimits:
        return self._core("UnicycleLimits")


@_section("grid")
class GridConfig(_Section):
    def to_core(self) -> _core.GridConfig:
        return self._core("GridConfig")


@_section("scene")
class SceneConfig(_Section):
    def to_core(self, robot: RobotConfig) -> _core.SceneConfig:
        out = self._core("SceneConfig")
        out.eps = self.eps if self.eps is not None else _robot_diameter(robot)
        return out


@_section("fields")
class FieldsConfig(_Section):
    def to_core(self) -> _core.FieldSetConfig:
        out = self._core("FieldSetConfig")
        out.gpdf = self._core("GpdfConfig")
        return out


@_section("control")
class ControlConfig(_Section):
    pass


@_section("guidance")
class GuidanceConfig(_Section):
    pass


@_section("stages")
class StagesConfig(_Section):
    def to_core(self) -> _core.StageConfig:
        return self._core("StageConfig")


@_section("yielding")
class YieldingConfig(_Section):
    def to_core(self) -> _core.YieldConfig:
        return self._core("YieldConfig")


@_section("preview")
class PeoplePreviewConfig(_Section):
    pass


@_section("route")
class RouteConfig(_Section):
    def to_core(self, robot: RobotConfig) -> _core.RouteConfig:
        out = self._core("RouteConfig")
        out.robot_radius = robot.radius
        return out


@_section("perception")
class PerceptionConfig(_Section):
    def to_core(self) -> tuple:
        """The C++ configs: (LidarDetectorConfig, CrossCheckConfig, TrackerConfig)."""
        return self._core("LidarDetectorConfig"), self._core("CrossCheckConfig"), self._core("TrackerConfig")


@_section("qp")
class QpConfig(_Section):
    def to_core(self) -> _core.QpSettings:
        return self._core("QpSettings")


@_section("dwa")
class DwaConfig(_Section):
    def to_core(self, robot: RobotConfig, control: ControlConfig) -> _core.DwaConfig:
        """The C++ config: this section with the robot's limits and radius and the control period."""
        out = self._core("DwaConfig")
        out.limits = robot.to_core_limits()
        out.robot_radius = robot.radius
        out.dt = control.dt
        return out


@_section("ce_cbf")
class CeCbfConfig(_Section):
    pass


@_section("mpc_cbf")
class MpcCbfConfig(_Section):
    pass


@_section("orca")
class OrcaConfig(_Section):
    pass


@_section("estimation")
class EstimationConfig(_Section):
    def to_core(self) -> _core.PoseEkfConfig:
        return self._core("PoseEkfConfig")


@_section("sim")
class SimConfig(_Section):
    def lidar_config(self) -> _core.LidarConfig:
        return self._core("LidarConfig")

    def person_body_config(self) -> _core.PersonBodyConfig | None:
        """The shape of a walking person, or None when people are single cylinders."""
        return self._core("PersonBodyConfig") if self.person_legs else None

    def person_walk_config(self) -> _core.PersonWalkConfig:
        """How people turn at their waypoints and how their pace wanders."""
        return self._core("PersonWalkConfig")

    def camera_config(self) -> _core.CameraConfig:
        """One camera of the rig, looking along the robot's heading (``yaw_offset`` 0)."""
        return self._core("CameraConfig")


@dataclass(frozen=True)
class MemnavConfig:
    """All of memnav's settings, one section per module (see ``describe()``)."""

    robot: RobotConfig = field(default_factory=RobotConfig)
    grid: GridConfig = field(default_factory=GridConfig)
    scene: SceneConfig = field(default_factory=SceneConfig)
    fields: FieldsConfig = field(default_factory=FieldsConfig)
    control: ControlConfig = field(default_factory=ControlConfig)
    guidance: GuidanceConfig = field(default_factory=GuidanceConfig)
    stages: StagesConfig = field(default_factory=StagesConfig)
    yielding: YieldingConfig = field(default_factory=YieldingConfig)
    preview: PeoplePreviewConfig = field(default_factory=PeoplePreviewConfig)
    route: RouteConfig = field(default_factory=RouteConfig)
    perception: PerceptionConfig = field(default_factory=PerceptionConfig)
    qp: QpConfig = field(default_factory=QpConfig)
    dwa: DwaConfig = field(default_factory=DwaConfig)
    ce_cbf: CeCbfConfig = field(default_factory=CeCbfConfig)
    mpc_cbf: MpcCbfConfig = field(default_factory=MpcCbfConfig)
    orca: OrcaConfig = field(default_factory=OrcaConfig)
    estimation: EstimationConfig = field(default_factory=EstimationConfig)
    sim: SimConfig = field(default_factory=SimConfig)

    def __post_init__(self) -> None:
        if self.grid.z_max < self.robot.height:
            raise ConfigError(f"grid.z_max ({self.grid.z_max:g} m) is below robot.height ({self.robot.height:g} m): "
                              "the grid would not keep what the robot can hit; raise grid.z_max")
        if self.sim.person_legs and not self.sim.person_hip_height < self.sim.person_height:
            raise ConfigError(f"sim.person_hip_height ({self.sim.person_hip_height:g} m) must be below "
                              f"sim.person_height ({self.sim.person_height:g} m) when sim.person_legs is true")
        if self.sim.lio_dropout_min > self.sim.lio_dropout_max:
            raise ConfigError(f"sim.lio_dropout_min ({self.sim.lio_dropout_min:g} s) exceeds sim.lio_dropout_max "
                              f"({self.sim.lio_dropout_max:g} s)")
        # Constraints across sections live in the C++ structs that hold the keys together.
        _validate(self.controller_config())
        _validate(self._core("RouteConfig"))
        _validate(self._core("SceneConfig"))
        _validate(self.ce_cbf_config())

    def value(self, key: str) -> Any:
        """The value of ``"section.key"``; a null optional key gives its derived value."""
        section, name = _split_key(key)
        v = getattr(getattr(self, section), name)
        return _DERIVED_DEFAULTS[key][1](self) if v is None and key in _DERIVED_DEFAULTS else v

    def controller_config(self) -> _core.ControllerConfig:
        """The C++ controller's configuration: robot limits and radius, and the control,
        guidance, stages, yielding, preview and qp sections."""
        out = self._core("ControllerConfig")
        for member, owner in (("limits", "UnicycleLimits"), ("barrier", "BarrierConfig"), ("nominal", "NominalConfig"),
                              ("guidance", "GuidanceConfig"), ("stages", "StageConfig"), ("yielding", "YieldConfig"),
                              ("preview", "PreviewConfig"), ("qp", "QpSettings")):
            setattr(out, member, self._core(owner))
        return out

    def ce_cbf_config(self) -> _core.CeCbfConfig:
        """The CE-CBF baseline's configuration: the ce_cbf section with the robot's limits and
        radius, control.dt and the qp section."""
        out = self._core("CeCbfConfig")
        for member, owner in (("limits", "UnicycleLimits"), ("gp", "SafetyGpConfig"),
                              ("circulation", "CirculationConfig"), ("qp", "QpSettings")):
            setattr(out, member, self._core(owner))
        return out

    def _core(self, owner: str):
        core_obj = _fill(getattr(_core, owner)(), owner, lambda s: self.value(s.name))
        for (copy_owner, member), key in _COPIED_MEMBERS.items():
            if copy_owner == owner:
                setattr(core_obj, member, self.value(key))
        return core_obj

    def replace(self, key: str, value: Any) -> "MemnavConfig":
        """A copy with ``"section.key"`` set to ``value``, validated:
        ``cfg.replace("perception.mode", "external")``."""
        return self.with_overrides({key: value})

    def with_overrides(self, overrides: Mapping[str, Any]) -> "MemnavConfig":
        """A copy with the given keys changed, as sections (``{"grid": {"resolution": 0.1}}``),
        dotted keys (``{"grid.resolution": 0.1}``) or both; validated like a YAML file."""
        values = self.to_dict()
        for name, value in overrides.items():
            if "." in name:
                section, key = _split_key(name)
                values[section][key] = value
            else:
                _check_section(name, value)
                values[name].update(value)
        return MemnavConfig.from_dict(values)

    @classmethod
    def from_dict(cls, values: Mapping[str, Any] | None) -> "MemnavConfig":
        """Overrides over the defaults: ``{"grid": {"resolution": 0.1}}``."""
        values = dict(values or {})
        for section in values:
            _check_section(section, values[section])
        return cls(**{name: kind.from_dict(values.get(name) or {}) for name, kind in _SECTION_CLASSES.items()})

    @classmethod
    def from_yaml(cls, path: str | Path) -> "MemnavConfig":
        path = Path(path)
        if not path.is_file():
            raise ConfigError(f"config file not found: {path}")
        try:
            values = yaml.load(path.read_text(encoding="utf-8"), Loader=_YAML_LOADER)
        except UnicodeDecodeError:
            raise ConfigError(f"{path}: not a text file (UTF-8 YAML expected)") from None
        except yaml.YAMLError as e:
            raise ConfigError(f"{path}: not valid YAML: {e}") from None
        if values is not None and not isinstance(values, Mapping):
            raise ConfigError(f"{path}: the top level must be a mapping of sections")
        return cls.from_dict(values)

    @staticmethod
    def defaults_yaml() -> str:
        """Every key at its default, as a YAML file with each key's unit and meaning as a comment."""
        lines = ["# memnav settings at their defaults. Units: metres, seconds, radians; log-odds for the grid.",
                 "# Give a file with just the keys you change to MemnavConfig.from_yaml or `memnav run --config`."]
        for section, keys in _SETTINGS.items():
            lines.append(f"{section}:")
            for s in keys:
                value = yaml.safe_dump(s.default, default_flow_style=True).strip().removesuffix("...").strip()
                unit = f"[{s.unit}] " if s.unit else ""
                lines.append(f"  {s.key}: {value}  # {unit}{s.doc}")
        return "\n".join(lines) + "\n"

    def to_dict(self) -> dict:
        return {name: getattr(self, name).to_dict() for name in _SECTION_CLASSES}

    def to_yaml(self, path: str | Path) -> None:
        Path(path).write_text(yaml.dump(self.to_dict(), Dumper=_YAML_DUMPER, sort_keys=False))


def _split_key(name: str) -> tuple[str, str]:
    section, _, key = name.partition(".")
    _check_section(section, {})
    known = [s.key for s in _SETTINGS[section]]
    if key not in known:
        hint = difflib.get_close_matches(key, known, n=1)
        raise ConfigError(f"unknown key '{name}'" + (f"; did you mean '{section}.{hint[0]}'?" if hint else ""))
    return section, key


def _check_section(section: str, values: Any) -> None:
    if section not in _SECTION_CLASSES:
        hint = difflib.get_close_matches(str(section), _SECTION_CLASSES, n=1)  # a YAML key can be a number
        raise ConfigError(f"unknown section '{section}'" + (f"; did you mean '{hint[0]}'?" if hint else ""))
    if values is not None and not isinstance(values, Mapping):
        raise ConfigError(f"section '{section}' must be a mapping, got {type(values).__name__}")


def describe() -> str:
    """A table of every key: default, unit, allowed values and meaning."""
    rows = ["| key | default | unit | allowed | meaning |", "|---|---|---|---|---|"]
    for s in settings():
        allowed = (s.allowed() + (f"; {s.rule}" if s.rule else "")).replace("|", "\\|")
        default = "null" if s.default is None else str(s.default).lower() if isinstance(s.default, bool) else s.default
        rows.append(f"| {s.name} | {default} | {s.unit} | {allowed} | {s.doc} |")
    return "\n".join(rows)
