"""Configuration: every key described once, C++ and Python agreeing on it, clear errors."""

import dataclasses
import math

import pytest
import yaml

import memnav
from memnav import _core
from memnav.config import ConfigError, GridConfig, MemnavConfig, SceneConfig, SimConfig, describe, settings

CPP_KEYS = [s for s in settings() if s.owner is not None]
PY_KEYS = [s for s in settings() if s.owner is None]


def _probes(s):
    """Values at and just beyond each finite end of the key's range, and NaN."""
    values = [math.nan] if s.type == "float" else []
    for end, direction in ((s.lo, -1), (s.hi, 1)):
        if not math.isfinite(end):
            continue
        if s.type == "int":
            values += [int(end), int(end) + direction, int(end) - direction]
        else:
            values += [end, math.nextafter(end, direction * math.inf), math.nextafter(end, -direction * math.inf)]
    return values


def _in_range(s, v) -> bool:
    if not math.isfinite(v):
        return False
    return (v >= s.lo if s.lo_closed else v > s.lo) and (v <= s.hi if s.hi_closed else v < s.hi)


# Keys whose range ends are probed with other keys moved out of the way of a rule between
# sections: (Python overrides, members of the C++ struct).
CONTEXT = {"route.tolerance": ({"robot.radius": 5.0}, {"robot_radius": 5.0}),
           "robot.radius": ({"route.tolerance": 0.0}, {}),
           # The grid's band must reach the robot's top.
           "robot.height": ({"grid.z_max": 10.0}, {}),
           "grid.z_max": ({"robot.height": 1e-9}, {}),
           # The hips must lie below the height only for people on legs.
           "sim.person_height": ({"sim.person_legs": False}, {}),
           "sim.person_hip_height": ({"sim.person_legs": False}, {}),
           # A dropout's shortest length must not exceed its longest.
           "sim.lio_dropout_min": ({"sim.lio_dropout_max": 600.0}, {}),
           "sim.lio_dropout_max": ({"sim.lio_dropout_min": 0.0}, {})}


def _cpp_accepts(s, value) -> tuple[bool, str]:
    core = getattr(_core, s.owner)()
    for member, v in CONTEXT.get(s.name, ({}, {}))[1].items():
        setattr(core, member, v)
    try:
        setattr(core, s.member, value)
    except TypeError:  # a negative seed does not fit the unsigned member
        return False, f"{s.name} = {value!r}: refused by the binding"
    try:
        core.validate()
        return True, ""
    except ValueError as e:
        return False, str(e)


def _py_accepts(s, value) -> tuple[bool, str]:
    try:
        MemnavConfig().with_overrides({**CONTEXT.get(s.name, ({}, {}))[0], s.name: value})
        return True, ""
    except ConfigError as e:
        return False, str(e)


@pytest.mark.parametrize("s", [s for s in CPP_KEYS if s.type in ("float", "int")], ids=lambda s: s.name)
def test_cpp_and_python_accept_and_reject_the_same_values(s):
    for v in _probes(s):
        value = int(v) if s.type == "int" else float(v)
        cpp_ok, cpp_why = _cpp_accepts(s, value)
        py_ok, py_why = _py_accepts(s, value)
        assert cpp_ok == py_ok, f"{s.name} = {value!r}: C++ {cpp_ok} ({cpp_why}), Python {py_ok} ({py_why})"
        if not _in_range(s, value):
            assert not cpp_ok, f"C++ accepts {s.name} = {value!r} outside {s.allowed()}"
            assert cpp_why.startswith(f"{s.name} = ") and py_why.startswith(f"{s.name} = "), (cpp_why, py_why)


@pytest.mark.parametrize("s", [s for s in PY_KEYS if s.type in ("float", "int")], ids=lambda s: s.name)
def test_python_only_keys_reject_values_outside_their_range(s):
    for v in _probes(s):
        value = int(v) if s.type == "int" else float(v)
        ok, why = _py_accepts(s, value)
        assert ok == _in_range(s, value), f"{s.name} = {value!r}: {why}"


def test_people_on_legs_need_their_hips_below_their_height():
    with pytest.raises(ConfigError, match=r"sim.person_hip_height \(1.8 m\) must be below sim.person_height"):
        MemnavConfig().with_overrides({"sim.person_legs": True, "sim.person_hip_height": 1.8})
    assert MemnavConfig().with_overrides({"sim.person_legs": False, "sim.person_hip_height": 1.8}).sim.person_hip_height == 1.8


@pytest.mark.parametrize("owner, member, value, message", [
    # Values the C++ side once accepted while Python refused them, and keys its errors named wrongly.
    ("StageConfig", "opening_depth", -5.0, r"^stages.opening_depth = -5 is out of range"),
    ("StageConfig", "goal_near", -1.0, r"^stages.goal_near = -1 "),
    ("QpSettings", "eps_coarse", 0.5, r"^qp.eps_coarse = 0.5 is out of range: allowed \(0, 0.1\]"),
    ("YieldConfig", "horizon", 0.0, r"^yielding.horizon = 0 "),
    ("GpdfConfig", "length_scale", -1.0, r"^fields.length_scale = -1 "),
    ("StageConfig", "dynamic_gain", 5.0, r"^stages.normal_gain = 1 is out of range: allowed stages.dynamic_gain <="),
])
def test_the_drifts_found_before_are_closed(owner, member, value, message):
    core = getattr(_core, owner)()
    setattr(core, member, value)
    with pytest.raises(ValueError, match=message):
        core.validate()


def test_every_member_of_the_schema_is_bound_and_every_key_is_unique():
    names = [s.name for s in settings()]
    assert len(names) == len(set(names))
    for s in CPP_KEYS:
        assert hasattr(getattr(_core, s.owner)(), s.member), f"{s.owner}.{s.member}"


def test_beam_config_comes_from_the_grid():
    # The beams take the grid's height band: there is no second default to drift.
    grid = GridConfig(z_max=1.3).to_core()
    assert grid.z_max == 1.3
    assert GridConfig().z_max == _core.GridConfig().z_max


def test_the_grid_band_must_reach_the_robot_height():
    with pytest.raises(ConfigError, match=r"grid.z_max \(1 m\) is below robot.height \(1.2 m\)"):
        MemnavConfig().with_overrides({"robot.height": 1.2})
    assert MemnavConfig().with_overrides({"robot.height": 1.2, "grid.z_max": 1.3}).grid.z_max == 1.3


def _other_valid_value(s, cfg):
    if s.type == "bool":
        return not s.default
    if s.type == "choice":
        return next(c for c in s.choices if c != s.default)
    if s.type == "str":
        return "changed"
    default = cfg.value(s.name)
    steps = (0.9 * default, 1.1 * default, default + 0.01, default - 0.01) if s.type == "float" else ()
    for candidate in (*steps, default + 1, default - 1, s.lo if s.lo_closed else None, s.hi if s.hi_closed else None):
        if candidate is not None and candidate != default:
            try:
                return MemnavConfig().replace(s.name, candidate).value(s.name)
            except ConfigError:
                continue
    pytest.fail(f"no other valid value found for {s.name}")


@pytest.fixture(scope="module")
def yaml_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("yaml")


@pytest.mark.parametrize("s", settings(), ids=lambda s: s.name)
def test_every_key_round_trips_through_yaml(s, yaml_dir):
    if s.type == "choice" and len(s.choices) == 1:
        pytest.skip(f"{s.name} has one choice: no other value to round-trip")
    cfg = MemnavConfig()
    changed = cfg.replace(s.name, _other_valid_value(s, cfg))
    assert changed != cfg
    path = yaml_dir / f"{s.name}.yaml"
    changed.to_yaml(path)
    assert MemnavConfig.from_yaml(path) == changed


def test_defaults_yaml_parses_back_to_the_defaults(tmp_path):
    text = MemnavConfig.defaults_yaml()
    assert yaml.safe_load(text) == MemnavConfig().to_dict()
    path = tmp_path / "defaults.yaml"
    path.write_text(text)
    assert MemnavConfig.from_yaml(path) == MemnavConfig()
    assert "  resolution: 0.05  # [m] cell side" in text


def test_controller_config_carries_every_setting_to_cpp():
    ours, theirs = MemnavConfig().controller_config(), _core.ControllerConfig()
    theirs.guidance.toward_target = MemnavConfig().route.enabled  # a member that copies another key

    def same(a, b, path):
        for name in dir(b):
            if name.startswith("_") or callable(getattr(b, name)):
                continue
            x, y = getattr(a, name), getattr(b, name)
            if isinstance(y, (bool, int, float)):
                assert x == pytest.approx(y), f"{path}.{name}"
            elif isinstance(y, (_core.BarrierForm, _core.BarrierDistance)):
                assert x == y, f"{path}.{name}"
            else:
                same(x, y, f"{path}.{name}")

    same(ours, theirs, "controller")
    cfg = MemnavConfig.from_dict({"control": {"barrier": "look_ahead", "barrier_distance": "field",
                                              "use_modulation": False},
                                  "stages": {"narrow_gain": 3.0}, "robot": {"radius": 0.3}})
    core = cfg.controller_config()
    assert core.barrier.form == _core.BarrierForm.LOOK_AHEAD and not core.use_modulation
    assert core.barrier.distance == _core.BarrierDistance.FIELD
    assert core.stages.narrow_gain == 3.0 and core.barrier.robot_radius == 0.3
    _core.McbfController(core)  # the C++ side accepts it
    # The guidance takes the route's side where there is a route, the rollouts' where not.
    assert MemnavConfig().controller_config().guidance.toward_target
    assert not MemnavConfig().replace("route.enabled", False).controller_config().guidance.toward_target


def test_scene_eps_defaults_to_the_robot_diameter():
    assert SceneConfig().eps is None
    assert MemnavConfig().value("scene.eps") == pytest.approx(2 * memnav.RobotConfig().radius)
    assert memnav.SceneExtractor().eps == pytest.approx(2 * memnav.RobotConfig().radius)
    assert MemnavConfig().replace("robot.radius", 0.4).value("scene.eps") == pytest.approx(0.8)


def test_replace_and_with_overrides_return_validated_copies():
    cfg = MemnavConfig()
    external = cfg.replace("perception.mode", "external")
    assert external.perception.mode == "external" and cfg.perception.mode == "fusion"
    both = cfg.with_overrides({"grid": {"resolution": 0.1}, "robot.radius": 0.3})
    assert both.grid.resolution == 0.1 and both.robot.radius == 0.3 and both.grid.l_occ == cfg.grid.l_occ
    with pytest.raises(ConfigError, match=r"unknown key 'grid.resolutoin'; did you mean 'grid.resolution'\?"):
        cfg.replace("grid.resolutoin", 0.1)
    with pytest.raises(ConfigError, match=r"perception.mode = 'telepathy' is not one of: fusion \| lidar \| external"):
        cfg.replace("perception.mode", "telepathy")
    with pytest.raises(dataclasses.FrozenInstanceError):
        cfg.grid.resolution = 0.1


def test_simulated_cameras_come_from_the_sim_section():
    from memnav.sim.cameras import CameraRig

    rig = CameraRig(SimConfig(cameras=2, camera_width=64, camera_p_miss=0.5))
    assert len(rig.cameras) == 2 and rig.cameras[0].config.width == 64
    assert rig.cameras[1].config.yaw_offset == pytest.approx(math.pi)
    assert rig.noise.p_miss == 0.5 and rig.noise.bleed_px == SimConfig().camera_bleed_px


@pytest.mark.parametrize("overrides, message", [
    ({"grid": {"l_free": 0.3}}, r"grid.l_free = 0.3 is out of range: allowed \(-inf, 0\)"),
    ({"grid": {"resolution": 0}}, r"grid.resolution = 0.0 is out of range: allowed \(0, 1\] m"),
    ({"grid": {"num_beams": 3}}, r"grid.num_beams = 3 is out of range: allowed \[8, 65536\]"),
    ({"grid": {"num_beams": 7.5}}, r"grid.num_beams = 7.5 has type float; expected int"),
    ({"grid": {"l_thr": 9.0}}, r"grid.l_thr = 9 is out of range: allowed \(grid.l_min, grid.l_max\)"),
    ({"grid": {"z_min": 2.0}}, r"grid.z_min = 2 is out of range: allowed < grid.z_max"),
    ({"grid": {"max_range": float("nan")}}, r"grid.max_range = nan is not finite"),
    ({"grid": {"resolution": 0.001}}, r"grid.max_range = 10 is out of range: allowed <= 4000 cells"),
    ({"scene": {"n_s": 0}}, r"scene.n_s = 0 is out of range: allowed \[1, 10000\] points"),
    ({"scene": {"eps": -1}}, r"scene.eps = -1.0 is out of range"),
    ({"scene": {"min_pts": True}}, r"scene.min_pts = True has type bool"),
    ({"grid": {"resolutoin": 0.1}}, r"unknown key 'grid.resolutoin'; did you mean 'grid.resolution'\?"),
    ({"gird": {}}, r"unknown section 'gird'; did you mean 'grid'\?"),
    ({"control": {"barrier": "lookahead"}}, r"control.barrier = 'lookahead' is not one of: look_ahead \| heading_aug"),
    ({"control": {"use_stages": 1}}, r"control.use_stages = 1 has type int; expected bool"),
    ({"stages": {"normal_gain": 5.0}}, r"stages.normal_gain = 5 is out of range: allowed stages.dynamic_gain <= "),
    ({"stages": {"dynamic_margin": 0.01}}, r"stages.normal_margin = 0.05 is out of range: allowed stages.narrow_margin"),
    ({"yielding": {"horizon": 0}}, r"yielding.horizon = 0.0 is out of range: allowed \(0, 10\] s"),
    ({"robot": {"radius": 0.2}, "route": {"tolerance": 0.3}}, r"route.tolerance = 0.3 is out of range: allowed <= robot"),
])
def test_bad_values_name_key_value_and_range(overrides, message):
    with pytest.raises(ConfigError, match=message):
        MemnavConfig.from_dict(overrides)


def test_yaml_file_overrides_and_errors(tmp_path):
    path = tmp_path / "robot.yaml"
    path.write_text("grid:\n  resolution: 0.1\nscene:\n  eps: 0.7\nrobot:\n  radius: 0.3\n")
    cfg = MemnavConfig.from_yaml(path)
    assert cfg.grid.resolution == 0.1 and cfg.grid.l_occ == GridConfig().l_occ
    assert memnav.SceneExtractor(cfg.scene, cfg.robot).eps == pytest.approx(0.7)
    assert memnav.SceneExtractor(SceneConfig(), cfg.robot).eps == pytest.approx(0.6)
    path.write_text("grid: [1, 2]\n")
    with pytest.raises(ConfigError, match="section 'grid' must be a mapping"):
        MemnavConfig.from_yaml(path)
    path.write_bytes(b"\xff\xfe\x00binary")
    with pytest.raises(ConfigError, match="not a text file"):
        MemnavConfig.from_yaml(path)
    with pytest.raises(ConfigError, match="config file not found"):
        MemnavConfig.from_yaml(tmp_path / "missing.yaml")


def test_describe_lists_every_key_with_its_range():
    table = describe()
    for s in settings():
        assert f"| {s.name} | " in table
    assert "| grid.resolution | 0.05 | m | (0, 1] m | cell side |" in table
    assert "| perception.mode | fusion |  | fusion | lidar | external |" in table.replace("\\|", "|")


def test_the_ideal_simulator_file_loads_and_turns_the_realism_off():
    from pathlib import Path
    ideal = MemnavConfig.from_yaml(Path(__file__).parents[2] / "bench" / "ideal_sim.yaml").sim
    default = MemnavConfig().sim
    assert (default.camera_masks, default.contact_ends_episode, default.person_turn_time) == ("detector", True, 1.0)
    assert (ideal.camera_masks, ideal.contact_ends_episode, ideal.person_turn_time, ideal.person_speed_variation,
            ideal.lidar_sweep, ideal.lidar_dropout_far) == ("exact", False, 0.0, 0.0, False, 0.0)
