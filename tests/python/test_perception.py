"""The people perception from Python: configuration, the navigator's fusion and its
fallback to the LiDAR alone, the segmenters (ultralytics offline, simulated), scoring
against the truth, and the runner and CLI with --perception."""

import json
import os
from types import SimpleNamespace

import numpy as np
import pytest

import memnav
from memnav import _core
from memnav.config import ConfigError, MemnavConfig, SimConfig
from memnav.eval.detection_score import DetectionScore
from memnav.sim.cameras import CameraRig
from memnav.sim.runner import run_episode
from memnav.sim.world import SimWorld
from memnav.vision import Segmenter, SimSegmenter, UltralyticsSegmenter
from memnav.vision.ultralytics_segmenter import import_ultralytics

LIDAR_HEIGHT = 0.5


@pytest.fixture(scope="module")
def hospital():
    return SimWorld.builtin("hospital")


def test_perception_config_reaches_the_core_and_bad_values_name_their_key():
    cfg = MemnavConfig.from_dict({"perception": {"tau": 0.7, "cluster_tolerance": 0.25, "max_coast": 0.4}})
    lidar, cross, tracker = cfg.perception.to_core()
    assert (cross.tau, lidar.cluster_tolerance, tracker.max_coast) == (0.7, 0.25, 0.4)
    with pytest.raises(ConfigError, match="perception.radius_min"):
        MemnavConfig.from_dict({"perception": {"radius_min": 0.8}})
    with pytest.raises(ConfigError, match="perception.mode"):
        MemnavConfig.from_dict({"perception": {"mode": "radar"}})


def test_own_tracks_need_external_mode():
    with pytest.raises(RuntimeError, match="perception.mode: external"):
        memnav.Navigator().update_tracks([], 0.0)
    with pytest.raises(RuntimeError, match="needs a segmenter"):
        memnav.Navigator().update_images([], [], 0.0)


def _pillar(centre, radius=0.3, sides=32):
    a = np.linspace(0, 2 * np.pi, sides, endpoint=False)
    return _core.Prism(np.stack([centre[0] + radius * np.cos(a), centre[1] + radius * np.sin(a)], 1), 0.0, 2.5)


def _pillar_and_person():
    """A person-shaped pillar at (3, -1.2) and a person at (3, 1.2) before a robot at the
    origin: the world, the person, a noise-free camera rig and the LiDAR."""
    world = SimpleNamespace(geometry=_core.PolygonWorld([_pillar((3.0, -1.2))]))
    person = _core.Cylinder(np.array([3.0, 1.2]), 0.3, 1.7, 7)
    rig = CameraRig(SimConfig(camera_p_miss=0.0, camera_p_false=0.0, camera_p_bleed=0.0))
    lidar_cfg = _core.LidarConfig()
    lidar_cfg.mount_height = LIDAR_HEIGHT
    lidar_cfg.range_noise = 0.0
    return world, person, rig, _core.Lidar(lidar_cfg)


def test_fusion_suppresses_a_pillar_and_falls_back_to_lidar_when_images_stop():
    world, person, rig, lidar = _pillar_and_person()
    cameras = rig.pinhole_cameras(LIDAR_HEIGHT)
    lidar_rng, rng = _core.Rng(1), np.random.default_rng(1)
    nav = memnav.Navigator(segmenter=SimSegmenter())
    pose = memnav.pose_matrix(0.0, 0.0, LIDAR_HEIGHT, 0.0)

    def step(t, images):
        if images:
            nav.update_images(rig.render(world, [person], 0.0, 0.0, 0.0, rng), cameras, t)
        update = nav.update_scan(lidar.scan(world.geometry, [person], np.zeros(2), 0.0, lidar_rng).points, pose, t)
        near_pillar = [tr for tr in update.tracks if np.linalg.norm(tr.position - (3.0, -1.2)) < 0.3]
        near_person = [tr for tr in update.tracks if np.linalg.norm(tr.position - (3.0, 1.2)) < 0.2]
        return update.perception, len(near_pillar), len(near_person)

    seen = [step(0.1 * k, images=True) for k in range(5)]
    assert seen[-1] == ("fusion", 0, 1)
    stale = [step(0.4 + 0.1 * k, images=False) for k in range(1, 11)]
    timeout_scans = int(round(nav.config.perception.image_timeout / 0.1))
    assert [s[0] for s in stale[:timeout_scans + 1]] == ["fusion"] * timeout_scans + ["lidar"]
    assert stale[-1] == ("lidar", 1, 1)  # the pillar cannot be told from a person any more
    assert nav.perception_mode == "lidar"
    back = [step(1.5 + 0.1 * k, images=True) for k in range(12)]
    assert back[-1] == ("fusion", 0, 1)  # the pillar's track has coasted out


def test_masks_from_before_a_turn_are_matched_where_the_cameras_were():
    world, person, rig, lidar = _pillar_and_person()
    then = memnav.pose_matrix(0.0, 0.0, LIDAR_HEIGHT, 0.0)
    now_yaw = 0.5  # the robot turned 29 degrees between the images and the scan
    now = memnav.pose_matrix(0.0, 0.0, LIDAR_HEIGHT, now_yaw)
    frames = rig.render(world, [person], 0.0, 0.0, 0.0, np.random.default_rng(0))
    scan = lidar.scan(world.geometry, [person], np.zeros(2), now_yaw, _core.Rng(2)).points

    def kept_after_turn(with_pose: bool):
        nav = memnav.Navigator(segmenter=SimSegmenter())
        nav.update_images(frames, rig.pinhole_cameras(LIDAR_HEIGHT), 0.0, then if with_pose else None)
        nav.update_scan(scan, now, 0.1)
        return [(str(d.source).split(".")[-1], tuple(np.round(d.position, 1))) for d in nav.perception.core.cross_check.detections]

    assert kept_after_turn(True) == [("FUSED", (3.0, 1.2))]
    assert ("FUSED", (3.0, 1.2)) not in kept_after_turn(False)  # the masks land beside the people


def test_images_older_than_the_last_are_refused_before_they_are_segmented():
    segmented = []

    class CountingSegmenter(SimSegmenter):
        def segment(self, frames):
            segmented.append(len(frames))
            return super().segment(frames)

    world, person, rig, _ = _pillar_and_person()
    frames = rig.render(world, [person], 0.0, 0.0, 0.0, np.random.default_rng(0))
    cameras = rig.pinhole_cameras(LIDAR_HEIGHT)
    nav = memnav.Navigator(segmenter=CountingSegmenter())
    nav.update_images(frames, cameras, 1.0)
    with pytest.raises(ValueError, match="older than the last one"):
        nav.update_images(frames, cameras, 0.9)
    assert segmented == [len(frames)]


def test_detection_score_counts_hidden_people_fairly():
    truth = [(0.0, 0.0), (5.0, 0.0), (9.0, 9.0)]
    velocities = [(1.0, 0.0), (0.0, 0.0), (0.0, 0.0)]
    tracks = [_core.Track(0, np.array([0.1, 0.0]), np.array([1.0, 0.2]), 0.3),  # on person 0
              _core.Track(1, np.array([2.5, 2.5]), np.zeros(2), 0.3)]          # on no one
    score = DetectionScore(match_radius=0.5)
    score.add(truth, velocities, [True, True, False], tracks)  # person 1 missed; person 2 hidden
    s = score.summary()
    assert (s["true_positives"], s["false_positives"], s["missed"]) == (1, 1, 1)
    assert s["precision"] == 0.5 and s["recall"] == 0.5
    assert s["position_rmse"] == pytest.approx(0.1) and s["velocity_rmse"] == pytest.approx(0.2)


def test_sim_segmenter_follows_the_protocol_and_refuses_raw_images():
    assert isinstance(SimSegmenter(), Segmenter)
    frame = SimpleNamespace(masks=[np.zeros((4, 5), bool), np.ones((4, 5), bool)], scores=[1.0, 0.3])
    out = SimSegmenter().segment([frame, frame])
    assert [m.camera for m in out] == [0, 0, 1, 1] and out[0].pixels.shape == (4, 5)
    assert [m.score for m in out] == [1.0, 0.3, 1.0, 0.3]
    # The threshold drops the low scores, as a segmenter's confidence threshold does.
    assert [m.score for m in SimSegmenter(conf=0.5).segment([frame])] == [1.0]
    with pytest.raises(TypeError, match="CameraFrames"):
        SimSegmenter().segment([np.zeros((4, 5, 3), np.uint8)])


@pytest.fixture(scope="module")
def untrained_yolo_weights(tmp_path_factory):
    """A YOLO11n segmentation model built from ultralytics' packaged yaml with random
    weights, its class scores biased high so that it reports masks: it proves the
    plumbing, not the accuracy."""
    torch = pytest.importorskip("torch")
    folder = tmp_path_factory.mktemp("yolo")
    try:  # not pytest.importorskip("ultralytics"): the offline settings must be in place before the import
        YOLO = import_ultralytics(folder / "config")
    except ImportError as e:
        pytest.skip(str(e))
    torch.manual_seed(0)
    model = YOLO("yolo11n-seg.yaml", task="segment")
    for branch in model.model.model[-1].cv3:
        branch[-1].bias.data.fill_(8.0)
    path = folder / "untrained-yolo11n-seg.pt"
    model.save(str(path))
    return path


@pytest.mark.slow
def test_ultralytics_segmenter_runs_offline_on_numpy_images(untrained_yolo_weights):
    seg = UltralyticsSegmenter(weights=untrained_yolo_weights, classes=[0], conf=0.25, device="cpu")
    assert os.environ["YOLO_OFFLINE"] == "1" and os.environ["YOLO_CONFIG_DIR"]
    assert isinstance(seg, Segmenter) and 0 in seg.names
    rng = np.random.default_rng(0)
    images = [rng.integers(0, 255, (480, 640, 3), dtype=np.uint8), rng.integers(0, 255, (240, 320, 3), dtype=np.uint8)]
    masks = seg.segment(images)
    assert masks and {m.camera for m in masks} == {0, 1}
    for m in masks:
        assert m.pixels.dtype == bool and m.pixels.shape == images[m.camera].shape[:2]
        assert m.class_id == 0 and 0.25 <= m.score <= 1.0
    # ...and the masks go through the navigator's fusion, with the segmenter built from the config.
    K = np.array([[320.0, 0, 320], [0, 320, 240], [0, 0, 1]])
    cam = (K, 640, 480, CameraRig.extrinsics(CameraRig().cameras[0].config, 0, 0, 0))
    nav = memnav.Navigator(MemnavConfig.from_dict({"perception": {"segmenter_weights": str(untrained_yolo_weights)}}))
    assert isinstance(nav.segmenter, UltralyticsSegmenter)
    nav.update_images(images[:1], [cam], 0.0)
    assert nav.update_scan(np.zeros((0, 3)), memnav.pose_matrix(0, 0, LIDAR_HEIGHT, 0), 0.0).perception == "fusion"


@pytest.mark.slow
def test_ultralytics_segmenter_never_downloads_and_checks_its_input(tmp_path, untrained_yolo_weights):
    with pytest.raises(FileNotFoundError, match="never downloads"):
        UltralyticsSegmenter(weights="yolo11n-seg.pt")
    with pytest.raises(FileNotFoundError, match="never downloads"):
        memnav.Navigator(MemnavConfig.from_dict({"perception": {"segmenter_weights": str(tmp_path / "none.pt")}}))
    seg = UltralyticsSegmenter(weights=untrained_yolo_weights)
    with pytest.raises(ValueError, match="uint8 RGB"):
        seg.segment([np.zeros((10, 10), np.uint8)])
    assert not (tmp_path / "yolo11n-seg.pt").exists() and not os.path.exists("yolo11n-seg.pt")


@pytest.mark.slow
def test_a_fusion_episode_is_scored_against_the_truth(hospital):
    cfg = MemnavConfig.from_dict({"sim": {"timeout": 8.0}})
    ep = run_episode(hospital, "H2", config=cfg, perception="fusion")
    d = ep.metrics["detection"]
    assert ep.metrics["perception"] == "fusion" and d["scans"] == len(ep.scan_ms) == 80 and d["fallback_scans"] == 0
    assert d["precision"] > 0.7 and d["recall"] > 0.7 and d["position_rmse"] < 0.2
    assert d["true_positives"] + d["missed"] >= d["visible"] > 0
    # The perception is the first part of each scan update, so its median cannot exceed the update's.
    assert 0.0 < d["perception_ms"]["median"] <= ep.metrics["scan_ms"]["median"]
    truth = run_episode(hospital, "H2", config=cfg, perception="sim-truth")
    assert "detection" not in truth.metrics


@pytest.mark.slow
def test_cli_perception_choices(tmp_path, capsys):
    from memnav.cli import main

    assert main(["run", "--scenario", "H6", "--perception", "lidar", "--no-cameras", "--no-animation",
                 "--timeout", "2", "--no-progress", "--out", str(tmp_path)]) == 0
    m = json.loads((tmp_path / "metrics.json").read_text())
    d = m["detection"]
    assert m["perception"] == "lidar" and d["scans"] == 20 and d["fallback_scans"] == 0
    assert (f"perception lidar: precision {d['precision']:.2f}, recall {d['recall']:.2f}, "
            f"position RMSE {d['position_rmse']:.2f} m") in capsys.readouterr().out
    assert main(["run", "--scenario", "H6", "--perception", "fusion", "--no-cameras", "--timeout", "2",
                 "--no-progress", "--out", str(tmp_path)]) == 2
    assert "needs the cameras" in capsys.readouterr().err


def test_perception_variants_are_scored_on_the_episodes_own_sensor_data():
    # A variant with the navigator's own settings sees the same scans and masks, so it
    # scores exactly as the navigator's perception; one that demands a whole candidate in a
    # mask (tau 1) keeps fewer people; sim-truth has no perception to compare with.
    config = MemnavConfig().replace("sim.timeout", 6.0)
    ep = run_episode(SimWorld.builtin("hospital"), "H6", perception="fusion", config=config,
                     perception_variants={"same": config, "strict": config.replace("perception.tau", 1.0)})
    own, variants = ep.metrics["detection"], ep.metrics["detection_variants"]
    assert own["true_positives"] > 20
    for key in ("true_positives", "false_positives", "missed", "visible"):
        assert variants["same"][key] == own[key]
    assert variants["strict"]["true_positives"] < own["true_positives"]
    with pytest.raises(ValueError, match="sim-truth"):
        run_episode(SimWorld.builtin("hospital"), "H6", perception="sim-truth", config=config,
                    perception_variants={"same": config})


def test_pooled_detection_scores_sum_the_counts_and_weight_the_errors_by_true_positives():
    from memnav.eval.detection_score import pooled

    a = {"true_positives": 3, "false_positives": 1, "missed": 1, "visible": 4, "position_rmse": 0.1,
         "velocity_rmse": None}
    b = {"true_positives": 1, "false_positives": 3, "missed": 3, "visible": 4, "position_rmse": 0.3,
         "velocity_rmse": 0.5}
    p = pooled([a, b])
    assert (p["true_positives"], p["false_positives"], p["missed"], p["visible"]) == (4, 4, 4, 8)
    assert p["precision"] == 0.5 and p["recall"] == 0.5
    assert p["position_rmse"] == pytest.approx(((3 * 0.01 + 0.09) / 4) ** 0.5)
    assert p["velocity_rmse"] == pytest.approx(0.5)  # only b defines it
