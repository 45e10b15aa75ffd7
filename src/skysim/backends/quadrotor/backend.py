"""The quadrotor backend: the thin stateful shell around MuJoCo and the onboard cascade.

Each 20 Hz `step` holds the safety filter's velocity commands (N, 3) m/s, world, and runs
physics_hz / 20 MuJoCo steps; before each, the attitude/rate loop and mixer write the motor
commands, and every physics_hz / velocity_loop_hz steps the velocity loop sets a new
attitude and thrust target (see `controller`; the hot loop runs its fused forms,
`FusedCascade` and `FusedVelocityLoop`, the same laws in fewer numpy calls). Contacts found
by the engine are counted per physics step. The state returned is the odometry the filter
sees: with disturbances on it is noisy and late; `true_state` is the engine's. Drones may
rest on the ground with their motors off (`motors_on`): those starting at z = 0, and those
that land; `landing` decides each tick when motors stop and start again.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence
from typing import Any

import mujoco
import numpy as np

from skysim.backends.quadrotor import controller as ctl
from skysim.backends.quadrotor import disturbances as dist
from skysim.backends.quadrotor.airframe import load_airframe
from skysim.backends.quadrotor.contacts import ContactCounter
from skysim.backends.quadrotor.landing import LANDED_HEIGHT_M, TOUCHDOWN_HEIGHT_M, landing_phase
from skysim.backends.quadrotor.model import Box, swarm_xml
from skysim.config import Config
from skysim.errors import InvalidInput
from skysim.frames import from_wxyz
from skysim.types import SwarmState


class QuadrotorBackend:
    """N Crazyflies on MuJoCo, tracking world-frame velocity commands like the firmware."""

    name = "quadrotor"

    def __init__(self, config: Config | None = None, gains: ctl.Gains | None = None,
                 obstacles: Sequence[Box] = ()) -> None:
        self.config = config or Config()
        self.obstacles = tuple(obstacles)
        self.params = self.config.quadrotor
        self.params.validate()
        self.frame = load_airframe(self.params.airframe)
        self.tables = ctl.make_tables(self.frame, gains)
        self._every = max(1, round(self.params.physics_hz / self.params.velocity_loop_hz))
        self.rejected_commands = 0
        self._model: Any = None
        self._time = 0.0

    # --- the Backend protocol -------------------------------------------------------
    @property
    def time(self) -> float:
        """Simulated time since reset, s."""
        return self._time

    def reset(self, positions: Any) -> SwarmState:
        """Build the model with drones at rest at positions (N, 3) m, world; time = 0.
        Drones within LANDED_HEIGHT_M of the ground rest on it, motors off; the others
        hover, motors spun up."""
        p = np.array(positions, dtype=np.float64)
        if p.ndim != 2 or p.shape[1] != 3 or p.shape[0] == 0 or not np.isfinite(p).all():
            raise InvalidInput(f"positions must be finite with shape (N, 3), N >= 1, "
                               f"got {p.shape}")
        if (p[:, 2] < 0.0).any():
            raise InvalidInput(f"positions must be at or above the ground (z >= 0 m), got "
                               f"z = {p[:, 2].min():g} m")
        n, hz = len(p), self.params.physics_hz
        self._model = mujoco.MjModel.from_xml_string(swarm_xml(self.frame, p, hz,
                                                                   self.obstacles))
        self._data = mujoco.MjData(self._model)
        self._rng = np.random.default_rng(self.params.seed)
        mujoco.mj_forward(self._model, self._data)
        self._views(n)
        self._on = p[:, 2] > LANDED_HEIGHT_M
        motor_rows = np.zeros((n, 4))
        motor_rows[self._on] = self.frame.weight_n / 4.0  # spun up to hover, N
        self._motors = motor_rows.T  # (4, N) view, as the controller's layout
        gain_rows = (dist.thrust_gains(n, self.params.thrust_mismatch, self._rng)
                     if self.params.thrust_mismatch else None)
        self._gains = gain_rows.T if gain_rows is not None else None
        alpha = -math.expm1(-1.0 / (hz * max(self.frame.motor_tau_s, 1e-9)))
        self._cascade = ctl.FusedCascade(
            self.tables, self._data.xmat[1:n + 1], self._qvel_rows, motor_rows,
            self._data.qfrc_applied.reshape(n, 6), alpha, gain_rows, self._external)
        self._time, self._steps, self.rejected_commands = 0.0, 0, 0
        self._cmd = np.zeros((n, 3))
        self._velocity = ctl.FusedVelocityLoop(self.tables, n, self._every / hz)
        self._gust = np.zeros((3, n))
        self._wind = np.asarray(self.params.wind_mps, dtype=np.float64).reshape(3, 1)
        self._thrust = np.full(n, self.frame.weight_n)
        self._cascade.set_motors(self._on)
        self.contacts = ContactCounter(self._model.geom_bodyid - 1,
                                       self._model.geom("ground").id)
        self.contacts.set_ground_ok(~self._on)
        self._near_ground = True  # until a tick finds every drone flying high enough
        lag = round(self.params.odometry_latency_s * self.config.sim.rate_hz)
        self._history: deque[SwarmState] = deque(maxlen=lag + 1)
        return self._observe()

    def step(self, velocity_cmds: Any, dt: float) -> SwarmState:
        """Hold velocity_cmds (N, 3) m/s, world, for dt s; return the odometry."""
        cmd = self._command(velocity_cmds, dt)
        if self.params.gust_std_mps:
            self._gust = dist.gust_step(self._gust, dt, self.params.gust_time_s,
                                        self.params.gust_std_mps, self._rng)
        self._time += dt
        self._advance(self._landing(cmd),
                      round(self._time * self.params.physics_hz) - self._steps)
        return self._observe()

    # --- what else a user may read ----------------------------------------------------
    @property
    def true_state(self) -> SwarmState:
        """The engine's state (no noise, no latency): positions, velocities (N, 3), world;
        orientations (N, 4) quaternions (x, y, z, w), body to world."""
        return SwarmState(self._qpos_rows[:, :3].copy(), self._qvel_rows[:, :3].copy(),
                          self._time, orientations=from_wxyz(self._qpos_rows[:, 3:7]))

    @property
    def motors_on(self) -> np.ndarray:
        """(N,) bool: True where drone i's motors run; False while it rests on the ground
        (started there, or landed) until it is commanded up."""
        return self._on.copy()

    @property
    def rotations(self) -> np.ndarray:
        """(N, 9) body-to-world rotation matrices, row-major (as of the last step's start)."""
        return self._rot.T.copy()

    @property
    def motor_thrusts(self) -> np.ndarray:
        """(N, 4) N: the thrust each motor produced in the last physics step (with its
        mismatch, if any)."""
        motors = self._motors * self._gains if self._gains is not None else self._motors
        return motors.T.copy()

    @property
    def collective_thrust(self) -> np.ndarray:
        """(N,) N: the thrust the velocity loop last asked for."""
        return self._thrust.copy()

    def diagnostics(self) -> dict[str, Any]:
        """JSON-able backend settings and the engine's contact counts (for metrics.json)."""
        p = self.params
        return {"backend_settings": {
                    "airframe": p.airframe, "airframe_name": self.frame.name,
                    "physics_hz": p.physics_hz, "velocity_loop_hz": p.velocity_loop_hz,
                    "engine": f"MuJoCo {mujoco.__version__}",
                    "thrust_to_weight": round(self.frame.thrust_to_weight, 3),
                    "tilt_max_deg": self.tables.gains.tilt_max_deg,
                    "disturbances": {k: getattr(p, k) for k in _DISTURBANCES},
                    "rejected_commands": self.rejected_commands},
                "contacts": self.contacts.summary(),
                "motors_off": np.flatnonzero(~self._on).tolist()}

    # --- internals -------------------------------------------------------------------
    def _views(self, n: int) -> None:
        d = self._data
        # component-major views of MuJoCo's buffers (see controller): (k, N), no copies
        self._qpos_rows, self._qvel_rows = d.qpos.reshape(n, 7), d.qvel.reshape(n, 6)
        self._rot = d.xmat[1:n + 1].reshape(n, 9).T
        self._qvel = self._qvel_rows.T
        # air and downwash forces (3, N), world, held over a velocity-loop period and added
        # to the free joint's linear generalized force: the centre of mass is the joint's
        # origin, so that equals xfrc_applied, whose per-body Jacobians cost a fifth of mj_step
        self._external = np.zeros((n, 6))  # [force, world; torque 0] per drone
        self._force = self._external[:, :3].T
        self._bias = np.zeros((4, n))

    def _command(self, velocity_cmds: Any, dt: float) -> np.ndarray:
        if self._model is None:
            raise RuntimeError("QuadrotorBackend.reset(positions) must be called before use")
        cmd = np.array(velocity_cmds, dtype=np.float64)
        if cmd.shape != self._cmd.shape:
            raise InvalidInput(f"velocity_cmds must have shape {self._cmd.shape}, "
                               f"got {cmd.shape}")
        if not (math.isfinite(dt) and dt > 0):
            raise InvalidInput(f"dt must be finite and > 0 s, got {dt!r}")
        bad = ~np.isfinite(cmd).all(axis=1)
        self.rejected_commands += int(bad.sum())
        if self.params.command_drop_rate:
            bad |= dist.dropped(len(cmd), self.params.command_drop_rate, self._rng)
        cmd[bad] = self._cmd[bad]  # a missed or bad command: keep flying the last one
        self._cmd = cmd
        return cmd

    def _landing(self, cmd: np.ndarray) -> np.ndarray:
        """Stop and start motors for this tick (see `landing`); the command to fly (N, 3)."""
        z = self._qpos_rows[:, 2]
        if self._on.all() and z.min() > TOUCHDOWN_HEIGHT_M:  # all flying: nothing to decide
            if self._near_ground:
                self.contacts.set_ground_ok(np.zeros(len(z), dtype=bool))
                self._near_ground = False
            return cmd
        self._near_ground = True
        v = self._qvel_rows[:, :3]
        phase = landing_phase(self._on, z, np.sqrt(np.einsum("nk,nk->n", v, v)), cmd)
        if (phase.motors_on != self._on).any():
            self._on = phase.motors_on
            self._cascade.set_motors(self._on)
        if not self._on.all():
            self._velocity.integral[:, ~self._on] = 0.0  # no wind-up while resting
        self.contacts.set_ground_ok(phase.ground_ok)
        return phase.command

    def _advance(self, cmd: np.ndarray, steps: int) -> None:
        model, data, every = self._model, self._data, self._every
        mj_step, cascade, count = mujoco.mj_step, self._cascade.step, self.contacts.count
        velocity_loop, done = self._velocity_loop, self._steps
        k, end = done, done + steps
        while k < end:
            if k % every == 0:
                velocity_loop(cmd)
            # run to the next velocity-loop tick (or the end) without the modulo test
            for _ in range(min(end, k + every - k % every) - k):
                cascade()
                mj_step(model, data)
                if data.ncon:
                    count(data)
            k = min(end, k + every - k % every)
        self._steps = end

    def _velocity_loop(self, cmd: np.ndarray) -> None:
        v = self._qvel[:3]
        self._bias, self._thrust = self._velocity(cmd.T, v, self._rot)
        self._cascade.set_bias(self._bias)
        force = dist.air_force(v, self._wind, self._gust, self.frame.drag_coeff_n_s_per_m)
        if self.params.downwash:
            force += dist.downwash_force(self._qpos_rows[:, :3], self._thrust).T
        self._force[:] = force

    def _observe(self) -> SwarmState:
        self._history.append(self.true_state)
        state = self._history[0]
        std = self.params.odometry_noise_m
        if not std:
            return SwarmState(state.positions, state.velocities, self._time,
                              orientations=state.orientations)
        p, v = dist.noisy_odometry(state.positions, state.velocities, std, self._rng)
        return SwarmState(p, v, self._time, orientations=state.orientations)


_DISTURBANCES = ("odometry_noise_m", "odometry_latency_s", "command_drop_rate", "wind_x_mps",
                 "wind_y_mps", "gust_std_mps", "gust_time_s", "thrust_mismatch", "downwash",
                 "seed")
