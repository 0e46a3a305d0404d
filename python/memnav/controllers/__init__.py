"""memnav's local controllers behind one interface (``memnav.controllers.base``): the
paper's MCBF-QP and the baselines of its Table I. ``control.controller`` names the one a
navigator runs."""

from __future__ import annotations

from .base import ControlStep, LocalController, SensorView
from .dwa import DwaLocalController
from .ce_cbf import CeCbfLocalController
from .mcbf import McbfLocalController

__all__ = ["CONTROLLERS", "make_controller", "ControlStep", "LocalController", "SensorView"]

# control.controller -> the class; each is built from a MemnavConfig.
CONTROLLERS = {
    "mcbf": McbfLocalController,
    "dwa": DwaLocalController,
    "ce-cbf": CeCbfLocalController,
}


def make_controller(config) -> LocalController:
    """The controller ``config.control.controller`` names, built from ``config``."""
    return CONTROLLERS[config.control.controller](config)
