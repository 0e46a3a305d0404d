"""The closed-loop runner: a robot with no map drives a scenario among walking people.

Each control period (20 Hz by default) the people move along their routes, the navigator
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
from ..config import MemnavConfig
from ..detection_score import DetectionScore
from ..geometry import pose_matrix
from ..metrics import episode_metrics
from ..navigator import Navigator
from ..vision.sim_segmenter import SimSegmenter
from .cameras import CameraRig
from .people import walkers_for
from .world import SimWorld

__all__ = ["Episode", "run_episode", "METHODS", "PERCEPTIONS"]

METHODS = ("mcbf", "cbf")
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
    if method not in METHODS:
        raise ValueError(f"unknown method '{method}' (known: {', '.join(METHODS)})")
    if perception not in PERCEPTIONS:
        raise ValueError(f"unknown perception '{perception}' (known: {', '.join(PERCEPTIONS)})")
    values = config.to_dict()
    if method == "cbf":  # the paper's ablation: the same pipeline without the guidance row
        values["control"] = {**values["control"], "use_modulation": False}
    values["perception"] = {**values["perception"], "mode": "external" if perception == "sim-truth" else perception}
    return MemnavConfig.from_dict(values)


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


def _median_p99(ms: list) -> dict:
    return {"median": float(np.median(ms)) if ms else None, "p99": float(np.percentile(ms, 99)) if ms else None}


def run_episode(world: SimWorld, scenario_id: str, method: str = "mcbf", seed: int = 0,
                config: MemnavConfig | None = None, people: bool = True, progress: bool = False,
                frame_every: float | None = None, cameras: CameraRig | None = None,
                perception: str = "fusion") -> Episode:
    """Runs one scenario to the goal or the timeout (``config.sim.timeout``).

    ``people=False`` removes the humans (the static sanity check); ``frame_every`` [s]
    keeps snapshots (robot, people, LiDAR hits in the world, local fields) for
    the animation. ``perception``: "fusion", "lidar" or "sim-truth" (see the module's
    docstring). The ``cameras`` rig (a default one for fusion) renders at the sensor rate,
    and the frame set that saw the most people is kept. Raises ValueError for a start or
    goal inside an obstacle.
    """
    cfg = _config_for(method, perception, config if config is not None else MemnavConfig())
    if perception == "fusion" and cameras is None:
        cameras = CameraRig()
    sim = cfg.sim
    sc = world.scenario(scenario_id)
    radius = cfg.robot.radius
    for name, xy in (("start", sc.start[:2]), ("goal", sc.goal)):
        c = world.clearance(xy, sim.body_height)
        if c < radius:
            raise ValueError(f"scenario '{sc.id}': the {name} ({xy[0]:.2f}, {xy[1]:.2f}) is {c:.2f} m from an "
                             f"obstacle, less than the robot radius {radius} m")
    dt = cfg.control.dt
    scan_every = max(1, int(round(1.0 / (sim.sensor_rate * dt))))
    rng = np.random.default_rng(seed)
    lidar_rng = _core.Rng(int(seed) * 7919 + 17)
    lidar = _core.Lidar(sim.lidar_config())
    walkers = walkers_for(sc.humans, seed, enabled=people)
    nav = Navigator(cfg, segmenter=SimSegmenter(cfg.perception.person_class) if perception == "fusion" else None)
    pinholes = cameras.pinhole_cameras(sim.lidar_height) if cameras is not None else []
    score = DetectionScore()
    perception_ms, fallback_scans = [], 0
    limits = cfg.robot.to_core_limits()
    goal = np.asarray(sc.goal, dtype=float)

    state = _core.UnicycleState(*sc.start)
    last = _core.Command(0.0, 0.0)
    steps = int(math.ceil(sim.timeout / dt))
    delay_steps = int(round(sim.track_delay / dt))
    track_history: list = []
    rec = {k: [] for k in ("states", "commands", "stages", "outcomes", "solver_statuses", "temporary", "step_ms",
                           "people", "clear")}
    scan_ms, plan_ms, frames = [], [], []
    frame_steps = max(1, int(round(frame_every / dt))) if frame_every else 0
    last_hits = np.zeros((0, 2))
    camera_snapshot, camera_seen = None, -1
    reached = False
    bar = tqdm(total=steps, desc=f"{world.name} {sc.id} {method}", unit="step", disable=not progress, leave=False)
    for k in range(steps):
        t = k * dt
        pos = np.array([state.x, state.y])
        people_now = [w.state(t) for w in walkers]
        rec["states"].append((state.x, state.y, state.theta))
        rec["people"].append([p for p, _ in people_now])
        rec["clear"].append(world.clearance(pos, sim.body_height) - radius)
        if np.linalg.norm(pos - goal) < sim.goal_tolerance:
            reached = True
            break
        # Localisation: truth, or truth plus Gaussian noise.
        dx, dy = rng.normal(0.0, sim.localisation_noise_xy, 2) if sim.localisation_noise_xy else (0.0, 0.0)
        dyaw = rng.normal(0.0, sim.localisation_noise_yaw) if sim.localisation_noise_yaw else 0.0
        est = (state.x + dx, state.y + dy, state.theta + dyaw)
        if k % scan_every == 0:
            cylinders = [_core.Cylinder(p, w.radius, sim.person_height, w.id) for w, (p, _) in zip(walkers, people_now)]
            sensor_pose = pose_matrix(est[0], est[1], sim.lidar_height, est[2])
            if perception == "sim-truth":
                tracks = [_core.Track(w.id, p + (rng.normal(0.0, sim.track_noise, 2) if sim.track_noise else 0.0), v,
                                      w.radius) for w, (p, v) in zip(walkers, people_now)]
                track_history.append((t, tracks))
                del track_history[:-(delay_steps // scan_every + 1)]  # only as far back as the delay reaches
                stamp, delayed = track_history[0]
                nav.update_tracks(delayed, stamp)
            if cameras is not None:
                shot = cameras.render(world, cylinders, state.x, state.y, state.theta, rng)
                if perception == "fusion":
                    nav.update_images(shot, pinholes, t, sensor_pose)
                seen = sum(len(f.truth_ids) for f in shot)
                if camera_snapshot is None or seen > camera_seen:
                    camera_snapshot, camera_seen = shot, seen
            scan = lidar.scan(world.geometry, cylinders, pos, state.theta, lidar_rng)
            update = nav.update_scan(scan.points, sensor_pose, t)
            scan_ms.append(update.ms)
            if update.route is not None:
                plan_ms.append(update.route.plan_ms)
            if perception != "sim-truth":
                perception_ms.append(update.perception_ms)
                fallback_scans += perception == "fusion" and update.perception != "fusion"
                centres = [p for p, _ in people_now]
                score.add(centres, [v for _, v in people_now],
                          _visible_people(scan, [w.id for w in walkers], centres, cfg, pos), nav.tracks)
            c, s = math.cos(state.theta), math.sin(state.theta)
            p = scan.points
            last_hits = np.stack([pos[0] + c * p[:, 0] - s * p[:, 1], pos[1] + s * p[:, 0] + c * p[:, 1]], 1)[
                np.asarray(scan.kind) != int(_core.HitKind.FLOOR)]
        cmd = nav.control(est, (last.v, last.omega), goal, t)
        # The robot: the command held to the velocity and acceleration limits.
        box = _core.admissible_commands(limits, last, dt)
        applied = _core.Command(min(max(cmd.v, box.v_lo), box.v_hi), min(max(cmd.omega, box.omega_lo), box.omega_hi))
        rec["commands"].append((applied.v, applied.omega))
        rec["stages"].append(cmd.stage)
        rec["outcomes"].append(cmd.outcome)
        rec["solver_statuses"].append(cmd.solver_status)
        rec["temporary"].append(cmd.diagnostics.decision.temporary_goal)
        rec["step_ms"].append(cmd.step_ms)
        if frame_steps and k % frame_steps == 0:
            frames.append({"t": t, "state": (state.x, state.y, state.theta), "people": [p for p, _ in people_now],
                           "hits": last_hits, "fields": nav.fields, "stage": cmd.stage,
                           "temporary": np.array(cmd.diagnostics.decision.goal) if
                           cmd.diagnostics.decision.temporary_goal else None,
                           "waypoint": cmd.waypoint, "route": nav.route.path if nav.route is not None else None,
                           "tracks": nav.tracks})
        last = applied
        state = _core.unicycle_step(state, applied, dt)
        bar.update(1)
    bar.close()

    states = np.asarray(rec["states"])
    people_xy = np.asarray(rec["people"], dtype=float).reshape(len(states), len(walkers), 2)
    people_radius = np.array([w.radius for w in walkers])
    step_ms = np.asarray(rec["step_ms"])
    metrics = episode_metrics(reached=reached, dt=dt, steps=len(rec["commands"]), robot_xy=states[:, :2],
                              people_xy=people_xy, people_radius=people_radius, robot_radius=radius,
                              clearance=np.asarray(rec["clear"]), step_ms=step_ms, outcomes=rec["outcomes"],
                              solver_statuses=rec["solver_statuses"], encounter_radius=sim.encounter_radius)
    metrics.update({"world": world.name, "scenario": sc.id, "method": method, "seed": int(seed),
                    "people": len(walkers), "scan_ms": _median_p99(scan_ms), "route_plan_ms": _median_p99(plan_ms),
                    "perception": perception})
    if perception != "sim-truth":
        metrics["detection"] = {**score.summary(), "perception_ms": _median_p99(perception_ms),
                                "fallback_scans": int(fallback_scans)}
    return Episode(world.name, sc.id, method, int(seed), dt, goal, states, np.asarray(rec["commands"]).reshape(-1, 2),
                   rec["stages"], rec["outcomes"], rec["solver_statuses"], np.asarray(rec["temporary"], dtype=bool),
                   step_ms, np.asarray(scan_ms), people_xy, people_radius, np.asarray(rec["clear"]), metrics, nav,
                   frames, camera_snapshot)
