"""The Python face of the controller: configured from MemnavConfig, plain tuples in."""

import numpy as np
import pytest

import memnav
from memnav import _core
from memnav.eval.control_scenarios import STATIC_SCENARIOS, polyline_fields


def test_controller_from_config_matches_the_core_controller():
    fields = polyline_fields(STATIC_SCENARIOS["u_trap"].polylines)
    ours = memnav.Controller(memnav.MemnavConfig.from_dict({"control": {"use_modulation": True}}))
    core_config = _core.ControllerConfig()
    core_config.guidance.toward_target = True  # as memnav.config sets it while route.enabled
    core = _core.McbfController(core_config)
    for x in np.linspace(0.0, 2.5, 6):
        a = ours.step((x, 0.1, 0.0), (0.5, 0.0), (8.0, 0.0), memnav.FieldSet(fields))
        b = core.step(_core.UnicycleState(x, 0.1, 0.0), _core.Command(0.5, 0.0), np.array([8.0, 0.0]), fields)
        assert (a.command.v, a.command.omega) == pytest.approx((b.command.v, b.command.omega), abs=1e-9)
        assert a.stage == b.stage and a.guidance.defined == b.guidance.defined


def test_ablation_switch_reaches_the_core():
    ctrl = memnav.Controller(memnav.MemnavConfig.from_dict({"control": {"use_modulation": False}}))
    assert not ctrl.config.use_modulation
    fields = polyline_fields(STATIC_SCENARIOS["u_trap"].polylines)
    out = ctrl.step((1.0, 0.0, 0.0), (0.5, 0.0), (8.0, 0.0), fields)
    assert not out.guidance.defined


def test_bad_config_is_refused_with_the_key():
    with pytest.raises(memnav.ConfigError, match="robot.v_max"):
        memnav.Controller(memnav.MemnavConfig.from_dict({"robot": {"v_max": -1.0}}))
    cfg = _core.ControllerConfig()
    cfg.stages.dynamic_gain = 5.0  # alpha_dyn > alpha_normal
    with pytest.raises(ValueError, match="stages.normal_gain = 1 is out of range: allowed stages.dynamic_gain <="):
        memnav.Controller(cfg)
