"""The closed-loop runner: a robot with no map drives a scenario among walking people.

Each control period (20 Hz by default) the people move along their routes (or as the
scenario's crowd moves them, ``memnav.sim.people.people_of``), the navigator
computes a command from its current fields, and the robot (a unicycle held to its velocity
and acceleration limits) moves. At the sensor rate (10 Hz) the LiDAR scans the true world
and the navigator integrates the scan. The people reach it by one of three perceptions:
``fusion`` (the default: the four cameras render, ``SimSegmenter`` passes their noisy
masks, and the navigator's own LiDAR-camera perception tracks the people), ``lidar`` (the
same without cameras) or ``sim-truth`` (ground-truth tracks, with optional noise and
delay). With the navigator's own perception, every scan is scored against the truth
(``DetectionScore``). The grid, the scene and the fields come from the LiDAR alone.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from tqdm import tqdm

from .. import _core
from ..config import ConfigError, MemnavConfig
from ..eval.detection_score import DetectionScore
from ..eval.ghost_cells import GhostCells
from ..eval.metrics import episode_metrics
from ..eval.perception_variants import PerceptionVariants
from .methods import method_config
from ..geometry import pose_matrix
from ..navigator import Navigator
from ..sweep import Sweep, deskewed, point_lags
from ..vision.sim_segmenter import SimSegmenter
from .cameras import CameraRig
from .localisation import localisation_for
from .people import people_of
from .world import SimWorld

__all__ = ["Episode", "run_episode", "PERCEPTIONS"]

PERCEPTIONS = ("fusion", "lidar", "sim-truth")


@dataclass
class Episode:
    """Records of one run (true quantities, world frame, SI units) and its metrics."""

    world: str
    scenario: str
    method: str
    seed: int
    dt: float
    goal: np.ndarray
    states: np.ndarray           # (K, 3) x, y, yaw
    commands: np.ndarray         # (K, 2) v, omega
    stages: list                 # K of _core.Stage
    outcomes: list               # K of _core.ControlOutcome, what the controller decided
    solver_statuses: list        # K of _core.QpStatus, what the solver achieved on the step's QP
    temporary_goal: np.ndarray   # (K,) bool
    step_ms: np.ndarray          # (K,) control call [ms]
    scan_ms: np.ndarray          # per scan [ms]
    people_xy: np.ndarray        # (K, P, 2)
    people_radius: np.ndarray    # (P,)
    clearance: np.ndarray        # (K,) robot disc to static geometry [m]
    metrics: dict
    navigator: Navigator = field(repr=False)
    frames: list = field(default_factory=list, repr=False)  # snapshots for the animation
    camera_snapshot: list | None = field(default=None, repr=False)  # CameraFrames when the most people were seen


def _config_for(method: str, perception: str, config: MemnavConfig) -> MemnavConfig:
    if perception not in PERCEPTIONS:
        raise ValueError(f"unknown perception '{perception}' (known: {', '.join(PERCEPTIONS)})")
    return method_config(method, config).replace("perception.mode",
                                                 "external" if perception == "sim-truth" else perception)


def _visible_people(scan, ids: list, centres: list, cfg: MemnavConfig, position: np.ndarray) -> np.ndarray:
    """Which people (``ids`` at ``centres``) the LiDAR returned band points from within
    the perception range."""
    p = cfg.perception
    kind, obj = np.asarray(scan.kind), np.asarray(scan.object)
    z = scan.points[:, 2] + cfg.sim.lidar_height
    person = (kind == int(_core.HitKind.PERSON)) & (z >= p.z_min) & (z <= p.z_max)
    return np.array([np.linalg.norm(c - position) <= p.max_range and
                     np.count_nonzero(person & (obj == i)) >= p.min_cluster_cells for i, c in zip(ids, centres)],
                    dtype=bool)


def _world_hits(scan, position: np.ndarray, yaw: float) -> np.ndarray:
    """The scan's returns off the floor, (M, 2) in the world frame [m], for the animation
    (rays that returned nothing left out)."""
    c, s = math.cos(yaw), math.sin(yaw)
    p = scan.points
    kind = np.asarray(scan.kind)
    return np.stack([position[0] + c * p[:, 0] - s * p[:, 1], position[1] + s * p[:, 0] + c * p[:, 1]], 1)[
        (kind != int(_core.HitKind.FLOOR)) & (kind != int(_core.HitKind.NOTHING))]


def _median_p99(ms: list) -> dict:
    return {"median": float(np.median(ms)) if ms else None, "p99": float(np.percentile(ms, 99)) if ms else None}


def _pose_error(errors: list) -> dict:
    """Median, p99 and largest position error of the navigator's pose [m]."""
    e = np.asarray(errors) if errors else np.zeros(1)
    return {"median_m": float(np.median(e)), "p99_m": float(np.percentile(e, 99)), "max_m": float(e.max())}


def _check_start_and_goal(world: SimWorld, sc, cfg: MemnavConfig) -> None:
    """Raises ValueError when the scenario's start or goal is nearer an obstacle than the
    robot radius."""
    radius = cfg.robot.radius
    for name, xy in (("start", sc.start[:2]), ("goal", sc.goal)):
        c = world.clearance(xy, cfg.robot.height)
        if c < radius:
            raise ValueError(f"scenario '{sc.id}': the {name} ({xy[0]:.2f}, {xy[1]:.2f}) is {c:.2f} m from an "
                             f"obstacle, less than the robot radius {radius} m")


@dataclass
class _Records:
    """What an episode records as it runs: per control step (states and truth before the
    step, then the command), per scan, and the snapshots."""

    states: list = field(default_factory=list)      # (x, y, yaw) true
    people: list = field(default_factory=list)      # P true centres (x, y)
    clearance: list = field(default_factory=list)   # robot disc to static geometry [m]
    pose_error: list = field(default_factory=list)  # the navigator's position estimate to the truth [m]
    commands: list = field(default_factory=list)    # (v, omega) applied
    stages: list = field(default_factory=list)
    outcomes: list = field(default_factory=list)         # ControlOutcome per step
    solver_statuses: list = field(default_factory=list)  # QpStatus per step
    temporary: list = field(default_factory=list)   # a temporary goal steered the step
    step_ms: list = field(default_factory=list)     # the navigator's control call [ms]
    scan_ms: list = field(default_factory=list)     # the navigator's scan update [ms]
    plan_ms: list = field(default_factory=list)     # route plans [ms]
    perception_ms: list = field(default_factory=list)
    fallback_scans: int = 0                         # fusion scans that ran on the LiDAR alone
    frames: list = field(default_factory=list)      # snapshots for the animation
    last_hits: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))  # the last scan's, world frame
    ghost_cells: list = field(default_factory=list)  # the grid's ghost cells, once a second
    camera_snapshot: list | None = None             # the CameraFrames that saw the most people
    camera_seen: int = -1                           # how many people they saw


def control_steps_per_scan(cfg: MemnavConfig) -> int:
    """How many control periods one scan period spans; ConfigError where the simulator
    could not keep to its settings: scans come on control steps, and often enough (with
    the tracks' delay) for the navigator to drive (``control.sensor_timeout``)."""
    per_scan = 1.0 / (cfg.sim.sensor_rate * cfg.control.dt)
    if per_scan < 1.0 - 1e-9 or abs(per_scan - round(per_scan)) > 1e-6:
        raise ConfigError(f"sim.sensor_rate ({cfg.sim.sensor_rate:g} Hz) must divide the control rate "
                          f"(1 / control.dt = {1.0 / cfg.control.dt:g} Hz): the simulator scans on control steps")
    oldest = 1.0 / cfg.sim.sensor_rate + cfg.sim.track_delay
    if oldest >= cfg.control.sensor_timeout:
        raise ConfigError(f"the scan period (1 / sim.sensor_rate) plus sim.track_delay ({oldest:g} s) must be shorter "
                          f"than control.sensor_timeout ({cfg.control.sensor_timeout:g} s), or the navigator brakes "
                          "between the simulator's scans")
    return int(round(per_scan))


class _EpisodeRun:
    """One episode in progress: the simulated robot, people, LiDAR and cameras, the
    navigator under test, and the records. ``step(k)`` runs control period k."""

    def __init__(self, world: SimWorld, sc, method: str, seed: int, cfg: MemnavConfig, people: bool,
                 frame_every: float | None, cameras: CameraRig | None, perception: str,
                 variants: PerceptionVariants | None = None, navigator: Navigator | None = None):
        self.world, self.sc, self.method, self.seed, self.cfg = world, sc, method, int(seed), cfg
        self.perception, self.cameras, self.variants = perception, cameras, variants
        sim = cfg.sim
        self.dt = cfg.control.dt
        self.scan_every = control_steps_per_scan(cfg)
        self.steps = int(math.ceil(sim.timeout / self.dt))
        self.delay_steps = int(round(sim.track_delay / self.dt))
        self.frame_steps = max(1, int(round(frame_every / self.dt))) if frame_every else 0
        self.rng = np.random.default_rng(seed)  # localisation, track and camera noise
        self.localisation = localisation_for(cfg, seed, sc.start, self.rng)
        self.lidar_rng = _core.Rng(int(seed) * 7919 + 17)
        self.lidar = _core.Lidar(sim.lidar_config())
        self.walkers = people_of(sc, seed, people, sim.person_walk_config(), cfg.robot.radius, self.dt)
        self.nav = _navigator_for(cfg, perception, navigator)
        self.pinholes = cameras.pinhole_cameras(sim.lidar_height) if cameras is not None else []
        self.score = DetectionScore()
        self.limits = cfg.robot.to_core_limits()
        self.goal = np.asarray(sc.goal, dtype=float)
        self.state = _core.UnicycleState(*sc.start)
        self.last = _core.Command(0.0, 0.0)
        self.track_history: list = []  # (stamp, true tracks) as far back as the delay reaches
        self.estimates: list = []      # the poses given to the navigator, back to the last scan
        self.reached = False
        self.stopped_by_contact = False
        self.stopped_by_person = False
        self.rec = _Records()
        self.ghosts = GhostCells(world.geometry, cfg.grid.z_min, cfg.grid.z_max, sim.ghost_cell_distance)
        self.ghost_every = max(1, int(round(sim.sensor_rate)))  # scans between two counts: once a second

    def step(self, k: int) -> bool:
        """Control period k: record the truth; stop (returns False) at a person contact that
        ends the episode, at the goal or at a static contact; else scan when due, ask the
        navigator for a command and move the robot (returns True)."""
        t = k * self.dt
        pos = np.array([self.state.x, self.state.y])
        people_now = [w.state(t) for w in self.walkers]
        self._record_truth(pos, people_now)
        if self.cfg.sim.person_contact_ends_episode and self._touches_a_person(pos, people_now):
            self.stopped_by_person = True  # before the goal, as in CrowdNav: a collision at the goal is one
            return False
        if np.linalg.norm(pos - self.goal) < self.cfg.sim.goal_tolerance:
            self.reached = True
            return False
        if self.cfg.sim.contact_ends_episode and self.rec.clearance[-1] < 0.0:
            self.stopped_by_contact = True
            return False
        est = self.localisation.pose(t, self.state, self.last)
        self.rec.pose_error.append(math.hypot(est[0] - pos[0], est[1] - pos[1]))
        self.estimates.append(est)
        del self.estimates[:-(self.scan_every + 1)]
        if k % self.scan_every == 0:
            self._scan(t, pos, est, people_now)
        cmd = self.nav.control(est, (self.last.v, self.last.omega), self.goal, t)
        applied = self._held_to_limits(cmd)
        self._record_command(cmd, applied)
        if self.frame_steps and k % self.frame_steps == 0:
            self._keep_frame(t, people_now, cmd)
        self.last = applied
        self.state = _core.unicycle_step(self.state, applied, self.dt)
        return True

    def _record_truth(self, pos: np.ndarray, people_now: list) -> None:
        self.rec.states.append((self.state.x, self.state.y, self.state.theta))
        self.rec.people.append([p for p, _ in people_now])
        self.rec.clearance.append(self.world.clearance(pos, self.cfg.robot.height) - self.cfg.robot.radius)

    def _touches_a_person(self, pos: np.ndarray, people_now: list) -> bool:
        return any(np.linalg.norm(p - pos) < w.radius + self.cfg.robot.radius
                   for w, (p, _) in zip(self.walkers, people_now))

    def _scan(self, t: float, pos: np.ndarray, est: tuple, people_now: list) -> None:
        """One sensor period: true tracks or camera images to the navigator, then the LiDAR
        scan, and the perception scored against the truth."""
        sim = self.cfg.sim
        body = sim.person_body_config()
        cylinders = [c for w in self.walkers for c in w.cylinders(t, sim.person_height, body)]
        sensor_pose = pose_matrix(est[0], est[1], sim.lidar_height, est[2])
        if self.perception == "sim-truth":
            self._give_true_tracks(t, people_now)
        if self.cameras is not None:
            self._render_cameras(t, cylinders, sensor_pose)
        scan, sweep = self._lidar_scan(t, pos, cylinders, people_now)
        update = self.nav.update_scan(scan.points, sensor_pose, t, sweep=sweep)
        self.rec.scan_ms.append(update.ms)
        if update.route is not None:
            self.rec.plan_ms.append(update.route.plan_ms)
        if self.perception != "sim-truth":
            self._score_perception(scan, update, pos, people_now, sensor_pose, t, sweep)
        self.rec.last_hits = _world_hits(scan, pos, self.state.theta)
        if (len(self.rec.scan_ms) - 1) % self.ghost_every == 0:
            self._count_ghost_cells()

    def _count_ghost_cells(self) -> None:
        """The grid's ghost cells now, against where the people were over the last
        ``sim.ghost_cell_after`` seconds."""
        recent = self.rec.people[-(int(round(self.cfg.sim.ghost_cell_after / self.dt)) + 1):]
        people = np.asarray(recent, dtype=float).reshape(len(recent), len(self.walkers), 2)
        self.rec.ghost_cells.append(self.ghosts.count(self.nav.grid, people, np.array([w.radius for w in self.walkers])))

    def _lidar_scan(self, t: float, pos: np.ndarray, cylinders: list, people_now: list):
        """The LiDAR's scan at t, and the Sweep the navigator de-skews it with: with
        ``sim.lidar_sweep`` taken over the scan period that ends at t, through the true poses
        of its control steps, with the people moving (none at the first scan, with no
        period behind it); otherwise at one instant (None)."""
        steps = self.scan_every + 1
        if not self.cfg.sim.lidar_sweep or len(self.rec.states) < steps:
            return self.lidar.scan(self.world.geometry, cylinders, pos, self.state.theta, self.lidar_rng), None
        period = self.scan_every * self.dt
        poses = [_core.Pose2(np.array([x, y]), yaw) for x, y, yaw in self.rec.states[-steps:]]
        velocity = {w.id: v for w, (_, v) in zip(self.walkers, people_now)}
        scan = self.lidar.sweep(self.world.geometry, cylinders, [velocity[c.id] for c in cylinders], poses, period,
                                self.lidar_rng)
        x, y, yaw = self.estimates[-steps]
        start_pose = pose_matrix(x, y, self.cfg.sim.lidar_height, yaw)
        return scan, Sweep(t - period + np.asarray(scan.time), start_pose, t - period)

    def _give_true_tracks(self, t: float, people_now: list) -> None:
        """The true people, with ``sim.track_noise`` [m] and ``sim.track_delay`` [s], as the
        navigator's tracks."""
        sim = self.cfg.sim
        tracks = [_core.Track(w.id, p + (self.rng.normal(0.0, sim.track_noise, 2) if sim.track_noise else 0.0), v,
                              w.radius) for w, (p, v) in zip(self.walkers, people_now)]
        self.track_history.append((t, tracks))
        del self.track_history[:-(self.delay_steps // self.scan_every + 1)]
        stamp, delayed = self.track_history[0]
        self.nav.update_tracks(delayed, stamp)

    def _render_cameras(self, t: float, cylinders: list, sensor_pose: np.ndarray) -> None:
        """Renders the rig; the images go to the navigator in fusion, and the set that saw
        the most people is kept."""
        shot = self.cameras.render(self.world, cylinders, self.state.x, self.state.y, self.state.theta, self.rng)
        if self.perception == "fusion":
            update = self.nav.update_images(shot, self.pinholes, t, sensor_pose)
            if self.variants is not None:
                self.variants.set_masks(update.masks, self.pinholes, t, sensor_pose)
        seen = sum(len(f.truth_ids) for f in shot)
        if self.rec.camera_snapshot is None or seen > self.rec.camera_seen:
            self.rec.camera_snapshot, self.rec.camera_seen = shot, seen

    def _score_perception(self, scan, update, pos: np.ndarray, people_now: list, sensor_pose: np.ndarray,
                          t: float, sweep: Sweep | None) -> None:
        self.rec.perception_ms.append(update.perception_ms)
        self.rec.fallback_scans += self.perception == "fusion" and update.perception != "fusion"
        centres = [p for p, _ in people_now]
        velocities = [v for _, v in people_now]
        visible = _visible_people(scan, [w.id for w in self.walkers], centres, self.cfg, pos)
        self.score.add(centres, velocities, visible, self.nav.tracks)
        if self.variants is not None:
            # The points the navigator's perception read: de-skewed, with their lags, when the
            # scan was a sweep.
            points = deskewed(scan.points, sensor_pose, t, sweep) if sweep is not None else scan.points
            lags = point_lags(t, sweep) if sweep is not None else None
            self.variants.update(points, sensor_pose, t, centres, velocities, visible, lags)

    def _held_to_limits(self, cmd) -> _core.Command:
        """The robot's response: the command held to the velocity and acceleration limits."""
        box = _core.admissible_commands(self.limits, self.last, self.dt)
        return _core.Command(min(max(cmd.v, box.v_lo), box.v_hi), min(max(cmd.omega, box.omega_lo), box.omega_hi))

    def _record_command(self, cmd, applied: _core.Command) -> None:
        self.rec.commands.append((applied.v, applied.omega))
        self.rec.stages.append(cmd.stage)
        self.rec.outcomes.append(cmd.outcome)
        self.rec.solver_statuses.append(cmd.solver_status)
        self.rec.temporary.append(cmd.temporary_goal)
        self.rec.step_ms.append(cmd.step_ms)

    def _keep_frame(self, t: float, people_now: list, cmd) -> None:
        route = self.nav.route
        self.rec.frames.append({"t": t, "state": (self.state.x, self.state.y, self.state.theta),
                                "people": [p for p, _ in people_now], "hits": self.rec.last_hits,
                                "fields": self.nav.fields, "stage": cmd.stage,
                                "temporary": np.array(cmd.diagnostics.decision.goal) if cmd.temporary_goal else None,
                                "waypoint": cmd.waypoint, "route": route.path if route is not None else None,
                                "tracks": self.nav.tracks})

    def _metrics(self, states: np.ndarray, people_xy: np.ndarray, people_radius: np.ndarray) -> dict:
        rec, sim = self.rec, self.cfg.sim
        metrics = episode_metrics(reached=self.reached, stopped_by_contact=self.stopped_by_contact,
                                  stopped_by_person=self.stopped_by_person, dt=self.dt,
                                  steps=len(rec.commands), robot_xy=states[:, :2],
                                  people_xy=people_xy, people_radius=people_radius, robot_radius=self.cfg.robot.radius,
                                  clearance=np.asarray(rec.clearance), step_ms=np.asarray(rec.step_ms),
                                  outcomes=rec.outcomes, solver_statuses=rec.solver_statuses,
                                  encounter_radius=sim.encounter_radius,
                                  encounter_hysteresis=sim.encounter_hysteresis)
        ghosts = rec.ghost_cells or [0]
        metrics.update({"world": self.world.name, "scenario": self.sc.id, "method": self.method, "seed": self.seed,
                        "people": len(self.walkers), "ghost_cells": {"max": int(max(ghosts)), "end": int(ghosts[-1])},
                        "scan_ms": _median_p99(rec.scan_ms), "pose_error": _pose_error(rec.pose_error),
                        "route_plan_ms": _median_p99(rec.plan_ms), "perception": self.perception})
        if self.perception != "sim-truth":
            metrics["detection"] = {**self.score.summary(), "perception_ms": _median_p99(rec.perception_ms),
                                    "fallback_scans": int(rec.fallback_scans)}
        if self.variants is not None:
            metrics["detection_variants"] = self.variants.summaries()
        return metrics

    def episode(self) -> Episode:
        """The records and the metrics of the run so far."""
        rec = self.rec
        states = np.asarray(rec.states)
        people_xy = np.asarray(rec.people, dtype=float).reshape(len(states), len(self.walkers), 2)
        people_radius = np.array([w.radius for w in self.walkers])
        return Episode(self.world.name, self.sc.id, self.method, self.seed, self.dt, self.goal, states,
                       np.asarray(rec.commands).reshape(-1, 2), rec.stages, rec.outcomes, rec.solver_statuses,
                       np.asarray(rec.temporary, dtype=bool), np.asarray(rec.step_ms), np.asarray(rec.scan_ms),
                       people_xy, people_radius, np.asarray(rec.clearance),
                       self._metrics(states, people_xy, people_radius), self.nav, rec.frames, rec.camera_snapshot)


def _navigator_for(cfg: MemnavConfig, perception: str, navigator: Navigator | None) -> Navigator:
    """A new navigator for the episode, or ``navigator`` reset for it."""
    if navigator is None:
        segmenter = SimSegmenter(cfg.perception.person_class, cfg.perception.segmenter_conf)
        return Navigator(cfg, segmenter=segmenter if perception == "fusion" else None)
    if navigator.config != cfg:
        raise ValueError("run_episode: the navigator's configuration is not the episode's (its method, perception "
                         "and config)")
    navigator.reset()
    return navigator


def run_episode(world: SimWorld, scenario_id: str, method: str = "memnav", seed: int = 0,
                config: MemnavConfig | None = None, people: bool = True, progress: bool = False,
                frame_every: float | None = None, cameras: CameraRig | None = None,
                perception: str = "fusion", perception_variants: dict | None = None,
                navigator: Navigator | None = None) -> Episode:
    """Runs one scenario to the goal or the timeout (``config.sim.timeout``).

    ``people=False`` removes the humans (the static sanity check); ``frame_every`` [s]
    keeps snapshots (robot, people, LiDAR hits in the world, local fields) for
    the animation. ``perception``: "fusion", "lidar" or "sim-truth" (see the module's
    docstring). The ``cameras`` rig (a default one for fusion) renders at the sensor rate,
    and the frame set that saw the most people is kept. ``perception_variants``
    (``{name: MemnavConfig}``, with ``perception`` "fusion" or "lidar") are other perception
    settings scored on this episode's own scans and masks beside the navigator's, which alone
    steers (``memnav.eval.perception_variants``): ``metrics["detection_variants"]``.
    ``navigator``: one to drive, reset first, instead of a new one (a soak run reuses one; an
    earlier episode's ``Episode.navigator`` with the same method, perception and config).
    Raises ValueError for a start or goal inside an obstacle, for variants with ``sim-truth``,
    and for a navigator whose configuration is not the episode's.
    """
    cfg = _config_for(method, perception, config if config is not None else MemnavConfig())
    if perception == "fusion" and cameras is None:
        cameras = CameraRig(cfg.sim)
    sc = world.scenario(scenario_id)
    _check_start_and_goal(world, sc, cfg)
    if perception_variants and perception == "sim-truth":
        raise ValueError("perception_variants need the navigator's own perception (fusion or lidar), not sim-truth")
    variants = PerceptionVariants(perception_variants) if perception_variants else None
    run = _EpisodeRun(world, sc, method, seed, cfg, people, frame_every, cameras, perception, variants, navigator)
    bar = tqdm(total=run.steps, desc=f"{world.name} {sc.id} {method}", unit="step", disable=not progress, leave=False)
    for k in range(run.steps):
        if not run.step(k):
            break
        bar.update(1)
    bar.close()
    return run.episode()
