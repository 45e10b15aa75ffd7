"""ROS 2 over DDS without ROS: the paper's topics with the Cyclone DDS Python binding.

`DdsSwarmLink` is the controller's side (odometry in; cmd_vel, goals, events out; user
commands and ``use_apf`` in); `DdsDroneLink` is a simulator's side (cmd_vel in, odometry
out), used by the Gazebo stand-in. Both poll (``take``) instead of using listener threads.

QoS as ROS 2 expects: reliable keep-last-10 writers; odometry read best-effort (matches
reliable and best-effort publishers, e.g. ros_gz_bridge and sensor-data QoS); XCDR1 data
representation (what rmw_cyclonedds_cpp speaks). The domain is ``ROS_DOMAIN_ID`` unless
given; interfaces and peers come from ``CYCLONEDDS_URI`` as usual.
"""

from __future__ import annotations

import functools
import os
import time
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from skysim.errors import BackendUnavailable
from skysim.frames import identity
from skysim.ros2.cdr import OdometryBatch, TwistBatch, encode_pose_array
from skysim.ros2.cdr_read import MalformedSample, decode_odometries, decode_twist_linear
from skysim.ros2.names import (
    COMMAND_TOPIC,
    EVENTS_TOPIC,
    GOALS_TOPIC,
    USE_APF_TOPIC,
    WORLD_FRAME,
    body_frame,
    cmd_vel_topic,
    odom_topic,
)


def _dds() -> tuple[Any, Any]:
    try:
        from cyclonedds import core, domain, pub, sub, topic, util

        from skysim.ros2 import dds_types
    except ImportError:
        raise BackendUnavailable("the ROS 2 bridge needs the Cyclone DDS Python binding, "
                                 "which is not installed: pip install 'skysim[ros]'") from None
    return (core, domain, pub, sub, topic, util), dds_types


def domain_id(value: int | None = None) -> int:
    """``value``, else ``ROS_DOMAIN_ID``, else 0."""
    return int(value if value is not None else os.environ.get("ROS_DOMAIN_ID", "0"))


class DdsNode:
    """One DDS participant with ROS 2 naming (``/a/b`` -> ``rt/a/b``) and QoS."""

    def __init__(self, domain: int | None = None) -> None:
        (core, dom, pub, sub, topic, util), self.types = _dds()
        self._core, self._pub, self._sub, self._topic = core, pub, sub, topic
        policy = core.Policy
        xcdr1 = policy.DataRepresentation(use_cdrv0_representation=True)
        self.reliable = core.Qos(policy.Reliability.Reliable(util.duration(milliseconds=100)),
                                 policy.History.KeepLast(10), xcdr1)
        self.best_effort = core.Qos(policy.Reliability.BestEffort, policy.History.KeepLast(1),
                                    xcdr1)
        self.participant = dom.DomainParticipant(domain_id(domain))
        self._topics: dict[str, Any] = {}

    def _dds_topic(self, name: str, kind: Any) -> Any:
        if name not in self._topics:
            self._topics[name] = self._topic.Topic(self.participant, "rt" + name, kind)
        return self._topics[name]

    def writer(self, name: str, kind: Any) -> Any:
        return self._pub.DataWriter(self.participant, self._dds_topic(name, kind),
                                    qos=self.reliable)

    def reader(self, name: str, kind: Any, reliable: bool = True) -> Any:
        return self._sub.DataReader(self.participant, self._dds_topic(name, kind),
                                    qos=self.reliable if reliable else self.best_effort)

    def close(self) -> None:
        """Leave the domain (other participants see us go at once)."""
        self.participant = None
        self._topics.clear()


def write_encoded(writers: Sequence[Any], messages: Sequence[bytes]) -> None:
    """Write ``messages[i]`` on ``writers[i]``, each already encoded as CDR (encapsulation
    header included, as `skysim.ros2.cdr` makes it). The binding's own ``write``
    serialises field by field in Python, ~45 us a Twist: 45 ms a tick for 1000 drones,
    most of a 50 ms period."""
    write = _raw_calls()[0]
    for writer, data in zip(writers, messages, strict=True):
        if write(writer._ref, data.ljust((len(data) + 3) & ~3, b"\0")) < 0:
            raise BackendUnavailable(f"DDS write failed on {writer.topic.name}")


@functools.cache
def _raw_calls() -> tuple[Callable[..., Any], Callable[..., Any], int]:
    """The binding's raw write and take, and the mask of every sample state (looked up
    once: an import statement per reader costs ~1 ms a tick at N = 1000)."""
    from cyclonedds._clayer import ddspy_take, ddspy_write
    from cyclonedds.core import InstanceState, SampleState, ViewState

    return ddspy_write, ddspy_take, SampleState.Any | ViewState.Any | InstanceState.Any


def take_latest_encoded(reader: Any) -> bytes | None:
    """The newest valid sample ``reader`` has, still CDR-encoded (encapsulation header
    included), taking all it has; None when it has none. Skips the binding's Python
    deserialisation (see `skysim.ros2.cdr_read`)."""
    _, take, every = _raw_calls()
    taken = take(reader._ref, every, 64)
    if isinstance(taken, int):
        raise BackendUnavailable(f"DDS take failed on {reader.topic.name} (code {taken})")
    valid = [data for data, info in taken if info.valid_data]
    return valid[-1] if valid else None


def _take(reader: Any, kind: Any) -> list[Any]:
    """New samples of type ``kind`` (invalid samples, e.g. disposals, are skipped)."""
    return [s for s in reader.take(N=64) if isinstance(s, kind)]


class DdsSwarmLink:
    """The controller's topics for drones ``names``: see the module docstring.

    From the latest odometry of each drone: positions (N, 3) m, world; velocities (N, 3)
    m/s, the twist's linear part as sent (nav_msgs: child frame; `Ros2Backend` rotates it);
    orientations (N, 4) quaternions (x, y, z, w), body to world; seen (N,) bool, which
    drones have reported at all; received_s (N,) s, `time.monotonic()` when each drone's
    latest odometry was taken (-inf before the first).
    """

    def __init__(self, names: Sequence[str], domain: int | None = None) -> None:
        self.node = DdsNode(domain)
        t = self.node.types
        self.names = list(names)
        n = len(self.names)
        self._odom = [self.node.reader(odom_topic(m), t.Odometry_, reliable=False)
                      for m in self.names]
        self._cmd = [self.node.writer(cmd_vel_topic(m), t.Twist_) for m in self.names]
        self._twists = TwistBatch(n)
        self._goals = self.node.writer(GOALS_TOPIC, t.PoseArray_)
        self._events = self.node.writer(EVENTS_TOPIC, t.String_)
        self._commands = self.node.reader(COMMAND_TOPIC, t.String_)
        self._use_apf = self.node.reader(USE_APF_TOPIC, t.Bool_)
        self.positions = np.zeros((n, 3))
        self.velocities = np.zeros((n, 3))
        self.orientations = identity(n)
        self.seen = np.zeros(n, bool)
        self.received_s = np.full(n, -np.inf)

    def poll_odometry(self) -> None:
        """Take every new odometry sample; keep the latest per drone, stamped on arrival.
        A malformed sample is skipped, as if it had not come."""
        taken = [(i, take_latest_encoded(reader)) for i, reader in enumerate(self._odom)]
        drones = [i for i, data in taken if data is not None]
        if not drones:
            return
        positions, orientations, velocities, ok = decode_odometries(
            [data for _, data in taken if data is not None])
        fresh = np.asarray(drones)[ok]
        self.positions[fresh], self.orientations[fresh] = positions[ok], orientations[ok]
        self.velocities[fresh] = velocities[ok]
        self.seen[fresh] = True
        self.received_s[fresh] = time.monotonic()

    def publish_cmd_vel(self, velocities: np.ndarray) -> None:
        """velocities: (N, 3) m/s, in the frame the drones read (see `Ros2Backend`); one
        Twist per drone, encoded for all drones in one numpy pass (`TwistBatch`)."""
        messages = self._twists.encode(np.asarray(velocities, dtype=np.float64))
        write_encoded(self._cmd, messages)

    def publish_goals(self, t_s: float, goals: np.ndarray) -> None:
        """goals: (N, 3) m, world, as a PoseArray stamped t_s (encoded here: the binding
        takes ~33 ms for 1000 poses, a tick's worth)."""
        data = encode_pose_array(t_s, WORLD_FRAME, np.asarray(goals, dtype=np.float64))
        write_encoded([self._goals], [data])

    def publish_event(self, text: str) -> None:
        self._events.write(self.node.types.String_(text))

    def poll_commands(self) -> list[str]:
        """User commands received since the last call."""
        return [s.data for s in _take(self._commands, self.node.types.String_)]

    def poll_use_apf(self) -> bool | None:
        """The last ``use_apf`` value received since the last call, or None."""
        values = [bool(s.data) for s in _take(self._use_apf, self.node.types.Bool_)]
        return values[-1] if values else None

    def close(self) -> None:
        self.node.close()


class DdsDroneLink:
    """A simulator's topics for drones ``names``: cmd_vel in, odometry out."""

    def __init__(self, names: Sequence[str], domain: int | None = None) -> None:
        self.node = DdsNode(domain)
        t = self.node.types
        self.names = list(names)
        self._cmd = [self.node.reader(cmd_vel_topic(m), t.Twist_) for m in self.names]
        self._odom = [self.node.writer(odom_topic(m), t.Odometry_) for m in self.names]
        self._odometry = OdometryBatch(WORLD_FRAME, [body_frame(m) for m in self.names])

    def poll_cmd_vel(self) -> list[np.ndarray | None]:
        """Per drone, the latest commanded linear velocity (3,) m/s, or None if none new
        (or only a malformed one)."""
        out: list[np.ndarray | None] = []
        for reader in self._cmd:
            data = take_latest_encoded(reader)
            try:
                out.append(None if data is None else np.array(decode_twist_linear(data)))
            except MalformedSample:
                out.append(None)
        return out

    def publish_odometry(self, t_s: float, positions: np.ndarray, velocities: np.ndarray,
                         orientations: np.ndarray | None = None,
                         only: Sequence[int] | None = None) -> None:
        """positions (N, 3) m, world; velocities (N, 3) m/s in the child (body) frame, as
        nav_msgs defines the twist; orientations (N, 4) (x, y, z, w), body to world (None:
        identity); stamped t_s. ``only``: publish just these drones (default all)."""
        drones = range(len(self.names)) if only is None else only
        messages = self._odometry.encode(t_s, np.asarray(positions, dtype=np.float64),
                                         np.asarray(velocities, dtype=np.float64),
                                         only=list(drones), orientations=orientations)
        write_encoded([self._odom[i] for i in drones], messages)

    def close(self) -> None:
        self.node.close()
