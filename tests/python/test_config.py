"""Configuration: defaults in one place, clear errors for bad values."""

import dataclasses

import pytest

import memnav
from memnav import _core
from memnav.config import (ConfigError, FieldsConfig, GridConfig, GuidanceConfig, MemnavConfig, QpConfig, RobotConfig,
                           RouteConfig, SceneConfig, YieldingConfig, describe)


def test_yaml_defaults_match_the_dataclasses():
    assert MemnavConfig.defaults_yaml() == MemnavConfig().to_dict()


@pytest.mark.parametrize("section, core", [
    (GridConfig, _core.GridConfig()),
    (SceneConfig, _core.SceneConfig()),
    (FieldsConfig, _core.GpdfConfig()),
    (FieldsConfig, _core.FieldSetConfig()),
    (RobotConfig, _core.UnicycleLimits()),
    (GuidanceConfig, _core.GuidanceConfig()),
    (YieldingConfig, _core.YieldConfig()),
    (QpConfig, _core.QpSettings()),
    (RouteConfig, _core.RouteConfig()),
])
def test_cpp_defaults_match_python_defaults(section, core):
    shared = [f for f in dataclasses.fields(section) if hasattr(core, f.name) and f.default is not None]
    assert shared
    for f in shared:
        assert getattr(core, f.name) == pytest.approx(f.default), f.name


def test_controller_config_carries_every_default_to_cpp():
    # The Python defaults, converted, equal the C++ defaults field by field.
    ours, theirs = MemnavConfig().controller_config(), _core.ControllerConfig()

    def same(a, b, path):
        for name in dir(b):
            if name.startswith("_") or callable(getattr(b, name)):
                continue
            x, y = getattr(a, name), getattr(b, name)
            if isinstance(y, (bool, int, float)):
                assert x == pytest.approx(y), f"{path}.{name}"
            elif isinstance(y, (_core.BarrierForm,)):
                assert x == y, f"{path}.{name}"
            else:
                same(x, y, f"{path}.{name}")

    same(ours, theirs, "controller")
    cfg = MemnavConfig.from_dict({"control": {"barrier": "look_ahead", "use_modulation": False},
                                  "stages": {"narrow_gain": 3.0}, "robot": {"radius": 0.3}})
    core = cfg.controller_config()
    assert core.barrier.form == _core.BarrierForm.LOOK_AHEAD and not core.use_modulation
    assert core.stages.narrow.gain == 3.0 and core.barrier.robot_radius == 0.3
    _core.McbfController(core)  # the C++ side accepts it


def test_scene_eps_defaults_to_the_robot_diameter():
    assert _core.SceneConfig().eps == pytest.approx(2 * memnav.RobotConfig().radius)
    assert memnav.SceneExtractor().eps == pytest.approx(2 * memnav.RobotConfig().radius)


@pytest.mark.parametrize("overrides, message", [
    ({"grid": {"l_free": 0.3}}, r"grid.l_free = 0.3 is out of range: allowed \(-inf, 0.0\)"),
    ({"grid": {"resolution": 0}}, r"grid.resolution = 0.0 is out of range: allowed \(0.0, 1.0\] m"),
    ({"grid": {"num_beams": 3}}, r"grid.num_beams = 3 is out of range: allowed \[8, 65536\]"),
    ({"grid": {"num_beams": 7.5}}, r"grid.num_beams = 7.5 has type float; expected int"),
    ({"grid": {"l_thr": 9.0}}, r"grid.l_thr = 9.0 is out of range: allowed \(grid.l_min, grid.l_max\)"),
    ({"grid": {"z_min": 2.0}}, r"grid.z_min = 2.0 is out of range: must be < grid.z_max = 0.7"),
    ({"grid": {"max_range": float("nan")}}, r"grid.max_range = nan is not finite"),
    ({"grid": {"resolution": 0.001}}, r"grid.max_range = 10.0 is out of range: must be <= 4000 cells"),
    ({"scene": {"n_s": 0}}, r"scene.n_s = 0 is out of range: allowed \[1, 10000\] points"),
    ({"scene": {"eps": -1}}, r"scene.eps = -1.0 is out of range"),
    ({"scene": {"min_pts": True}}, r"scene.min_pts = True has type bool"),
    ({"grid": {"resolutoin": 0.1}}, r"unknown key 'grid.resolutoin'; did you mean 'grid.resolution'\?"),
    ({"gird": {}}, r"unknown section 'gird'; did you mean 'grid'\?"),
    ({"control": {"barrier": "lookahead"}}, r"control.barrier = 'lookahead' is not one of: heading_augmented | look_ahead"),
    ({"control": {"use_stages": 1}}, r"control.use_stages = 1 has type int; expected bool"),
    ({"stages": {"normal_gain": 5.0}}, r"stages.normal_gain = 5.0 is out of range: needs stages.dynamic_gain <= "),
    ({"stages": {"dynamic_margin": 0.01}}, r"stages.normal_margin = 0.05 is out of range: needs stages.narrow_margin"),
    ({"yielding": {"horizon": 0}}, r"yielding.horizon = 0.0 is out of range: allowed \(0.0, 10.0\] s"),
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
    with pytest.raises(ConfigError, match="config file not found"):
        MemnavConfig.from_yaml(tmp_path / "missing.yaml")
    out = tmp_path / "round.yaml"
    cfg.to_yaml(out)
    assert MemnavConfig.from_yaml(out) == cfg


def test_cpp_side_rejects_bad_values_too():
    core = _core.GridConfig()
    core.l_occ = -1.0
    with pytest.raises(ValueError, match=r"grid.l_occ = -1 is out of range"):
        _core.OccupancyGrid(core)


def test_describe_lists_every_key():
    table = describe()
    for section in (memnav.RobotConfig, GridConfig, SceneConfig, FieldsConfig):
        for f in dataclasses.fields(section):
            assert f".{f.name} |" in table


def test_route_tolerance_beyond_the_robot_radius_is_one_clear_error():
    with pytest.raises(ConfigError, match="route.tolerance"):
        MemnavConfig.from_dict({"robot": {"radius": 0.2}, "route": {"tolerance": 0.3}})
