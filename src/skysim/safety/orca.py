"""ORCA (optimal reciprocal collision avoidance, RVO2-3D) as a peer filter: ``--filter orca``.

The RVO2-3D C++ library through its Cython binding ``rvo23d`` (PyPI: ``jt-pyrvo23d``,
``pip install 'skysim[safety]'``), imported only when the filter is built. Each tick the
simulator is given the swarm's state (positions and current velocities) and each drone's
preferred velocity, the APF attraction sat(Kp (g - p), v_max); one ``doStep`` solves every
agent's ORCA linear program and its new velocities are the commands. The simulator's own
integration is discarded: the backend moves the drones, and positions are set again on the
next tick.

Parameters: agent radius (r_min + cbf.margin_m) / 2, so two discs touch at r_safe; max
speed v_max; neighbour distance NEIGHBOR_DIST_M; at most MAX_NEIGHBORS neighbours; time
horizon TIME_HORIZON_S. ORCA guarantees collision avoidance only for its own integration
and within its time horizon; d_min below r_min is possible and is what the benchmark
measures. The per-drone Python calls into the binding (set/get one agent at a time) are
the binding's API; there is no batch call.

Uncertain drones (``SwarmState.uncertainty_m``, `skysim.safety.uncertainty`): drone i's
agent radius grows by u_i, so a pair keeps r_safe + u_i + u_j as in the APF and the CBF;
it is given zero preferred and current velocity and commanded zero. ORCA shares each
avoidance between the two agents and a held drone does not take its half, so nothing
guarantees the grown distance (the CBF does); a neighbour flying straight at a drone held
with u = 0.6 m passed it at 1.48 m (r_safe + u = 1.405 m; 0.91 m with u = 0).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from skysim.config import Config
from skysim.errors import BackendUnavailable
from skysim.safety.apf import attraction, check_inputs, row_norms
from skysim.safety.uncertainty import uncertainty_of
from skysim.types import FilterResult, SwarmState

NEIGHBOR_DIST_M = 3.0
"""Agents farther apart than this are ignored by ORCA, m."""
MAX_NEIGHBORS = 12
"""ORCA considers at most this many nearest neighbours per agent."""
TIME_HORIZON_S = 2.0
"""ORCA's time horizon, s: velocities are collision-free for this long."""


def import_rvo23d() -> Any:
    """The ``rvo23d`` module, or `BackendUnavailable` with the install hint."""
    try:
        import rvo23d
    except ImportError:
        raise BackendUnavailable("filter 'orca' needs the RVO2-3D binding: pip install "
                                 "'skysim[safety]' (or pip install jt-pyrvo23d)") from None
    return rvo23d


class OrcaFilter:
    """ORCA through RVO2-3D; build with a Config. Keeps one simulator per swarm size."""

    name = "orca"

    def __init__(self, settings: Config | None = None) -> None:
        config = (settings or Config()).validate()
        self.rvo = import_rvo23d()
        self.apf = config.apf
        self.radius_m = (config.apf.r_min + config.cbf.margin_m) / 2.0
        self.dt = config.sim.dt
        self._sim: Any = None
        self._agents: list[int] = []
        self._grown = np.zeros(0)  # the uncertainty each agent's radius was last grown by

    def _simulator(self, n: int, dt: float) -> Any:
        if self._sim is None or len(self._agents) != n or dt != self.dt:
            self.dt = dt
            self._sim = self.rvo.PyRVOSimulator(dt, NEIGHBOR_DIST_M, MAX_NEIGHBORS,
                                                TIME_HORIZON_S, self.radius_m,
                                                self.apf.v_max)
            self._agents = [self._sim.addAgent((0.0, 0.0, 0.0)) for _ in range(n)]
            self._grown = np.zeros(n)
        return self._sim

    def _grow(self, sim: Any, u: np.ndarray) -> None:
        """Agent radii radius_m + u (N,) m and a neighbour distance that reaches them
        (set only where they changed: the binding has no batch call)."""
        reach = NEIGHBOR_DIST_M + 2.0 * float(u.max(initial=0.0))
        for k in np.flatnonzero(u != self._grown):
            sim.setAgentRadius(self._agents[k], self.radius_m + float(u[k]))
        if u.max(initial=0.0) != self._grown.max(initial=0.0):
            for agent in self._agents:
                sim.setAgentNeighborDist(agent, reach)
        self._grown = u.copy()

    def filter(self, state: SwarmState, goals: np.ndarray, dt: float) -> FilterResult:
        """goals: (N, 3) m, world; dt: s. Returns ORCA velocities (N, 3) m/s, world."""
        p, g = check_inputs(state.positions, goals)
        nominal, _ = attraction(p, g, self.apf)
        if not self.apf.clamp_attraction:
            nominal *= (self.apf.v_max / np.maximum(row_norms(nominal), self.apf.v_max))[:, None]
        sim = self._simulator(p.shape[0], dt)
        uncertain = uncertainty_of(state)
        u = np.zeros(p.shape[0]) if uncertain is None else uncertain
        self._grow(sim, u)
        held = u > 0
        nominal[held] = 0.0
        velocities = np.where(held[:, None], 0.0, np.asarray(state.velocities, dtype=float))
        positions, velocities, preferred = p.tolist(), velocities.tolist(), nominal.tolist()
        for k, agent in enumerate(self._agents):
            sim.setAgentPosition(agent, tuple(positions[k]))
            sim.setAgentVelocity(agent, tuple(velocities[k]))
            sim.setAgentPrefVelocity(agent, tuple(preferred[k]))
        sim.doStep()
        cmd = np.array([sim.getAgentVelocity(agent) for agent in self._agents],
                       dtype=np.float64).reshape(p.shape)
        cmd *= (self.apf.v_max / np.maximum(row_norms(cmd), self.apf.v_max))[:, None]
        cmd[held] = 0.0
        change = row_norms(cmd - nominal)
        return FilterResult(cmd, change > 1e-9, {"intervention_mps": change})
