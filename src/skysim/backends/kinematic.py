"""The paper's single-integrator swarm (u_i = dp_i/dt), vectorised, with an optional lag.

With velocity lag tau > 0 each drone's velocity follows its command as a first-order
system, dv/dt = (cmd - v) / tau. Over one step of dt with the command held (zero-order
hold) the exact solution is

    a      = 1 - exp(-dt / tau)
    v'     = v + (cmd - v) a
    p'     = p + cmd dt + (v - cmd) tau a

and with tau = 0 the drone tracks its command perfectly: v' = cmd, p' = p + cmd dt.
The ground is solid: a drone that would sink below z = 0 stops on it (z = 0, no downward
velocity). All arrays are world frame (X forward, Y left, Z up), row i = drone i.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from skysim.backends.base import BACKENDS
from skysim.config import Config
from skysim.errors import InvalidInput
from skysim.types import SwarmState


@BACKENDS.register("kinematic")
class KinematicBackend:
    """Ideal (or first-order lagged) velocity tracking; build with a `Config` (sim.velocity_lag_s).

    Non-finite command rows are never integrated: they are replaced by zero (hold) and
    counted in `rejected_commands`.
    """

    name = "kinematic"

    def __init__(self, config: Config | None = None, *, velocity_lag_s: float | None = None
                 ) -> None:
        lag = (config or Config()).sim.velocity_lag_s if velocity_lag_s is None else velocity_lag_s
        if not (math.isfinite(lag) and lag >= 0):
            raise InvalidInput(f"velocity_lag_s must be finite and >= 0, got {lag!r}")
        self.velocity_lag_s = float(lag)
        self.rejected_commands = 0
        """Drone commands (rows) replaced by zero because they held NaN or inf, since reset."""
        self._p: np.ndarray | None = None
        self._v = np.zeros((0, 3))
        self._time = 0.0

    @property
    def time(self) -> float:
        """Simulated time since reset, s."""
        return self._time

    @property
    def state(self) -> SwarmState:
        """A copy of the current state: positions (N, 3) m, velocities (N, 3) m/s, world."""
        return SwarmState(self._positions().copy(), self._v.copy(), self._time)

    def reset(self, positions: Any) -> SwarmState:
        """Place drones at rest at positions (N, 3) m, world; time and counters restart at 0."""
        p = np.array(positions, dtype=np.float64)  # always a private copy
        if p.ndim != 2 or p.shape[1] != 3 or p.shape[0] == 0:
            raise InvalidInput(f"positions must have shape (N, 3) with N >= 1, got {p.shape}")
        if not np.isfinite(p).all():
            raise InvalidInput("positions must be finite")
        self._p, self._v = p, np.zeros_like(p)
        self._time, self.rejected_commands = 0.0, 0
        return self.state

    def step(self, velocity_cmds: Any, dt: float) -> SwarmState:
        """Hold velocity_cmds (N, 3) m/s, world, for dt s; return the new state."""
        p = self._positions()
        cmd = np.array(velocity_cmds, dtype=np.float64)  # a copy: bad rows are zeroed here
        if cmd.shape != p.shape:
            raise InvalidInput(f"velocity_cmds must have shape {p.shape}, got {cmd.shape}")
        if not (math.isfinite(dt) and dt > 0):
            raise InvalidInput(f"dt must be finite and > 0 s, got {dt!r}")
        bad = ~np.isfinite(cmd).all(axis=1)
        if bad.any():
            cmd[bad] = 0.0
            self.rejected_commands += int(bad.sum())
        tau = self.velocity_lag_s
        if tau == 0.0:
            p += cmd * dt
            self._v = cmd
        else:
            a = -math.expm1(-dt / tau)  # 1 - exp(-dt/tau), accurate for dt << tau
            p += cmd * dt + (self._v - cmd) * (tau * a)
            self._v += (cmd - self._v) * a
        _stop_on_ground(p, self._v)
        self._time += dt
        return self.state

    def _positions(self) -> np.ndarray:
        if self._p is None:
            raise RuntimeError("KinematicBackend.reset(positions) must be called before use")
        return self._p


def _stop_on_ground(p: np.ndarray, v: np.ndarray) -> None:
    """In place: drones below the ground, p (N, 3) m, rest on it, z = 0 and no downward
    velocity in v (N, 3) m/s."""
    below = p[:, 2] < 0.0
    if below.any():
        p[below, 2] = 0.0
        v[below, 2] = np.maximum(v[below, 2], 0.0)
