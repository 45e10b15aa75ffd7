"""A Gazebo stand-in: N simulated drones that speak the paper's topics.

Every 1/rate s it takes the latest ``/{name}/cmd_vel`` of each drone, integrates it with
the kinematic backend (optionally with a first-order velocity lag) and publishes
``/{name}/odom``. A drone whose last command is older than ``cmd_timeout_s`` gets zero
velocity, as real flight stacks do. Runs until ``duration_s`` or SIGTERM / Ctrl-C.

Each drone holds a fixed heading, ``yaw_rad`` (N,) rad (default 0). With
``cmd_vel_frame = "body"`` (Gazebo's and the Crazyflie's velocity controllers) a command
is read in the drone's heading frame and turned by +yaw into world; the odometry carries
the heading as its orientation and the twist in the child (body) frame, as nav_msgs
defines it. At yaw 0 the frames coincide.

``silence`` windows (drone index or None for all, start s, end s, from the stand-in's
start) stop a drone's odometry meanwhile while it keeps flying: a lost radio link, for
trying the bridge's odometry watchdog.
"""

from __future__ import annotations

import math
import signal
import time
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from skysim.backends.kinematic import KinematicBackend
from skysim.frames import from_yaw, yaw_rotate

CMD_TIMEOUT_S = 0.5
"""A command older than this is dropped (the drone stops), s."""
Silence = tuple[int | None, float, float]
"""A window without odometry: drone index (None: all), start s, end s."""


def run_standin(link: Any, start_positions: np.ndarray, *, rate_hz: float = 50.0,
                velocity_lag_s: float = 0.0, duration_s: float | None = None,
                cmd_timeout_s: float = CMD_TIMEOUT_S,
                should_stop: Callable[[], bool] = lambda: False,
                yaw_rad: Any = 0.0, cmd_vel_frame: str = "body",
                silence: Sequence[Silence] = ()) -> int:
    """Simulate until ``duration_s`` (None: forever) or ``should_stop()``; returns the number
    of steps. link: a `skysim.ros2.dds.DdsDroneLink` (poll_cmd_vel, publish_odometry).
    start_positions: (N, 3) m, world. yaw_rad: (N,) or one heading, rad. cmd_vel_frame:
    "body" or "world"; silence: windows without odometry (see the module docstring)."""
    backend = KinematicBackend(velocity_lag_s=velocity_lag_s)
    state = backend.reset(start_positions)
    n, dt = state.n, 1.0 / rate_hz
    yaw = np.broadcast_to(np.asarray(yaw_rad, dtype=np.float64), (n,)).copy()
    attitude = from_yaw(yaw)
    cmds = np.zeros((n, 3))  # the latest cmd_vel of each drone, in cmd_vel_frame
    last = np.full(n, -math.inf)
    began = deadline = time.monotonic()
    steps = 0

    def publish() -> None:
        quiet = silent(silence, n, time.monotonic() - began)
        if not quiet.all():
            link.publish_odometry(state.time_s, state.positions,
                                  yaw_rotate(state.velocities, -yaw), attitude,
                                  only=np.flatnonzero(~quiet).tolist() if quiet.any() else None)

    publish()
    while not should_stop() and (duration_s is None or time.monotonic() - began < duration_s):
        now = time.monotonic()
        for i, v in enumerate(link.poll_cmd_vel()):
            if v is not None and np.isfinite(v).all():
                cmds[i], last[i] = v, now
        cmds[now - last > cmd_timeout_s] = 0.0
        state = backend.step(yaw_rotate(cmds, yaw) if cmd_vel_frame == "body" else cmds, dt)
        publish()
        steps += 1
        deadline = max(deadline + dt, time.monotonic() - dt)
        time.sleep(max(0.0, deadline - time.monotonic()))
    return steps


def silent(windows: Sequence[Silence], n: int, t_s: float) -> np.ndarray:
    """(n,) bool: the drones whose odometry a window (drone or None for all, start s,
    end s) silences at t_s s."""
    quiet = np.zeros(n, dtype=bool)
    for drone, start, end in windows:
        if start <= t_s < end:
            quiet[slice(None) if drone is None else drone] = True
    return quiet


def stop_on_sigterm() -> Callable[[], bool]:
    """A ``should_stop`` that turns True on SIGTERM (so the process exits cleanly)."""
    flag = {"stop": False}

    def handler(signum: int, frame: object) -> None:
        flag["stop"] = True

    signal.signal(signal.SIGTERM, handler)
    return lambda: flag["stop"]
