"""The navigation methods an episode can run: what each is, and the settings that make it
from the configuration given (dotted keys of ``memnav.MemnavConfig``). ``METHODS`` are the
rows of the paper's Table I, the default of ``memnav bench``; ``REFERENCE_METHODS`` are the
reference rows of other protocols (CrowdNav's ORCA robot), which can be named but are not
run by default."""

from __future__ import annotations

from ..config import MemnavConfig

__all__ = ["METHODS", "REFERENCE_METHODS", "KNOWN_METHODS", "method_config"]

METHODS = {
    "memnav": ("memnav's full stack: the MCBF-QP steering to the waypoint of the route over the remembered grid, "
               "with yield rows against moving people and the people preview choosing its nominal command", {}),
    "mcbf": ("the paper's stage-adaptive MCBF-QP as written: its heading-augmented barriers on the GPDF distance "
             "and no others, no route, no yield rows",
             {"route.enabled": False, "yielding.enabled": False, "preview.enabled": False,
              "control.barrier_distance": "field", "control.barrier": "heading_augmented",
              "control.stopping_rows": False, "stages.dynamic_people_only": False}),
    "cbf": ("the paper's Adaptive CBF ablation: mcbf without the guidance row",
            {"route.enabled": False, "yielding.enabled": False, "preview.enabled": False,
             "control.use_modulation": False, "control.barrier_distance": "field",
             "control.barrier": "heading_augmented", "control.stopping_rows": False,
             "stages.dynamic_people_only": False}),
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


REFERENCE_METHODS = {
    "orca": ("a robot driven by ORCA among the people's tracks, blind to static geometry: CrowdNav's reference row "
             "(needs memnav[baselines])",
             {"control.controller": "orca", "route.enabled": False, "yielding.enabled": False}),
}
KNOWN_METHODS = {**METHODS, **REFERENCE_METHODS}


def method_config(method: str, config: MemnavConfig) -> MemnavConfig:
    """``config`` with ``method``'s settings; ValueError for a method not in KNOWN_METHODS."""
    if method not in KNOWN_METHODS:
        raise ValueError(f"unknown method '{method}' (known: {', '.join(KNOWN_METHODS)})")
    return config.with_overrides(KNOWN_METHODS[method][1])
