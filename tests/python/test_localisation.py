"""The simulated robot's pose estimate: the truth's stays the truth, and the EKF fed by the
simulated LIO and slipping wheels follows the robot through dropouts and relocalisation
jumps; in closed loop on it the robot still reaches its goals without touching anything."""

import math

import numpy as np
import pytest

from memnav import _core
from memnav.config import ConfigError, MemnavConfig
from memnav.sim.localisation import EkfLocalisation, Localisation, localisation_for
from memnav.sim.runner import run_episode
from memnav.sim.world import SimWorld


def _drive(localisation, seconds: float, dt: float = 0.05):
    """A robot on a figure of eight at 0.8 m/s; the position errors of the estimate [m]."""
    state, last, errors = _core.UnicycleState(1.0, 2.0, 0.3), _core.Command(0.0, 0.0), []
    for k in range(int(round(seconds / dt))):
        t = k * dt
        x, y, _ = localisation.pose(t, state, last)
        errors.append(math.hypot(x - state.x, y - state.y))
        last = _core.Command(0.8, 0.6 * math.copysign(1.0, math.sin(0.1 * t)))
        state = _core.unicycle_step(state, last, dt)
    return np.asarray(errors)


def test_the_truth_without_noise_is_the_true_pose():
    cfg = MemnavConfig()
    loc = localisation_for(cfg, 0, (1.0, 2.0, 0.3), np.random.default_rng(0))
    assert type(loc) is Localisation
    state = _core.UnicycleState(1.0, 2.0, 0.3)
    assert loc.pose(0.0, state, _core.Command(0.0, 0.0)) == (1.0, 2.0, 0.3)


def test_the_ekf_follows_the_robot_through_lio_dropouts_and_refuses_its_jumps():
    # Six dropouts and three relocalisations a minute, over five minutes.
    cfg = MemnavConfig().with_overrides({"sim.localisation": "ekf", "sim.lio_dropouts": 6.0, "sim.lio_jumps": 3.0})
    loc = localisation_for(cfg, 3, (1.0, 2.0, 0.3), np.random.default_rng(0))
    assert isinstance(loc, EkfLocalisation)
    errors = _drive(loc, 300.0)
    # A wrong relocalisation puts the LIO 0.5 m off for 2 s: the gate refuses it, and the
    # estimate keeps within the LIO's own drift (about 9 cm after 5 min) and the 2 s of dead
    # reckoning. With the gate open it follows each jump (0.41-0.53 m on seeds 3-5).
    assert loc.refused > 0
    assert np.median(errors) < 0.15
    assert errors.max() < 0.3


def test_the_ekf_on_wheels_that_slip_more_than_it_thinks_drifts_in_a_dropout():
    # The filter's slip is what keeps dead reckoning on the arc: with the simulated base's
    # slip it stays within a few centimetres over a 3 s dropout; with slip 1 it does not.
    def worst_error(ekf_slip: float) -> float:
        cfg = MemnavConfig().with_overrides({"sim.localisation": "ekf", "sim.lio_dropouts": 0.0, "sim.lio_jumps": 0.0,
                                             "sim.lio_rate": 0.2, "estimation.slip": ekf_slip})
        return float(_drive(localisation_for(cfg, 0, (1.0, 2.0, 0.3), np.random.default_rng(0)), 4.9).max())

    calibrated, unicycle = worst_error(1.5), worst_error(1.0)
    assert calibrated < 0.05
    assert unicycle > 10.0 * calibrated


def test_a_dropout_shorter_than_its_own_minimum_is_a_config_error():
    with pytest.raises(ConfigError, match="lio_dropout_min"):
        MemnavConfig().with_overrides({"sim.lio_dropout_min": 4.0})


@pytest.mark.slow
@pytest.mark.parametrize("world_name,scenario", [("hospital", s) for s in ("H1", "H2", "H3", "H4", "H5", "H6")] +
                         [("warehouse", "W1"), ("warehouse", "W2")])
def test_on_the_ekfs_pose_the_robot_reaches_its_goal_without_touching_anything(world_name, scenario):
    cfg = MemnavConfig().with_overrides({"sim.localisation": "ekf"})
    ep = run_episode(SimWorld.builtin(world_name), scenario, people=False, perception="sim-truth", config=cfg)
    m = ep.metrics
    assert m["success"], f"stopped at {ep.states[-1].round(2)}"
    assert m["static_collisions"] == 0
    assert 0.0 < m["pose_error"]["median_m"] < 0.1
