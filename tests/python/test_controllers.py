"""The one controller interface: every configured controller exists, and the navigator
hands each scan's view to the controller it runs."""

import numpy as np
import pytest

from memnav import _core
from memnav.config import MemnavConfig, settings
from memnav.controllers import CONTROLLERS, ControlStep
from memnav.geometry import pose_matrix
from memnav.navigator import Navigator


def test_every_choice_of_control_controller_is_a_controller():
    (s,) = [s for s in settings() if s.name == "control.controller"]
    assert set(s.choices) == set(CONTROLLERS)
    for name in s.choices:
        cfg = MemnavConfig().replace("control.controller", name)
        assert CONTROLLERS[name](cfg).name == name


class _Recorder:
    """A controller that keeps what it was given and answers a fixed command."""

    name = "mcbf"

    def __init__(self, config, uses_fields):
        self.uses_fields = uses_fields
        self.views, self.calls = [], []

    def reset(self):
        pass

    def observe(self, view):
        self.views.append(view)

    def follow(self, route):
        raise AssertionError("no route is planned with route.enabled false")

    def step(self, pose, velocity, target, stamp):
        self.calls.append((pose, velocity, np.asarray(target), stamp))
        return ControlStep(0.3, -0.1, _core.ControlOutcome.NOMINAL, None, None, False, "recorded")


@pytest.mark.parametrize("uses_fields", [True, False])
def test_navigator_hands_the_scan_in_the_height_band_to_its_controller(monkeypatch, uses_fields):
    monkeypatch.setitem(CONTROLLERS, "mcbf", lambda cfg: _Recorder(cfg, uses_fields))
    cfg = MemnavConfig().replace("perception.mode", "external").replace("route.enabled", False)
    nav = Navigator(cfg)
    g = cfg.grid
    # Sensor 0.4 m up at (1, 2) facing +y: a floor return, one in the band, one overhead.
    pose = pose_matrix(1.0, 2.0, 0.4, np.pi / 2)
    points = np.array([[2.0, 0.0, -0.4 + 0.5 * g.z_min], [3.0, 1.0, 0.5 * (g.z_min + g.z_max) - 0.4],
                       [2.0, -1.0, g.z_max + 0.5 - 0.4]])
    nav.update_scan(points, pose, 1.5)
    (view,) = nav.controller.views
    np.testing.assert_allclose(view.obstacle_xy, [[0.0, 5.0]], atol=1e-12)  # (3, 1) in the sensor frame
    assert view.stamp == 1.5 and view.grid is nav.grid and view.tracks == []
    assert (view.fields is not None) == uses_fields and (nav.fields is not None) == uses_fields
    cmd = nav.control((1.0, 2.0, 0.0), (0.0, 0.0), (4.0, 2.0), 1.55)
    assert (cmd.v, cmd.omega, cmd.solver_status, cmd.stage, cmd.diagnostics) == (0.3, -0.1, None, None, "recorded")
    np.testing.assert_allclose(nav.controller.calls[0][2], [4.0, 2.0])  # no route: the goal itself
