"""The ROS 2 bridge: SkySim's planner and swarm controller as a participant on the paper's
topics.

In: ``/{name}/odom`` (nav_msgs/Odometry) per drone, ``/skysim/user_command``
(std_msgs/String), ``/skysim/use_apf`` (std_msgs/Bool: the paper's ``use_apf`` parameter,
switchable while flying). Out: ``/{name}/cmd_vel`` (geometry_msgs/Twist) at 20 Hz,
``/swarm/desired_goals`` (geometry_msgs/PoseArray) when goals change, ``/skysim/events``
(std_msgs/String, JSON). The loop is the same `Session` as every other run, on the
`Ros2Backend`; the link (Cyclone DDS or rclpy) is interchangeable.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable, Iterable, Sequence
from typing import Any

import numpy as np

from skysim.config import Config
from skysim.control.session import CommandOutcome, Session, describe_outcome
from skysim.ros2.backend import Ros2Backend
from skysim.safety.base import FILTERS
from skysim.telemetry.mcap_recorder import to_json
from skysim.telemetry.recorder import MultiRecorder, Recorder, RollingRecorder
from skysim.types import Event, SwarmState


class LinkRecorder:
    """A Recorder that publishes goals (when they change) and events on the link."""

    def __init__(self, link: Any) -> None:
        self.link = link
        self._goals: np.ndarray | None = None

    def record(self, t: float, state: SwarmState, goals: np.ndarray, cmds: np.ndarray,
               events: Sequence[Event] = (), active: np.ndarray | None = None,
               filter_ms: float = math.nan) -> None:
        """Publish this tick's news: goals (N, 3) m if changed, each event as JSON."""
        if self._goals is None or not np.array_equal(goals, self._goals):
            self.link.publish_goals(t, goals)
            self._goals = np.array(goals)
        for event in events:
            self.link.publish_event(to_json(event.to_dict()))


class Bridge:
    """A live `Session` on ROS 2 topics; `serve` flies commands as they arrive.

    n: drones; link_factory(names) builds the link; recorders: further per-tick recorders
    (e.g. an `McapRecorder` made by ``attach(session)``).
    """

    def __init__(self, config: Config, n: int, *, link_factory: Callable[..., Any] | None = None,
                 names: Sequence[str] | None = None, odom_timeout_s: float = 10.0,
                 attach: Callable[[Session], Recorder] | None = None,
                 progress: Callable[[str], None] | None = None) -> None:
        # Bounded: the latest ~2e6 drone-ticks (~100 MB; ~17 min at N = 100).
        self.memory = RollingRecorder(max_drone_ticks=2_000_000, dtype=np.float32)
        self.backend = Ros2Backend(config, link_factory=link_factory, names=names,
                                   odom_timeout_s=odom_timeout_s)
        self.session = Session(config, n, recorder=self.memory, progress=progress,
                               backend=self.backend)  # reset: waits for every odometry
        extra = [LinkRecorder(self.backend.link)]
        if attach is not None:
            extra.append(attach(self.session))
        self.session.recorder = MultiRecorder(self.memory, *extra)
        self.queue: deque[str] = deque()   # arrived on the command topic
        self.script: deque[str] = deque()  # given up front (``serve(commands)``), in order
        self.use_apf = config.filter != "none"
        safe = self.session.safety if self.use_apf else FILTERS.create("apf", config)
        self._filters = {True: safe, False: FILTERS.create("none", config)}
        self.backend.hooks.append(self._poll)
        self.session.interrupted = lambda: bool(self.queue)  # a newer command flies at once

    def _poll(self, backend: Ros2Backend) -> None:
        """After every step: queue new commands, apply a new ``use_apf``."""
        self.queue.extend(backend.link.poll_commands())
        use_apf = backend.link.poll_use_apf()
        if use_apf is not None and use_apf != self.use_apf:
            self.set_use_apf(use_apf)

    def set_use_apf(self, on: bool) -> None:
        """Switch the safety filter between APF and none, at once (the next tick)."""
        self.use_apf = bool(on)
        self.session.safety = self._filters[self.use_apf]
        self.session.emit("use_apf", f"use_apf = {self.use_apf}", use_apf=self.use_apf)

    def serve(self, commands: Iterable[str] = (), *, once: bool = False,
              should_stop: Callable[[], bool] = lambda: False) -> list[CommandOutcome]:
        """Fly ``commands``, then those that arrive on the command topic, holding the last
        goals at 20 Hz in between; a command that arrives on the topic while another flies
        supersedes it at the next tick (``commands`` themselves fly one after another).
        With ``once`` return when ``commands`` are done."""
        self.script.extend(commands)
        while not should_stop():
            if self.queue or self.script:
                self.session.command((self.queue or self.script).popleft())
            elif once:
                break
            else:
                self.session.tick()
        return self.session.outcomes

    def close(self) -> None:
        """Stop the drones (zero cmd_vel) and leave the domain."""
        self.backend.close()


def outcome_lines(outcomes: Sequence[CommandOutcome]) -> list[str]:
    """One line per outcome, as ``skysim run`` prints them."""
    return [describe_outcome(o) for o in outcomes]
