"""The ROS 2 backend: drones that live elsewhere (Gazebo, real Crazyflies), driven by topics.

``step(cmds, dt)`` publishes one ``/{name}/cmd_vel`` Twist per drone, waits out the rest
of the control period on the wall clock and returns the latest ``/{name}/odom``; ``reset``
cannot place drones, so it waits for every drone's first odometry and returns where they
are. Time is ticks x dt (wall-paced). The link (DDS or rclpy) is any object with
`poll_odometry`, `publish_cmd_vel`, ``positions``, ``velocities``, ``seen``, `close`, and
optionally ``orientations`` (N, 4) (without them: level, yaw 0).

Frames (``[ros2]``, `skysim.ros2.params.Ros2Params`): SkySim commands world-frame
velocities; with ``cmd_vel_frame = "body"`` (the default: Crazyflie and Gazebo velocity
controllers) each drone's command is turned by minus its current yaw, read from its
odometry's orientation, before it is published. The odometry twist is read in its child
(body) frame (``odom_twist_frame``) and rotated to world with the full orientation.

Odometry watchdog (`skysim.ros2.watchdog`): a drone whose latest odometry arrived longer
ago than ``odom_stale_s`` (wall clock; links stamp ``received_s`` on arrival) is commanded
zero velocity, and the state gives it ``uncertainty_m`` = apf.v_max x age, which the
safety filters add to its pair separations. `stale` and `stale_age_s` say which and how
old; the events ("odom_stale", "odom_resumed") go to ``on_event(kind, message, **data)``
(a bridge sets ``backend.on_event = session.emit``), else straight onto the link's
``/skysim/events``; either way each one is also printed as one line on stderr.

As a registered backend (``--backend ros2``) names come from ``SKYSIM_ROS2_NAMES``
(comma-separated; default crazyflie, crazyflie2, ...) and the domain from ``ROS_DOMAIN_ID``.
"""

from __future__ import annotations

import json
import os
import sys
import time
from collections import deque
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from skysim.config import Config
from skysim.errors import BackendUnavailable, InvalidInput
from skysim.frames import identity, rotate, unit_quaternions, yaw_of, yaw_rotate
from skysim.ros2.names import drone_names, odom_topic
from skysim.ros2.watchdog import OdomWatchdog
from skysim.types import Event, SwarmState

ODOM_TIMEOUT_S = 10.0
"""How long `reset` waits for every drone's first odometry, s."""


def _default_link(names: Sequence[str]) -> Any:
    from skysim.ros2.dds import DdsSwarmLink

    return DdsSwarmLink(names)


def cmd_vel_in_frame(velocities: np.ndarray, yaw_rad: np.ndarray, frame: str) -> np.ndarray:
    """The cmd_vel linear velocities (N, 3) m/s to publish for world-frame commands
    velocities (N, 3) m/s: "body" turns each by minus drone i's yaw_rad (N,) rad,
    R_z(-yaw) v (z unchanged); "world" returns them as they are."""
    return yaw_rotate(velocities, -yaw_rad) if frame == "body" else velocities


class Ros2Backend:
    """A swarm behind ROS 2 topics; see the module docstring.

    link_factory(names) builds the link (default: Cyclone DDS); hooks are called with the
    backend after every step (the bridge polls commands and ``use_apf`` there).
    """

    name = "ros2"
    wall_paced = True
    """`step` waits out the control period on the wall clock: the loop around it must never
    block on anything longer than a tick (see `Session`)."""

    def __init__(self, config: Config | None = None, *,
                 link_factory: Callable[[Sequence[str]], Any] | None = None,
                 names: Sequence[str] | None = None,
                 odom_timeout_s: float = ODOM_TIMEOUT_S) -> None:
        self.config = config or Config()
        self.params = self.config.ros2
        self.params.validate()
        env_names = os.environ.get("SKYSIM_ROS2_NAMES")
        self._names = names or (env_names.split(",") if env_names else None)
        self._factory = link_factory or _default_link
        self.odom_timeout_s = odom_timeout_s
        self.link: Any = None
        self.hooks: list[Callable[[Ros2Backend], None]] = []
        self.on_event: Callable[..., object] | None = None
        """Where watchdog events go: ``on_event(kind, message, **data)`` (Session.emit)."""
        self.events: deque[Event] = deque(maxlen=100)
        """The latest watchdog events, oldest first."""
        self.say: Callable[[str], None] = lambda line: print(f"skysim ros2: {line}",
                                                             file=sys.stderr, flush=True)
        self.watchdog: OdomWatchdog | None = None
        self._time = 0.0
        self._deadline = time.perf_counter()

    @property
    def time(self) -> float:
        """Seconds since reset (ticks x dt), s."""
        return self._time

    @property
    def orientations(self) -> np.ndarray:
        """(N, 4) quaternions (x, y, z, w), body to world, from the latest odometry."""
        q = getattr(self.link, "orientations", None)
        return identity(len(self.link.names)) if q is None else unit_quaternions(q)

    @property
    def yaw(self) -> np.ndarray:
        """(N,) rad: each drone's heading from its latest odometry."""
        return yaw_of(self.orientations)

    def stale(self) -> np.ndarray:
        """(N,) bool: drones whose odometry was older than ``odom_stale_s`` at the last
        poll (reset or step)."""
        return self._watch().stale.copy()

    def stale_age_s(self) -> np.ndarray:
        """(N,) s: the wall-clock age of each drone's latest odometry at the last poll."""
        return self._watch().age_s.copy()

    def state(self) -> SwarmState:
        """The latest odometry: positions (N, 3) m, velocities (N, 3) m/s, world;
        orientations (N, 4); uncertainty_m (N,) m where odometry is stale, else None."""
        q = self.orientations
        v = np.array(self.link.velocities, dtype=np.float64)
        if self.params.odom_twist_frame == "body":
            v = rotate(q, v)
        return SwarmState(self.link.positions.copy(), v, self._time, orientations=q,
                          uncertainty_m=self._watch().uncertainty_m())

    def reset(self, positions: Any) -> SwarmState:
        """Connect for len(positions) drones and wait for each one's odometry (the positions
        themselves are not used: the drones are where they are)."""
        n = len(np.asarray(positions).reshape(-1, 3))
        if n == 0:
            raise InvalidInput("the ROS 2 backend needs at least one drone")
        if self.link is None:
            self.link = self._factory(drone_names(n, self._names))
        give_up = time.monotonic() + self.odom_timeout_s
        while True:
            self.link.poll_odometry()
            if self.link.seen.all():
                break
            if time.monotonic() > give_up:
                missing = [odom_topic(m) for m, s in zip(self.link.names, self.link.seen,
                                                          strict=True) if not s]
                raise BackendUnavailable(
                    f"no odometry within {self.odom_timeout_s:g} s on {', '.join(missing)} "
                    f"(ROS_DOMAIN_ID={os.environ.get('ROS_DOMAIN_ID', '0')}); is the "
                    "simulator (or skysim ros2 standin) running?")
            time.sleep(0.01)
        self._time = 0.0
        self._deadline = time.perf_counter()
        self.watchdog = OdomWatchdog(self.link.names, self.params.odom_stale_s,
                                     self.config.apf.v_max, self._emit)
        self._check_odometry()
        return self.state()

    def step(self, velocity_cmds: Any, dt: float) -> SwarmState:
        """Publish velocity_cmds (N, 3) m/s, world (non-finite rows become 0), wait out the
        period dt s, and return the latest odometry."""
        cmd = np.array(velocity_cmds, dtype=np.float64)
        cmd[~np.isfinite(cmd).all(axis=1)] = 0.0
        cmd[self._watch().stale] = 0.0  # never steer a drone on data that old
        self.link.publish_cmd_vel(cmd_vel_in_frame(cmd, self.yaw, self.params.cmd_vel_frame))
        self._deadline = max(self._deadline + dt, time.perf_counter() - dt)
        delay = self._deadline - time.perf_counter()
        if delay > 0:
            time.sleep(delay)
        self.link.poll_odometry()
        self._time += dt
        self._check_odometry()
        for hook in self.hooks:
            hook(self)
        return self.state()

    def _watch(self) -> OdomWatchdog:
        if self.watchdog is None:
            raise RuntimeError("Ros2Backend.reset(positions) must be called before use")
        return self.watchdog

    def _check_odometry(self) -> None:
        """Age every drone's odometry (links without ``received_s`` never go stale)."""
        received = getattr(self.link, "received_s", None)
        now = time.monotonic()
        self._watch().check(np.full(len(self.link.names), now) if received is None
                            else received, now)

    def _emit(self, kind: str, message: str, **data: object) -> None:
        event = Event(self._time, kind, message, dict(data))
        self.events.append(event)
        self.say(message)
        if self.on_event is not None:
            self.on_event(kind, message, **data)
        elif hasattr(self.link, "publish_event"):
            self.link.publish_event(json.dumps(event.to_dict()))

    def close(self) -> None:
        """Command zero velocity to every drone and leave."""
        if self.link is not None:
            self.link.publish_cmd_vel(np.zeros((len(self.link.names), 3)))
            self.link.close()
            self.link = None
