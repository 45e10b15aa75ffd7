"""Test helper: fly a swarm through a safety filter until everyone is home."""

from __future__ import annotations

import numpy as np
from scipy.spatial.distance import pdist

from skysim.backends.kinematic import KinematicBackend
from skysim.config import Config
from skysim.types import SwarmState


def fly_home(safety, start: np.ndarray, goals: np.ndarray, config: Config,
             seconds: float = 120.0) -> tuple[SwarmState, float, set[str]]:
    """Fly start -> goals (N, 3) m on the kinematic backend until every drone is within
    the goal tolerance or ``seconds`` pass; returns the last state, the smallest pair
    distance flown, m, and the set of ``info["routes"]`` notes seen."""
    backend = KinematicBackend(velocity_lag_s=0.0)
    state, dt = backend.reset(start), config.sim.dt
    closest, notes = np.inf, set()
    for _ in range(int(seconds / dt)):
        result = safety.filter(state, goals, dt)
        notes.add(result.info["routes"])
        state = backend.step(result.velocities, dt)
        closest = min(closest, float(pdist(state.positions).min()))
        if np.linalg.norm(state.positions - goals, axis=1).max() <= config.sim.goal_tolerance_m:
            break
    return state, closest, notes
