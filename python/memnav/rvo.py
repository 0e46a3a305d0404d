"""RVO2, the library of ORCA (van den Berg et al. 2011), from the PyPI package ``pyrvo``
(``pip install 'memnav[baselines]'``): the agent parameters and the preferred velocity that
the simulator's ORCA people and the ORCA robot share."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["OrcaAgentParams", "import_pyrvo", "preferred_velocity", "add_agent"]


@dataclass(frozen=True)
class OrcaAgentParams:
    """RVO2's per-agent parameters, CrowdNav's values for its people.

    ``neighbor_dist`` [m]: others farther than this are ignored; ``max_neighbors``: at most
    this many are taken into account; ``time_horizon`` [s]: velocities are collision-free
    with other agents for this long; ``time_horizon_obst`` [s]: the same with static
    obstacles; ``radius_pad`` [m]: added to an agent's radius in RVO2, so that the velocity
    it picks keeps the discs just apart."""

    neighbor_dist: float = 10.0
    max_neighbors: int = 10
    time_horizon: float = 5.0
    time_horizon_obst: float = 5.0
    radius_pad: float = 0.01


def import_pyrvo():
    """The ``pyrvo`` module; RuntimeError saying how to install it when it is missing."""
    try:
        import pyrvo
    except ImportError as e:
        raise RuntimeError("ORCA needs the PyPI package pyrvo: pip install 'memnav[baselines]'") from e
    return pyrvo


def add_agent(sim, params: OrcaAgentParams, position, velocity, radius: float, max_speed: float) -> int:
    """Adds an agent of ``radius`` [m] (RVO2 gets it plus ``params.radius_pad``) at
    ``position`` [m] moving at ``velocity`` [m/s], at most ``max_speed`` [m/s], to the RVO2
    simulator ``sim``; returns its index."""
    return sim.add_agent(tuple(map(float, position)), params.neighbor_dist, params.max_neighbors,
                         params.time_horizon, params.time_horizon_obst, radius + params.radius_pad, max_speed,
                         tuple(map(float, velocity)))


def preferred_velocity(position: np.ndarray, goal: np.ndarray, speed: float) -> np.ndarray:
    """Toward ``goal`` at ``speed`` [m/s], or at the remaining distance per second [m/s] when
    that is less."""
    to_goal = np.asarray(goal, float) - np.asarray(position, float)
    distance = float(np.linalg.norm(to_goal))
    return to_goal if distance <= speed else to_goal * (speed / distance)
