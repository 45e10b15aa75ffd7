"""Touchdown and motor stop: the onboard landing logic of the quadrotor backend (pure numpy).

The ground plane lies one collision radius below z = 0 (see `model`), so a drone resting
on it has its centre at z = 0, the ground level of the planners' landing goals, the guard
and the kinematic backend. Per 20 Hz command, world frame, row i = drone i:

- touchdown: a flying drone within TOUCHDOWN_HEIGHT_M of the ground, commanded down and not
  sideways (a landing: the guard lets no other plan put a goal this low), descends at least
  TOUCHDOWN_SPEED_MPS, so the last centimetres do not creep like the filter's P law;
- motor stop: a flying drone within LANDED_HEIGHT_M of the ground, slower than
  LANDED_SPEED_MPS and not commanded up or sideways (down, or to rest) has landed: its
  motors stop (thrust 0) and it rests on the ground;
- restart: a drone with its motors off starts them when commanded up faster than
  TAKEOFF_CMD_MPS or sideways faster than SIDEWAYS_CMD_MPS (a far goal a little higher
  is mostly sideways); being held at rest or pushed down leaves it resting.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

TOUCHDOWN_HEIGHT_M = 0.1
"""Below this a drone commanded down flies its final descent, m (the goal tolerance)."""
TOUCHDOWN_SPEED_MPS = 0.15
"""The final descent is at least this fast, m/s."""
LANDED_HEIGHT_M = 0.03
"""A drone whose centre is this close to the ground may land, m."""
LANDED_SPEED_MPS = 0.1
"""... if it is slower than this, m/s."""
SIDEWAYS_CMD_MPS = 0.05
"""A horizontal command above this is a request to move, never to land, m/s."""
TAKEOFF_CMD_MPS = 0.05
"""A resting drone commanded up faster than this starts its motors, m/s."""


class LandingPhase(NamedTuple):
    """One control tick's decision. motors_on: (N,) bool, the motors that run this tick;
    command: (N, 3) m/s world, what the onboard loop flies; ground_ok: (N,) bool, drones
    whose contact with the ground is intended this tick (resting, touching down, lifting
    off), not a crash."""

    motors_on: np.ndarray
    command: np.ndarray
    ground_ok: np.ndarray


def landing_phase(motors_on: np.ndarray, z: np.ndarray, speed: np.ndarray, cmd: np.ndarray
                  ) -> LandingPhase:
    """The `LandingPhase` of drones with motors_on (N,) bool, heights z (N,) m and speeds
    (N,) m/s, world, given the commands cmd (N, 3) m/s (see the module docstring)."""
    on = motors_after(motors_on, z, speed, cmd)
    command = landing_command(cmd, z, on)
    lifting = (z <= LANDED_HEIGHT_M) & (cmd[:, 2] > 0.0)
    touchdown = on & (z <= TOUCHDOWN_HEIGHT_M) & (command[:, 2] < 0.0) & _still(cmd)
    return LandingPhase(on, command, ~on | lifting | touchdown)


def landing_command(cmd: np.ndarray, z: np.ndarray, motors_on: np.ndarray) -> np.ndarray:
    """The command the onboard loop flies, (N, 3) m/s world: ``cmd`` (N, 3) m/s with the
    touchdown descent for flying drones at heights z (N,) m; motors_on: (N,) bool."""
    down = motors_on & (z <= TOUCHDOWN_HEIGHT_M) & (cmd[:, 2] < 0.0) & _still(cmd)
    if not down.any():
        return cmd
    out = cmd.copy()
    out[down, 2] = np.minimum(out[down, 2], -TOUCHDOWN_SPEED_MPS)
    return out


def motors_after(motors_on: np.ndarray, z: np.ndarray, speed: np.ndarray,
                 cmd: np.ndarray) -> np.ndarray:
    """Which motors run next, (N,) bool: motors_on (N,) bool now, heights z (N,) m, speeds
    (N,) m/s and commands cmd (N, 3) m/s, world (see the module docstring)."""
    landed = (motors_on & (z <= LANDED_HEIGHT_M) & (speed <= LANDED_SPEED_MPS)
              & (cmd[:, 2] <= TAKEOFF_CMD_MPS) & _still(cmd))
    restart = ~motors_on & ((cmd[:, 2] > TAKEOFF_CMD_MPS) | ~_still(cmd))
    return (motors_on & ~landed) | restart


def _still(cmd: np.ndarray) -> np.ndarray:
    """(N,) bool: no horizontal motion asked for in cmd (N, 3) m/s."""
    return np.hypot(cmd[:, 0], cmd[:, 1]) <= SIDEWAYS_CMD_MPS
