"""Recording a run as MCAP with ROS 2 (CDR) messages: opens in Foxglove, ``ros2 bag``, RViz.

Topics (world frame ``world``: X forward, Y left, Z up; stamps are simulated time):

| topic | type | when |
|---|---|---|
| ``/swarm/state`` | std_msgs/msg/Float64MultiArray | every tick: (N, 9) rows, see below |
| ``/{name}/odom`` | nav_msgs/msg/Odometry | per drone: position m, attitude, velocity m/s in
  the child frame ``{name}/base_link`` (the body) |
| ``/{name}/cmd_vel`` | geometry_msgs/msg/Twist | per drone (filtered command m/s, world) |
| ``/swarm/desired_goals`` | geometry_msgs/msg/PoseArray | first tick and whenever goals change |
| ``/skysim/user_command`` | std_msgs/msg/String | each command received |
| ``/skysim/events`` | std_msgs/msg/String | every event as JSON (plan outcomes, ...) |
| ``/skysim/planner_latency`` | std_msgs/msg/Float64 | each plan event with a latency, s |
| ``/skysim/filter/active`` | std_msgs/msg/Int32MultiArray | every tick: drones the filter changed |
| ``/skysim/filter/compute_ms`` | std_msgs/msg/Float64 | every tick: filter time, ms |
| ``/skysim/markers`` | visualization_msgs/msg/MarkerArray | every tick: drones, goals, geofence |

``/swarm/state`` rows are x y z (m), vx vy vz (m/s), cmd_vx cmd_vy cmd_vz (m/s), world.
Odometry follows nav_msgs: the pose's orientation is the backend's attitude
(``SwarmState.orientations``: the quadrotor's, the ROS 2 odometry's; identity for the
kinematic swarm) and the twist is that attitude's inverse applied to the world velocity
(`skysim.telemetry.mcap_reader.odometry_tracks` turns it back).
The per-drone topics go out every tick up to `PER_DRONE_MESSAGES_PER_TICK` / 2 drones and
every k-th tick beyond (k = ceil(N / 100): 2 Hz at N = 1000, staggered across drones so
each tick writes ~200), because the mcap writer costs ~14 us per message;
``/swarm/state`` always has the full-rate record replay reads.

The file is written incrementally in zstd chunks of about a second of flight, flushed to
the OS as each chunk completes: a process killed with SIGKILL leaves every completed chunk
readable (`skysim.telemetry.mcap_reader` reads such a file). `close()` writes the summary.
Metadata ``skysim`` holds what `skysim replay --verify` needs: config, start positions,
drone names and the commands.
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import math
import signal
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from skysim.config import Config
from skysim.errors import BackendUnavailable
from skysim.frames import unrotate
from skysim.ros2 import cdr
from skysim.ros2.markers import swarm_markers
from skysim.ros2.msgdefs import schema_text
from skysim.ros2.names import (
    COMMAND_TOPIC,
    EVENTS_TOPIC,
    GOALS_TOPIC,
    WORLD_FRAME,
    body_frame,
    cmd_vel_topic,
    drone_names,
    odom_topic,
)
from skysim.types import Event, SwarmState, as_points

FORMAT_VERSION = "1"
METADATA_NAME = "skysim"
LATENCY_TOPIC = "/skysim/planner_latency"
ACTIVE_TOPIC = "/skysim/filter/active"
FILTER_MS_TOPIC = "/skysim/filter/compute_ms"
MARKERS_TOPIC = "/skysim/markers"
STATE_TOPIC = "/swarm/state"
STATE_FIELDS = ("x", "y", "z", "vx", "vy", "vz", "cmd_vx", "cmd_vy", "cmd_vz")
PER_DRONE_MESSAGES_PER_TICK = 200
"""Budget of per-drone messages (odom + cmd_vel) per tick, on average."""
TOPIC_TYPES = {
    STATE_TOPIC: "std_msgs/msg/Float64MultiArray",
    GOALS_TOPIC: "geometry_msgs/msg/PoseArray",
    COMMAND_TOPIC: "std_msgs/msg/String",
    EVENTS_TOPIC: "std_msgs/msg/String",
    LATENCY_TOPIC: "std_msgs/msg/Float64",
    ACTIVE_TOPIC: "std_msgs/msg/Int32MultiArray",
    FILTER_MS_TOPIC: "std_msgs/msg/Float64",
    MARKERS_TOPIC: "visualization_msgs/msg/MarkerArray",
}
_BYTES_PER_DRONE_TICK = 900  # odom 732 + twist 52 + marker points and indexes, about
CHUNK_SECONDS = 1.0
"""Target flight time per chunk, s: at most this much is lost when a run is killed."""


def mcap_available() -> bool:
    """True if the ``mcap`` library (the ``ros`` extra) is installed."""
    import importlib.util

    return importlib.util.find_spec("mcap") is not None


def _writer_class() -> Any:
    try:
        from mcap.writer import CompressionType, Writer
    except ImportError:
        raise BackendUnavailable("MCAP recording needs the mcap library, which is not "
                                 "installed: pip install 'skysim[ros]'") from None
    return Writer, CompressionType


def to_json(value: Any) -> str:
    """JSON text of ``value`` with numpy scalars/arrays as plain numbers (NaN kept)."""
    def plain(item: Any) -> Any:
        if isinstance(item, np.generic):
            return item.item()
        if isinstance(item, np.ndarray):
            return item.tolist()
        return repr(item)

    return json.dumps(value, default=plain)


class McapRecorder:
    """A `skysim.telemetry.recorder.Recorder` writing ``path`` (.mcap) as the run goes.

    start_positions: (N, 3) m, world, where the swarm started (fixes N).
    config: the run's config (stored for replay). names: drone names (default crazyflie,
    crazyflie2, ...). steps: the (command, time limit s or None) the run will fly.
    """

    def __init__(self, path: str | Path, start_positions: np.ndarray, *,
                 config: Config | None = None, names: Sequence[str] | None = None,
                 steps: Sequence[tuple[str, float | None]] = (),
                 chunk_size: int | None = None) -> None:
        Writer, CompressionType = _writer_class()
        start = as_points(start_positions, "start_positions")
        self.config = config or Config()
        self.n = len(start)
        self.names = drone_names(self.n, names)
        self.path = Path(path)
        self.ticks = 0
        self._file = self.path.open("wb")
        size = chunk_size or _chunk_size(self.n, self.config.sim.rate_hz)
        self._writer = Writer(self._file, chunk_size=size, compression=CompressionType.ZSTD)
        self._writer.start(profile="ros2", library=f"skysim {_version()}")
        self._channels = self._register_channels()
        self._odom = cdr.OdometryBatch(WORLD_FRAME, [body_frame(n) for n in self.names])
        self._twist = cdr.TwistBatch(self.n)
        self._last_goals: np.ndarray | None = None
        self.per_drone_stride = max(1, math.ceil(2 * self.n / PER_DRONE_MESSAGES_PER_TICK))
        """Per-drone topics are written every this many ticks."""
        self._writer.add_metadata(METADATA_NAME, self._metadata(start, steps))
        self._file.flush()
        self.closed = False

    def _register_channels(self) -> dict[str, int]:
        topics = dict(TOPIC_TYPES)
        for name in self.names:
            topics[odom_topic(name)] = "nav_msgs/msg/Odometry"
            topics[cmd_vel_topic(name)] = "geometry_msgs/msg/Twist"
        schemas: dict[str, int] = {}
        channels = {}
        for topic, type_name in topics.items():
            if type_name not in schemas:
                schemas[type_name] = self._writer.register_schema(
                    type_name, "ros2msg", schema_text(type_name).encode())
            channels[topic] = self._writer.register_channel(topic, "cdr", schemas[type_name])
        return channels

    def _metadata(self, start: np.ndarray, steps: Sequence[tuple[str, float | None]]
                  ) -> dict[str, str]:
        return {
            "format_version": FORMAT_VERSION,
            "skysim_version": _version(),
            "drones": str(self.n),
            "names": json.dumps(self.names),
            "config": json.dumps(dataclasses.asdict(self.config)),
            "start_positions": json.dumps(start.tolist()),
            "steps": json.dumps([[text, limit] for text, limit in steps]),
            "state_fields": json.dumps(STATE_FIELDS),
            "per_drone_stride_ticks": str(self.per_drone_stride),
        }

    def _add(self, topic: str, ns: int, data: bytes) -> None:
        self._writer.add_message(self._channels[topic], log_time=ns, data=data,
                                 publish_time=ns)

    def record(self, t: float, state: SwarmState, goals: np.ndarray, cmds: np.ndarray,
               events: Sequence[Event] = (), active: np.ndarray | None = None,
               filter_ms: float = math.nan) -> None:
        """Write one tick; shapes as in `skysim.telemetry.recorder.Recorder.record`.

        Ctrl-C / SIGTERM arriving meanwhile are held until the tick is written, so an
        interrupt never leaves a half-built chunk behind."""
        if self.closed:
            return
        with _signals_deferred():
            self._write_tick(t, state, goals, cmds, events, active, filter_ms)

    def _write_tick(self, t: float, state: SwarmState, goals: np.ndarray, cmds: np.ndarray,
                    events: Sequence[Event], active: np.ndarray | None,
                    filter_ms: float) -> None:
        ns = int(round(t * 1e9))
        for event in events:
            self._record_event(ns, event)
        goals = np.asarray(goals, dtype=np.float64)
        if self._last_goals is None or not np.array_equal(goals, self._last_goals):
            self._add(GOALS_TOPIC, ns, cdr.encode_pose_array(t, WORLD_FRAME, goals))
            self._last_goals = goals.copy()
        cmds = np.asarray(cmds, dtype=np.float64)
        rows = np.hstack([state.positions, state.velocities, cmds])
        self._add(STATE_TOPIC, ns, cdr.encode_multiarray(rows, ("drone", "field")))
        self._record_per_drone(t, ns, state, cmds)
        changed = np.zeros(0, np.int32) if active is None else np.flatnonzero(active)
        self._add(ACTIVE_TOPIC, ns, cdr.encode_multiarray(changed, ("active_drones",)))
        self._add(FILTER_MS_TOPIC, ns, cdr.encode_float64(float(filter_ms)))
        self._add(MARKERS_TOPIC, ns, swarm_markers(t, state.positions, goals, self.config))
        self.ticks += 1
        self._file.flush()  # a completed chunk reaches the OS now, not at exit

    def _record_per_drone(self, t: float, ns: int, state: SwarmState, cmds: np.ndarray) -> None:
        """Drones i with i = tick (mod stride): staggered, so every tick costs the same."""
        drones = range(self.ticks % self.per_drone_stride, self.n, self.per_drone_stride)
        q = state.orientations
        body = state.velocities if q is None else unrotate(q, state.velocities)
        odom = self._odom.encode(t, state.positions, body, drones, q)
        twist = self._twist.encode(cmds, drones)
        for i, odom_data, twist_data in zip(drones, odom, twist, strict=True):
            self._add(odom_topic(self.names[i]), ns, odom_data)
            self._add(cmd_vel_topic(self.names[i]), ns, twist_data)

    def _record_event(self, ns: int, event: Event) -> None:
        if event.kind == "command":
            self._add(COMMAND_TOPIC, ns, cdr.encode_string(str(event.data.get("command",
                                                                              event.message))))
        self._add(EVENTS_TOPIC, ns, cdr.encode_string(to_json(event.to_dict())))
        latency = event.data.get("latency_s")
        if event.kind.startswith("plan_") and isinstance(latency, int | float):
            self._add(LATENCY_TOPIC, ns, cdr.encode_float64(float(latency)))

    def close(self) -> None:
        """Write the summary and close the file (idempotent)."""
        if self.closed:
            return
        self.closed = True
        try:
            self._writer.add_metadata(f"{METADATA_NAME}.end", {"ticks": str(self.ticks)})
            self._writer.finish()
        finally:
            self._file.close()

    def __enter__(self) -> McapRecorder:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


@contextlib.contextmanager
def _signals_deferred() -> Iterator[None]:
    """Block SIGINT and SIGTERM for this thread meanwhile; pending ones fire on exit."""
    deferred = {signal.SIGINT, signal.SIGTERM}
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, deferred)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)


def _chunk_size(n: int, rate_hz: float) -> int:
    """Bytes per chunk for about `CHUNK_SECONDS` of flight, within [32 KiB, 4 MiB]."""
    per_tick = n * _BYTES_PER_DRONE_TICK + 2048
    return int(min(4 << 20, max(32 << 10, per_tick * rate_hz * CHUNK_SECONDS)))


def _version() -> str:
    from skysim import __version__

    return __version__
