"""The pose EKF from Python, configured from the estimation section: it follows a slipping
skid-steer base with LIO poses, refuses a relocalisation jump, and a bad slip is a
ConfigError."""

import numpy as np
import pytest

from memnav import _core
from memnav.config import ConfigError, MemnavConfig


def test_the_ekf_follows_a_slipping_base_and_refuses_a_jump():
    cfg = MemnavConfig().replace("estimation.slip", 1.3).replace("estimation.track_width", 0.6)
    ekf = _core.PoseEkf(cfg.estimation.to_core())
    ekf.reset(_core.Pose2(np.zeros(2), 0.0), np.eye(3) * 1e-4, np.eye(2), 0.0)
    rng = np.random.default_rng(0)
    state, v, omega, dt = _core.UnicycleState(0.0, 0.0, 0.0), 0.7, -0.5, 0.01
    half = 0.5 * 1.3 * 0.6 * omega  # the wheel speeds a base of that slip needs
    worst, turn_rates = 0.0, []
    for k in range(1, 501):
        t = k * dt
        state = _core.unicycle_step(state, _core.Command(v, omega), dt)
        ekf.update_wheels(v - half + rng.normal(0, 0.05), v + half + rng.normal(0, 0.05), t)
        if k % 10 == 0:
            seen = _core.Pose2(np.array([state.x, state.y]) + rng.normal(0, 0.02, 2), state.theta)
            assert ekf.update_lio_pose(seen, np.diag([4e-4, 4e-4, 1e-4]), t)
        if t > 1.0:
            worst = max(worst, np.hypot(ekf.estimate.mean[0] - state.x, ekf.estimate.mean[1] - state.y))
            turn_rates.append(ekf.estimate.mean[4])
    assert worst < 0.05
    # The wheels' turn rate taken through the slip: right on average (each reading errs by
    # about 0.09 rad/s).
    assert abs(np.mean(turn_rates) - omega) < 0.02
    jump = _core.Pose2(np.array([state.x + 0.5, state.y]), state.theta)
    assert not ekf.update_lio_pose(jump, np.diag([4e-4, 4e-4, 1e-4]), 5.01)
    assert ekf.last_lio_distance > cfg.estimation.gate


def test_a_slip_below_one_is_a_config_error():
    with pytest.raises(ConfigError, match="estimation.slip"):
        MemnavConfig().replace("estimation.slip", 0.5)
