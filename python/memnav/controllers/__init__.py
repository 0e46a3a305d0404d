"""memnav's local controllers behind one interface (``memnav.controllers.base``): the
paper's MCBF-QP, the baselines of its Table I, and the ORCA robot of CrowdNav's protocol. ``control.controller`` names the one a
navigator runs."""

from __future__ import annotations

from .base import ControlStep, LocalController, SensorView
from .ce_cbf import CeCbfLocalController
from .dwa import DwaLocalController
from .mcbf import McbfLocalController
from .mpc_cbf import MpcCbfLocalController
from .orca import OrcaLocalController

__all__ = ["CONTROLLERS", "make_controller", "ControlStep", "LocalController", "SensorView"]

# control.controller -> the class; each is built from a MemnavConfig.
CONTROLLERS = {
    "mcbf": McbfLocalController,
    "dwa": DwaLocalController,
    "ce-cbf": CeCbfLocalController,
    "mpc-cbf": MpcCbfLocalController,
    "orca": OrcaLocalController,
}


def make_controller(config) -> LocalController:
    """The controller ``config.control.controller`` names, built from ``config``."""
    return CONTROLLERS[config.control.controller](config)
