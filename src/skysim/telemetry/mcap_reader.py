"""Reading a SkySim MCAP recording back into a `Recording`, even a truncated one.

One sequential pass over the file's records (mcap's ``StreamReader``), each message
decoded by ``mcap-ros2-support``'s CDR decoder, so a file whose writer was killed reads
up to its last completed chunk: `RecordedRun.complete` is False then. The run's arrays
come from the full-rate ``/swarm/state``; only ticks whose per-tick messages all arrived
are kept. `read_odometry` gives the per-drone ``/{name}/odom`` back with its twist turned
from the child (body) frame into world, so it matches ``/swarm/state``.
"""

from __future__ import annotations

import json
import math
from collections import defaultdict
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from skysim.config import Config, config_from_dict
from skysim.errors import BackendUnavailable, InvalidInput
from skysim.frames import rotate
from skysim.ros2.names import COMMAND_TOPIC, EVENTS_TOPIC, GOALS_TOPIC, odom_topic
from skysim.telemetry.mcap_recorder import (
    ACTIVE_TOPIC,
    FILTER_MS_TOPIC,
    METADATA_NAME,
    STATE_FIELDS,
    STATE_TOPIC,
)
from skysim.telemetry.recorder import Recording
from skysim.types import Event


@dataclass(frozen=True)
class Decoded:
    """One decoded message: topic, log time ns, schema name, the ROS message object."""

    topic: str
    log_time_ns: int
    schema: str
    message: Any


@dataclass(frozen=True)
class RecordedRun:
    """What a recording holds: the run as arrays and the metadata needed to re-fly it.

    start_positions: (N, 3) m, world. steps: (command, time limit s or None) pairs.
    complete: False when the file ends before its summary (the writer was killed).
    """

    recording: Recording
    config: Config
    names: list[str]
    start_positions: np.ndarray
    steps: list[tuple[str, float | None]]
    commands: list[str]
    complete: bool
    metadata: dict[str, dict[str, str]] = field(default_factory=dict)


@dataclass(frozen=True)
class OdometryTrack:
    """One drone's recorded ``/{name}/odom``, K messages: times_s (K,) s; positions (K, 3)
    m, world; orientations (K, 4) quaternions (x, y, z, w), body to world; velocities
    (K, 3) m/s, world (the recorded child-frame twist rotated back)."""

    times_s: np.ndarray
    positions: np.ndarray
    orientations: np.ndarray
    velocities: np.ndarray


def _mcap_modules() -> tuple[Any, Any, Any]:
    try:
        from mcap import records
        from mcap.stream_reader import StreamReader
        from mcap_ros2.decoder import DecoderFactory
    except ImportError as error:
        raise BackendUnavailable(f"reading MCAP needs {error.name}, which is not installed: "
                                 "pip install 'skysim[ros]'") from None
    return records, StreamReader, DecoderFactory


def scan(path: str | Path) -> tuple[list[Decoded], dict[str, dict[str, str]], bool]:
    """Every decodable message in file order, the metadata records, and whether the file
    was complete (ended with a footer). Stops quietly at a truncated record."""
    records, StreamReader, DecoderFactory = _mcap_modules()
    factory = DecoderFactory()
    schemas: dict[int, Any] = {}
    channels: dict[int, Any] = {}
    decoders: dict[int, Any] = {}
    messages: list[Decoded] = []
    metadata: dict[str, dict[str, str]] = {}
    complete = False
    with open(path, "rb") as handle:
        for record in _records(StreamReader(handle, skip_magic=False)):
            if isinstance(record, records.Schema):
                schemas[record.id] = record
            elif isinstance(record, records.Channel):
                channels[record.id] = record
            elif isinstance(record, records.Metadata):
                metadata[record.name] = dict(record.metadata)
            elif isinstance(record, records.Footer):
                complete = True
            elif isinstance(record, records.Message) and record.channel_id in channels:
                channel = channels[record.channel_id]
                schema = schemas[channel.schema_id]
                if channel.id not in decoders:
                    decoders[channel.id] = factory.decoder_for(channel.message_encoding, schema)
                messages.append(Decoded(channel.topic, record.log_time, schema.name,
                                        decoders[channel.id](record.data)))
    return messages, metadata, complete


def _records(reader: Any) -> Iterator[Any]:
    """The reader's records until the end or the first truncated/corrupt one."""
    iterator = iter(reader.records)
    while True:
        try:
            yield next(iterator)
        except StopIteration:
            return
        except Exception:  # noqa: BLE001 - any decode failure past here is the torn tail
            return


def read_run(path: str | Path) -> RecordedRun:
    """Read a SkySim recording (complete or truncated) into a `RecordedRun`."""
    if not Path(path).is_file():
        raise InvalidInput(f"no recording at {path}")
    messages, metadata, complete = scan(path)
    if METADATA_NAME not in metadata:
        raise InvalidInput(f"{path} is not a SkySim recording (no '{METADATA_NAME}' metadata)")
    meta = metadata[METADATA_NAME]
    names = json.loads(meta["names"])
    config = config_from_dict(json.loads(meta["config"]))
    start = np.asarray(json.loads(meta["start_positions"]), dtype=np.float64).reshape(-1, 3)
    steps = [(str(text), None if limit is None else float(limit))
             for text, limit in json.loads(meta.get("steps", "[]"))]
    recording = _recording(messages, len(names))
    commands = [m.message.data for m in messages if m.topic == COMMAND_TOPIC]
    return RecordedRun(recording, config, names, start, steps, commands, complete, metadata)


def read_odometry(path: str | Path) -> dict[str, OdometryTrack]:
    """Every drone's ``/{name}/odom`` in a SkySim recording, by drone name."""
    messages, metadata, _ = scan(path)
    if METADATA_NAME not in metadata:
        raise InvalidInput(f"{path} is not a SkySim recording (no '{METADATA_NAME}' metadata)")
    return odometry_tracks(messages, json.loads(metadata[METADATA_NAME]["names"]))


def odometry_tracks(messages: list[Decoded], names: list[str]) -> dict[str, OdometryTrack]:
    """The odometry messages of drones ``names`` as arrays, twist rotated to world."""
    rows: dict[str, list[tuple[float, ...]]] = {name: [] for name in names}
    topics = {odom_topic(name): name for name in names}
    for m in messages:
        if m.topic in topics:
            pose, v = m.message.pose.pose, m.message.twist.twist.linear
            p, q = pose.position, pose.orientation
            rows[topics[m.topic]].append((m.log_time_ns / 1e9, p.x, p.y, p.z, q.x, q.y, q.z,
                                          q.w, v.x, v.y, v.z))
    tracks = {}
    for name, values in rows.items():
        a = np.array(values, dtype=np.float64).reshape(-1, 11)
        tracks[name] = OdometryTrack(a[:, 0], a[:, 1:4], a[:, 4:8], rotate(a[:, 4:8], a[:, 8:]))
    return tracks


def _recording(messages: list[Decoded], n: int) -> Recording:
    """Arrays from the full-rate topics (``/swarm/state``, filter activity and time, goals);
    a tick missing any of its three per-tick messages is dropped."""
    per_tick = (STATE_TOPIC, ACTIVE_TOPIC, FILTER_MS_TOPIC)
    ticks: dict[int, dict[str, Any]] = defaultdict(dict)
    goals: list[tuple[int, np.ndarray]] = []
    events: list[tuple[int, Event]] = []
    for m in messages:
        if m.topic in per_tick:
            ticks[m.log_time_ns][m.topic] = m.message
        elif m.topic == GOALS_TOPIC:
            goals.append((m.log_time_ns, _points(p.position for p in m.message.poses)))
        elif m.topic == EVENTS_TOPIC:
            events.append((m.log_time_ns, _event(m.message.data)))
    times = sorted(ns for ns, parts in ticks.items() if len(parts) == len(per_tick))
    count = len(times)
    state = np.zeros((count, n, len(STATE_FIELDS)))
    active = np.zeros((count, n), bool)
    filter_ms = np.full(count, math.nan)
    for k, ns in enumerate(times):
        parts = ticks[ns]
        state[k] = np.asarray(parts[STATE_TOPIC].data, dtype=np.float64).reshape(n, -1)
        active[k, np.asarray(parts[ACTIVE_TOPIC].data, dtype=np.int64)] = True
        filter_ms[k] = parts[FILTER_MS_TOPIC].data
    last = times[-1] if times else -1
    kept = tuple(event for ns, event in events if ns <= last)
    return Recording(np.array(times, dtype=np.float64) / 1e9, state[:, :, 0:3],
                     state[:, :, 3:6], _goal_rows(times, goals, state[:, :, 0:3]),
                     state[:, :, 6:9], active, filter_ms, kept)


def _goal_rows(times: list[int], goals: list[tuple[int, np.ndarray]],
               positions: np.ndarray) -> np.ndarray:
    """(T, N, 3) m: at each tick the last goals published at or before it."""
    rows = positions.copy()
    goals = sorted(goals, key=lambda item: item[0])
    g = -1
    for k, ns in enumerate(times):
        while g + 1 < len(goals) and goals[g + 1][0] <= ns:
            g += 1
        if g >= 0:
            rows[k] = goals[g][1]
    return rows


def _points(points: Iterator[Any]) -> np.ndarray:
    return np.array([(p.x, p.y, p.z) for p in points], dtype=np.float64).reshape(-1, 3)


def _event(text: str) -> Event:
    data = json.loads(text)
    return Event(float(data["time_s"]), str(data["kind"]), str(data.get("message", "")),
                 dict(data.get("data") or {}))
