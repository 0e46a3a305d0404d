"""memnav.Navigator: the one object a robot program scripts against.

It owns the pipeline of the C++ core: the people perception (``memnav.perception``: LiDAR
branch, camera masks, cross-checks, tracker), the occupancy grid (memory), the scene
extractor, the distance fields, the route planner and the local controller
(``control.controller``: the MCBF-QP, or a baseline of the paper's Table I; all follow
``memnav.controllers.LocalController``). Images are
segmented when they arrive (``update_images``); perception and mapping run at the scan
rate (``update_scan``), with the latest masks while they are recent
(``perception.image_timeout``) and on the LiDAR alone otherwise; control runs at its own,
faster rate (``control``) on the latest scan's view. The route over the remembered grid is replanned at scans
(``route.replan_period``) and whenever the goal changes; the controller steers to its
waypoint.

Example::

    nav = memnav.Navigator(memnav.MemnavConfig.from_yaml("robot.yaml"),
                           segmenter=UltralyticsSegmenter(weights="/models/yolo11n-seg.pt"))
    nav.update_images(rgb_images, cameras, stamp, lidar_pose_4x4)   # one per camera: PinholeCamera
    nav.update_scan(points_xyz, lidar_pose_4x4, stamp)     # sensor frame [m], sensor -> world
    cmd = nav.control((x, y, yaw), (v, omega), goal_xy, stamp)
    cmd.v, cmd.omega, cmd.outcome, cmd.solver_status, cmd.stage

With ``perception.mode: external`` the people come from your own tracker instead:
``nav.update_tracks(tracks, stamp)`` before each scan.
"""

from __future__ import annotations

import dataclasses
import logging
import time
from dataclasses import dataclass, field

import numpy as np

from . import _core
from .condition_log import ConditionLog
from .config import MemnavConfig
from .controllers import ControlStep, SensorView, make_controller
from .field import FieldSet
from .geometry import as_points_xyz, as_pose_matrix, as_tracks
from .mapping import OccupancyGrid
from .perception import PeoplePerception
from .pose_check import PoseCheck
from .scene import SceneExtractor
from .sweep import Sweep, deskewed, point_lags

__all__ = ["Navigator", "NavCommand", "ScanUpdate", "ImageUpdate", "as_pinhole_cameras"]

_log = logging.getLogger(__name__)
# [s] a view exactly control.sensor_timeout old is still recent, whatever the rounding of
# stamps summed from periods
_STAMP_TOLERANCE = 1e-9
# [s] of fallback commands in a row (no command met the safety rows) before the log says so:
# single infeasible steps among people are common and would drown it
_FALLBACK_SAID_AFTER = 1.0
_FALLBACKS = (_core.ControlOutcome.LEAST_VIOLATION, _core.ControlOutcome.EVASIVE, _core.ControlOutcome.BRAKING)


@dataclass
class NavCommand:
    """One control step's answer: v [m/s], omega [rad/s], what the controller decided
    (``outcome``: NOMINAL, CONSTRAINED, LEAST_VIOLATION, EVASIVE or BRAKING, see
    :class:`memnav.control.Controller`), what its solver achieved (``solver_status``:
    SOLVED, SOLVED_INACCURATE, PRIMAL_INFEASIBLE or MAX_ITERATIONS; None for a controller
    that solves no optimisation), the MCBF stage (None for a controller without stages),
    whether a temporary target steered the step, and the controller's own record as
    ``diagnostics`` (the MCBF's ``ControlOutput``); ``step_ms`` is the wall time of the
    whole ``control`` call [ms]; ``waypoint`` the point on the route the controller steered
    to (x, y) [m] (the goal itself with ``route.enabled: false``). ``fault`` says why the
    navigator braked without asking the controller (its view of the world is older than
    ``control.sensor_timeout``; ``outcome`` BRAKING, no solver status, stage or
    diagnostics), or why it held the controller's speed down (the last scan's pose is
    untrusted, ``control.untrusted_pose_speed``), and is None on every other step."""

    v: float
    omega: float
    outcome: _core.ControlOutcome
    solver_status: _core.QpStatus | None
    stage: _core.Stage | None
    temporary_goal: bool
    diagnostics: object
    step_ms: float
    waypoint: np.ndarray | None = None
    fault: str | None = None

    @classmethod
    def of(cls, step: ControlStep, step_ms: float, waypoint: np.ndarray) -> "NavCommand":
        return cls(step.v, step.omega, step.outcome, step.solver_status, step.stage, step.temporary_goal,
                   step.diagnostics, step_ms, waypoint)


@dataclass
class ScanUpdate:
    """What one scan did: grid statistics, scene sets, fields (fitted / reused), time [ms],
    the route when this scan replanned it, the perception that ran ("fusion", "lidar" or
    "external") and its time [ms], and the people tracks in use. A scan whose pose was
    untrusted changed nothing: no grid statistics, no sets or fields, and
    ``untrusted_pose`` says why."""

    grid: object
    environment_sets: int
    dynamic_sets: int
    fitted: int
    reused: int
    ms: float
    route: _core.Route | None = None
    perception: str = "external"
    perception_ms: float = 0.0
    tracks: list = field(default_factory=list)
    untrusted_pose: str | None = None  # why the scan was kept out of the memory (memnav.pose_check); None: integrated


@dataclass
class ImageUpdate:
    """What one set of images gave: the masks (``memnav.vision.Mask``) and the segmenter's
    wall time [ms]."""

    masks: list
    ms: float


def as_pinhole_cameras(cameras) -> list:
    """``_core.PinholeCamera`` objects from PinholeCameras or (K 3 x 3, width, height,
    camera_to_sensor 4 x 4) tuples; the LiDAR is the sensor frame."""
    out = []
    for k, cam in enumerate(cameras):
        if isinstance(cam, _core.PinholeCamera):
            out.append(cam)
            continue
        try:
            K, width, height, camera_to_sensor = cam
        except (TypeError, ValueError):
            raise TypeError(f"camera {k} must be a memnav PinholeCamera or (K, width, height, camera_to_sensor)") from None
        out.append(_core.PinholeCamera(np.asarray(K, dtype=float), int(width), int(height),
                                       np.asarray(camera_to_sensor, dtype=float)))
    return out


class Navigator:
    """``segmenter``: any ``memnav.vision.Segmenter``, needed for ``update_images``; without
    one, ``perception.segmenter_weights`` (when set, in fusion mode) builds an
    ``UltralyticsSegmenter``."""

    def __init__(self, config: MemnavConfig | None = None, segmenter=None):
        self.config = config if config is not None else MemnavConfig()
        p = self.config.perception
        if segmenter is None and p.mode == "fusion" and p.segmenter_weights:
            from .vision.ultralytics_segmenter import UltralyticsSegmenter

            segmenter = UltralyticsSegmenter(weights=p.segmenter_weights, classes=[p.person_class],
                                             conf=p.segmenter_conf, device=p.segmenter_device, imgsz=p.segmenter_imgsz)
        self.segmenter = segmenter
        self.reset()

    def reset(self) -> None:
        """A new episode in a new place: a fresh people perception (tracks and masks), grid,
        scene extractor, local controller and route planner; no scene, fields, tracks, route
        goal or position. The configuration and the segmenter stay."""
        self._start_memory()
        self._pose_check = PoseCheck(self.config)
        self._untrusted_pose: str | None = None  # why the last scan's pose is untrusted, or None
        self._observed = False                 # the controller has seen a scan
        self._position: np.ndarray | None = None    # (x, y) [m] at the last control call
        self._scan_stamp = -np.inf             # [s] of the last scan integrated
        self._scan_seen_stamp = -np.inf        # [s] of the last scan, integrated or not
        self._control_stamp = -np.inf          # [s] of the last control call
        self._fallback_since: float | None = None  # [s] the fallback commands in a row began
        self._conditions = ConditionLog(_log)  # what is said once when it begins and ends

    def _start_memory(self) -> None:
        """What the navigator builds in the world frame, new: the people perception (tracks
        and masks), grid, scene extractor, local controller and route planner; no scene,
        fields, tracks or route."""
        self.perception = PeoplePerception(self.config.perception) if self.config.perception.mode != "external" \
            else None
        self.grid = OccupancyGrid(self.config.grid)
        self.extractor = SceneExtractor(self.config.scene, self.config.robot)
        self.controller = make_controller(self.config)
        route = self.config.route
        self.route_planner = _core.RoutePlanner(route.to_core(self.config.robot)) if route.enabled else None
        self.scene = None
        self.fields: FieldSet | None = None    # None too while the controller uses no fields
        self._tracks: list = []                # _core.Track in use, world frame
        self._tracks_stamp = -np.inf           # [s] when they were estimated
        self._route_goal: np.ndarray | None = None  # (x, y) [m] the route was last planned to
        self._route_stamp = -np.inf            # [s] of that plan

    def update_tracks(self, tracks, stamp: float) -> None:
        """The people (``memnav.Track`` or (id, (x, y), (vx, vy), radius) tuples, world
        frame) as estimated at ``stamp`` [s], from a tracker of your own: only with
        ``perception.mode: external``. Once tracks have come, give them at least every
        ``control.sensor_timeout`` (an empty list when no one is there): older tracks make
        ``control`` brake, as a tracker that stopped would leave the robot blind to people.
        Raises ValueError for a stamp that is not finite or older than the last tracks'."""
        if self.perception is not None:
            raise RuntimeError(f"perception.mode is '{self.config.perception.mode}': the navigator tracks the people "
                               f"itself; set perception.mode: external to give it tracks")
        stamp = _stamp("update_tracks", stamp, self._tracks_stamp, "the last tracks'", repeat_ok=True)
        self._tracks = self._nearest(as_tracks(tracks))
        self._tracks_stamp = stamp

    def _nearest(self, tracks: list) -> list:
        """At most ``perception.max_tracks`` of ``tracks``: the nearest to where the robot
        last was (the first ones before it has been anywhere)."""
        cap = self.config.perception.max_tracks
        self._conditions.update("too many tracks", len(tracks) > cap,
                                f"{len(tracks)} tracks: only the {cap} nearest are used (perception.max_tracks)",
                                f"no more than {cap} tracks again")
        if len(tracks) <= cap:
            return tracks
        if self._position is None:
            return tracks[:cap]
        far = np.array([np.hypot(*(t.position - self._position)) for t in tracks])
        return [tracks[i] for i in np.sort(np.argpartition(far, cap - 1)[:cap])]

    def update_images(self, images, cameras, stamp: float, sensor_pose=None) -> ImageUpdate:
        """Segments one image per camera taken at ``stamp`` [s] and hands the masks to the
        people perception for the next scans (with ``perception.mode: external`` they are
        only returned). ``cameras[k]`` (``as_pinhole_cameras``) is the camera of
        ``images[k]``, its pose given in the LiDAR frame. ``sensor_pose``: the LiDAR's 4 x 4
        pose in the world when the images were taken; with it, a later scan is projected
        into the cameras where they were, not where they are (the robot may have turned
        since). Raises RuntimeError without a segmenter and ValueError for a count mismatch
        or a stamp that is not finite or older than the last images'."""
        stamp = _stamp("update_images", stamp, -np.inf, "")
        if self.segmenter is None:
            raise RuntimeError("Navigator.update_images() needs a segmenter: Navigator(config, segmenter=...)")
        cameras = as_pinhole_cameras(cameras)
        if len(cameras) != len(images):
            raise ValueError(f"{len(images)} images but {len(cameras)} cameras")
        if self.perception is not None:
            self.perception.check_images_stamp(stamp)
        t0 = time.perf_counter()
        masks = self.segmenter.segment(images)
        ms = (time.perf_counter() - t0) * 1e3
        if self.perception is not None:
            self.perception.set_masks(masks, cameras, stamp, sensor_pose)
        return ImageUpdate(masks, ms)

    @property
    def perception_mode(self) -> str:
        """The perception the last scan ran: "fusion", "lidar" (configured, or the fallback
        while images are missing) or "external"."""
        return self.perception.mode if self.perception is not None else "external"

    @property
    def tracks(self) -> list:
        """The people in use (``memnav.Track``, world frame) as of ``tracks_stamp``."""
        return list(self._tracks)

    @property
    def tracks_stamp(self) -> float:
        """When the tracks in use were estimated [s]."""
        return self._tracks_stamp

    def _tracks_at(self, stamp: float) -> list:
        """The tracks moved along their velocities to ``stamp`` [s]; none when they are older
        than ``control.sensor_timeout`` (a tracker that stopped: ``control`` brakes then),
        rather than people guessed ever farther along their last velocities."""
        dt = stamp - self._tracks_stamp
        if dt > self.config.control.sensor_timeout + _STAMP_TOLERANCE:
            return []
        return [_core.Track(t.id, t.position + dt * t.velocity, t.velocity, t.radius) for t in self._tracks]

    def update_scan(self, points_xyz, sensor_pose, stamp: float, sweep: Sweep | None = None,
                    pose_ok: bool = True) -> ScanUpdate:
        """Integrates one scan ((N, 3) in the sensor frame [m]; ``sensor_pose`` a 4 x 4
        sensor-to-world transform) taken at ``stamp`` [s], then rebuilds the scene and the
        fields around the sensor. Tracks are moved to ``stamp`` first. With a ``sweep``
        (``memnav.sweep.Sweep``) each point is in the sensor frame of its own stamp, and is
        de-skewed into the frame of ``sensor_pose`` first; a sector no ray of the sweep
        covered (the robot turned against the spin) then clears nothing. The people
        perception gets each point's lag too (a person walking through the sweep's seam),
        and the memory integrates the tracked people's returns moved along their tracks to
        ``stamp``. A scan whose pose
        is untrusted (``pose_ok`` False, or a jump: ``memnav.pose_check``) changes nothing
        but the speed allowed (``control.untrusted_pose_speed``) and says why in
        ``untrusted_pose``; the first scan of a jump that held restarts the memory in the new
        frame. Raises ValueError, with the navigator unchanged, for a stamp that is not
        finite or not after the last scan's."""
        t0 = time.perf_counter()
        pose = as_pose_matrix(sensor_pose)
        reach = self.grid.core.reach()
        if not np.all(np.abs(pose[:2, 3]) <= reach):
            raise ValueError(f"Navigator.update_scan: the sensor at {pose[:2, 3].tolist()} m is beyond the grid's "
                             f"reach of +-{reach:.3g} m from its origin: is the pose right?")
        points = as_points_xyz(points_xyz, "points_xyz")
        stamp = _stamp("update_scan", stamp, self._scan_seen_stamp, "the last scan's", repeat_ok=False)
        self._scan_seen_stamp = stamp
        if not self._pose_trusted(pose, stamp, bool(pose_ok)):
            return ScanUpdate(None, 0, 0, 0, 0, (time.perf_counter() - t0) * 1e3, None, self.perception_mode, 0.0,
                              self._tracks_at(stamp), self._untrusted_pose)
        if sweep is not None:
            points = deskewed(points, pose, stamp, sweep)
        perception_ms = 0.0
        remembered = points
        if self.perception is not None:
            self._tracks = self.perception.update(points, pose, stamp, None if sweep is None else point_lags(stamp, sweep))
            if sweep is not None:
                # The tracked people's returns moved to the stamp, where their tracks are: the
                # vacate reset finds them inside the discs.
                remembered = self.perception.core.points_at_stamp
            self._tracks_stamp = stamp
            perception_ms = (time.perf_counter() - t0) * 1e3
        tracks = self._tracks_at(stamp)
        stats = self.grid.integrate(remembered, pose, tracks=tracks, empty_beams_clear=sweep is None)
        self._conditions.update("blinded", stats.scan.blinded,
                                "the LiDAR is blinded (something covers it): its beams without a return clear nothing",
                                "the LiDAR sees again")
        if self.controller.uses_fields:
            self.scene = self.extractor.extract(self.grid, pose[:2, 3], tracks)
            self.fields = FieldSet.from_scene(self.scene, tracks, self.config.fields, previous=self.fields)
        self.controller.observe(SensorView(stamp, pose, self._obstacle_points(points, pose), self.grid, tracks,
                                           self.fields))
        self._observed = True
        self._scan_stamp = stamp
        start = self._position if self._position is not None else pose[:2, 3]
        route = self._replan_if_due(start, self._route_goal, stamp, at_scan=True)
        fitted, reused = (self.fields.core.stats.fitted, self.fields.core.stats.reused) if self.fields else (0, 0)
        sets = (len(self.scene.environment), len(self.scene.dynamic)) if self.scene is not None else (0, 0)
        return ScanUpdate(stats, *sets, fitted, reused, (time.perf_counter() - t0) * 1e3, route,
                          self.perception_mode, perception_ms, tracks)

    def _pose_trusted(self, pose: np.ndarray, stamp: float, pose_ok: bool) -> bool:
        """Whether the scan at ``pose`` may be integrated (``memnav.pose_check``); logs when
        the pose becomes untrusted and when it is trusted again, and restarts the memory
        for a new frame."""
        verdict = self._pose_check.judge(pose, stamp, pose_ok)
        self._untrusted_pose = verdict.reason
        self._conditions.update("pose", not verdict.trusted, f"scans are kept out of the memory and the speed is held "
                                f"to {self.config.control.untrusted_pose_speed:g} m/s: {verdict.reason}",
                                "the pose is trusted again")
        if verdict.new_frame:
            _log.warning("the pose jumped and held there: the memory starts again in the new frame")
            self._start_memory()
        return verdict.trusted

    def _obstacle_points(self, points: np.ndarray, pose: np.ndarray) -> np.ndarray:
        """The scan's returns within the grid's height band, (M, 2) world frame [m]."""
        world = points @ pose[:3, :3].T + pose[:3, 3]
        band = (world[:, 2] >= self.config.grid.z_min) & (world[:, 2] <= self.config.grid.z_max)
        return np.ascontiguousarray(world[band, :2])

    def _replan_if_due(self, start, goal, stamp: float, at_scan: bool) -> _core.Route | None:
        """The one place the route is planned, from ``start`` to ``goal`` (x, y) [m] at
        ``stamp`` [s], over the grid with the tracks moved to ``stamp``. A scan (``at_scan``)
        replans once ``route.replan_period`` [s] has passed since the last plan; a control
        call plans at once for a goal other than the last one planned to. A route found goes
        to the controller (``follow``). Returns the new route, or None when no plan was due (or there is no goal, or no planner)."""
        if self.route_planner is None or goal is None:
            return None
        if at_scan:
            due = stamp - self._route_stamp >= self.config.route.replan_period
        else:
            due = self._route_goal is None or not np.array_equal(goal, self._route_goal)
        if not due:
            return None
        goal = np.array(goal, dtype=float)
        # A plan refused (a goal beyond route.max_extent) keeps the last goal and its route.
        route = self.route_planner.plan(self.grid.core, np.asarray(start, dtype=float), goal, self._tracks_at(stamp))
        self._route_goal, self._route_stamp = goal, stamp
        if route.found:  # as Nav2's controller keeps its path when the planner fails
            self.controller.follow(np.asarray(route.path, dtype=float).reshape(-1, 2))
        self._conditions.update("no route", not route.found,
                                f"no route to the goal {goal.tolist()}: the controller keeps the last route found",
                                "a route to the goal again")
        return route

    @property
    def route(self) -> _core.Route | None:
        """The last route planned (``found``, ``path`` (K, 2) [m], ``length`` [m], ``plan_ms``),
        or None before the first plan or with ``route.enabled: false``."""
        return self.route_planner.route if self.route_planner is not None and self._route_goal is not None else None

    def control(self, pose, velocity, goal, stamp: float) -> NavCommand:
        """The command for the robot at ``pose`` (x [m], y [m], yaw [rad]) that applied
        ``velocity`` (v [m/s], omega [rad/s]) during the last period, toward ``goal``
        (x, y) [m], at ``stamp`` [s]. Raises RuntimeError before the first scan, and
        ValueError, with the navigator unchanged, for values that are not finite or a stamp
        before the last call's. While the view is stale (no scan, or in external mode no
        tracks, for longer than ``control.sensor_timeout``) the command brakes to a stop at
        the robot's deceleration limits, and its ``fault`` says why; in external mode the
        tracks count once the first have come."""
        if not self._observed:
            raise RuntimeError("Navigator.control() before the first update_scan(): there is nothing to steer by")
        t0 = time.perf_counter()
        # Checked before anything is kept: a bad call leaves the navigator as it was.
        pose = _finite(pose, 3, "pose", "(x [m], y [m], yaw [rad])")
        velocity = _finite(velocity, 2, "velocity", "(v [m/s], omega [rad/s])")
        goal = _finite(goal, 2, "goal", "(x [m], y [m])")
        stamp = _stamp("control", stamp, self._control_stamp, "the last call's", repeat_ok=True)
        if (fault := self._stale_view(stamp)) is not None:
            self._control_stamp = stamp
            return self._brake(velocity, fault, t0)
        target = goal
        if self.route_planner is not None:
            self._replan_if_due(pose[:2], goal, stamp, at_scan=False)  # raises for a goal beyond route.max_extent
            target = self.route_planner.waypoint(pose[:2], goal)
        step = self.controller.step(pose, velocity, target, stamp)
        self._position, self._control_stamp = pose[:2].copy(), stamp
        self._note_fallback(step.outcome, stamp)
        command = NavCommand.of(step, (time.perf_counter() - t0) * 1e3, np.asarray(target))
        return self._held_to_untrusted_speed(command, velocity) if self._untrusted_pose else command

    def _held_to_untrusted_speed(self, command: NavCommand, velocity: np.ndarray) -> NavCommand:
        """``command`` with its speed held to ``control.untrusted_pose_speed``, reached from
        ``velocity`` at the deceleration limit; its ``fault`` says why."""
        cap = self.config.control.untrusted_pose_speed
        robot = self.config.robot
        change = robot.accel_max * self.config.control.dt
        # Within the velocity limits too: a given velocity beyond them (the fuzzer's -1.2 m/s
        # against v_min -1) would otherwise carry the command past them.
        v = float(np.clip(np.clip(np.clip(command.v, -cap, cap), velocity[0] - change, velocity[0] + change),
                          robot.v_min, robot.v_max))
        return dataclasses.replace(command, v=v, fault=f"speed held to {cap:g} m/s: {self._untrusted_pose}")

    def _note_fallback(self, outcome, stamp: float) -> None:
        """Says once when the controller has had no command that meets the safety rows for
        ``_FALLBACK_SAID_AFTER`` in a row, and once when it has one again."""
        if outcome not in _FALLBACKS:
            self._fallback_since = None
        elif self._fallback_since is None:
            self._fallback_since = stamp
        lasted = stamp - self._fallback_since if self._fallback_since is not None else 0.0
        on = lasted >= _FALLBACK_SAID_AFTER - _STAMP_TOLERANCE
        # Worded only when said: this runs at every control call.
        began = f"no command has met the safety rows for {lasted:.1f} s: the robot drives the " \
                f"{str(outcome).split('.')[-1].lower()} command" if on else ""
        self._conditions.update("fallback", on, began, "a command meets the safety rows again")

    def _stale_view(self, stamp: float) -> str | None:
        """Why the view at ``stamp`` [s] is too old to drive by, or None; logs the change
        once, not at every call."""
        timeout = self.config.control.sensor_timeout + _STAMP_TOLERANCE
        fault = None
        if stamp - self._scan_stamp > timeout:
            fault = f"no scan for {stamp - self._scan_stamp:.2f} s (control.sensor_timeout {timeout:.3g} s)"
        elif self.perception is None and np.isfinite(self._tracks_stamp) and stamp - self._tracks_stamp > timeout:
            fault = (f"no tracks for {stamp - self._tracks_stamp:.2f} s (control.sensor_timeout {timeout:.3g} s; "
                     "perception.mode external: give update_tracks at least this often)")
        self._conditions.update("stale", fault is not None, f"braking to a stop: {fault}",
                                "the view is recent again: driving on")
        return fault

    def _brake(self, velocity: np.ndarray, fault: str, t0: float) -> NavCommand:
        """The command that brakes from ``velocity`` (v, omega) to a stop at the robot's
        deceleration limits."""
        limits = self.config.robot.to_core_limits()
        stop = _core.braking_command(limits, _core.Command(*velocity), self.config.control.dt)
        return NavCommand(stop.v, stop.omega, _core.ControlOutcome.BRAKING, None, None, False, None,
                          (time.perf_counter() - t0) * 1e3, None, fault)


def _stamp(method: str, stamp, last: float, last_name: str, repeat_ok: bool = True) -> float:
    """``stamp`` [s] as a float, or ValueError when it is not finite or goes back before
    ``last`` (or repeats it, unless ``repeat_ok``)."""
    try:
        value = float(stamp)
    except (TypeError, ValueError):
        value = float("nan")
    if not np.isfinite(value):
        raise ValueError(f"Navigator.{method}: stamp must be a finite time [s], got {stamp!r}")
    if value < last or (value == last and not repeat_ok):
        raise ValueError(f"Navigator.{method}: stamp {value!r} s is not after {last_name} ({last!r} s): time must "
                         "go forward")
    return value


def _finite(values, size: int, name: str, meaning: str) -> np.ndarray:
    """``values`` as a float array of ``size`` finite numbers, or ValueError naming them."""
    try:
        out = np.asarray(values, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        out = np.full(0, np.nan)
    if out.size != size or not np.all(np.isfinite(out)):
        raise ValueError(f"Navigator.control: {name} must be {size} finite number{'s' if size > 1 else ''} "
                         f"{meaning}, got {values!r}")
    return out
