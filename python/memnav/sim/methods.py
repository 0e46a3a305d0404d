"""The navigation methods an episode can run, each a row of the paper's Table I: what it
is, and the settings that make it from the configuration given (dotted keys of
``memnav.MemnavConfig``)."""

from __future__ import annotations

from ..config import MemnavConfig

__all__ = ["METHODS", "method_config"]

METHODS = {
    "memnav": ("memnav's full stack: the MCBF-QP steering to the waypoint of the route over the remembered grid, "
               "with yield rows against moving people", {}),
    "mcbf": ("the paper's stage-adaptive MCBF-QP as written: barriers on the GPDF distance, no route, no yield rows",
             {"route.enabled": False, "yielding.enabled": False, "control.barrier_distance": "field"}),
    "cbf": ("the paper's Adaptive CBF ablation: mcbf without the guidance row",
            {"route.enabled": False, "yielding.enabled": False, "control.use_modulation": False,
             "control.barrier_distance": "field"}),
    "dwa": ("the dynamic window approach (Fox et al. 1997) as Nav2's DWB with its default critics on the "
            "remembered grid, following the route planned over that grid as Nav2's planner server gives DWB a path",
            {"control.controller": "dwa", "yielding.enabled": False}),
    "ce-cbf": ("the circulation-embedded CBF-QP baseline (Keyumarsi et al.): a GP of the current scan within "
               "0.5 m, no memory, no route", {"control.controller": "ce-cbf", "route.enabled": False,
                                               "yielding.enabled": False}),
    "mpc-cbf": ("the MPC-CBF baseline [mpc_cbf_ellipse_lidar]: an MPC with discrete CBF rows around Kalman-tracked "
                "ellipses of the current scan, solved by IPOPT (needs memnav[baselines])",
                {"control.controller": "mpc-cbf", "route.enabled": False, "yielding.enabled": False}),
}


def method_config(method: str, config: MemnavConfig) -> MemnavConfig:
    """``config`` with ``method``'s settings; ValueError for a method not in METHODS."""
    if method not in METHODS:
        raise ValueError(f"unknown method '{method}' (known: {', '.join(METHODS)})")
    return config.with_overrides(METHODS[method][1])
