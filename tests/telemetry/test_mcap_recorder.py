"""MCAP recording: every message decodes with mcap-ros2-support into the right fields."""

from __future__ import annotations

import json
import math
import sys

import numpy as np
import pytest
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

from skysim.config import Config
from skysim.errors import BackendUnavailable
from skysim.ros2.names import drone_names
from skysim.telemetry.mcap_reader import read_run
from skysim.telemetry.mcap_recorder import TOPIC_TYPES, McapRecorder
from skysim.telemetry.run_recording import RunRecording
from skysim.types import Event, SwarmState

N, TICKS, DT = 12, 6, 0.05


def _tick(k: int) -> dict:
    rng = np.random.default_rng(k)
    positions = rng.uniform(-3, 3, (N, 3))
    return {"t": (k + 1) * DT, "positions": positions, "velocities": rng.uniform(-.5, .5, (N, 3)),
            "goals": np.full((N, 3), 1.0) if k < 3 else np.full((N, 3), 2.0),
            "cmds": rng.uniform(-.5, .5, (N, 3)), "active": rng.random(N) < 0.5,
            "filter_ms": 0.25 * (k + 1)}


EVENTS = {0: [Event(0.0, "command", "form a line", {"command": "form a line"}),
              Event(0.0, "plan_applied", "offline: form a line",
                    {"command": "form a line", "planner": "offline", "latency_s": 0.125})],
          3: [Event(0.15, "plan_rejected", "outside", {"reason": "outside the geofence"})]}


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    path = tmp_path_factory.mktemp("mcap") / "recording.mcap"
    ticks = [_tick(k) for k in range(TICKS)]
    with McapRecorder(path, ticks[0]["positions"], steps=[("form a line", 30.0)]) as recorder:
        for k, tick in enumerate(ticks):
            recorder.record(tick["t"], SwarmState(tick["positions"], tick["velocities"],
                                                  tick["t"]),
                            tick["goals"], tick["cmds"], EVENTS.get(k, ()), tick["active"],
                            tick["filter_ms"])
    with path.open("rb") as handle:
        reader = make_reader(handle, decoder_factories=[DecoderFactory()])
        header, summary = reader.get_header(), reader.get_summary()
        messages = [(c.topic, s.name, s.encoding, c.message_encoding, m.log_time, msg)
                    for s, c, m, msg in reader.iter_decoded_messages()]
    return path, ticks, header, summary, messages


def _by_topic(messages, topic):
    return [(log_time, msg) for t, _, _, _, log_time, msg in messages if t == topic]


def test_file_is_a_ros2_profile_mcap_with_standard_types(recorded):
    _, _, header, summary, messages = recorded
    assert header.profile == "ros2"
    assert summary is not None and summary.statistics.message_count == len(messages)
    types = {topic: name for topic, name, *_ in messages}
    for topic, type_name in TOPIC_TYPES.items():
        assert types[topic] == type_name
    assert types["/crazyflie/odom"] == "nav_msgs/msg/Odometry"
    assert types["/crazyflie12/cmd_vel"] == "geometry_msgs/msg/Twist"
    assert {(enc, menc) for _, _, enc, menc, _, _ in messages} == {("ros2msg", "cdr")}


def test_odometry_and_cmd_vel_per_drone_every_tick(recorded):
    _, ticks, _, _, messages = recorded
    for i, name in enumerate(drone_names(N)):
        odoms = _by_topic(messages, f"/{name}/odom")
        twists = _by_topic(messages, f"/{name}/cmd_vel")
        assert len(odoms) == len(twists) == TICKS
        for k, ((log_time, odom), (_, twist)) in enumerate(zip(odoms, twists, strict=True)):
            tick = ticks[k]
            assert log_time == round(tick["t"] * 1e9)
            assert odom.header.frame_id == "world"
            assert odom.child_frame_id == f"{name}/base_link"
            assert odom.header.stamp.sec * 10**9 + odom.header.stamp.nanosec == log_time
            p, q, v = odom.pose.pose.position, odom.pose.pose.orientation, odom.twist.twist.linear
            assert (p.x, p.y, p.z) == tuple(tick["positions"][i])
            assert (v.x, v.y, v.z) == tuple(tick["velocities"][i])
            assert (q.x, q.y, q.z, q.w) == (0.0, 0.0, 0.0, 1.0)
            assert list(odom.pose.covariance) == [0.0] * 36
            assert (twist.linear.x, twist.linear.y, twist.linear.z) == tuple(tick["cmds"][i])
            assert (twist.angular.x, twist.angular.y, twist.angular.z) == (0.0, 0.0, 0.0)


def test_swarm_state_filter_and_goal_topics(recorded):
    _, ticks, _, _, messages = recorded
    states = _by_topic(messages, "/swarm/state")
    active = _by_topic(messages, "/skysim/filter/active")
    times = _by_topic(messages, "/skysim/filter/compute_ms")
    assert len(states) == len(active) == len(times) == TICKS
    for k, tick in enumerate(ticks):
        state = states[k][1]
        assert [d.label for d in state.layout.dim] == ["drone", "field"]
        assert [d.size for d in state.layout.dim] == [N, 9]
        rows = np.asarray(state.data).reshape(N, 9)
        np.testing.assert_array_equal(rows, np.hstack([tick["positions"], tick["velocities"],
                                                       tick["cmds"]]))
        assert list(active[k][1].data) == np.flatnonzero(tick["active"]).tolist()
        assert times[k][1].data == tick["filter_ms"]
    goals = _by_topic(messages, "/swarm/desired_goals")
    assert len(goals) == 2  # first tick and the one change
    assert [(p.position.x, p.position.y, p.position.z) for p in goals[1][1].poses] == [
        (2.0, 2.0, 2.0)] * N


def test_commands_events_and_latency(recorded):
    _, _, _, _, messages = recorded
    assert [m.data for _, m in _by_topic(messages, "/skysim/user_command")] == ["form a line"]
    events = [json.loads(m.data) for _, m in _by_topic(messages, "/skysim/events")]
    assert [e["kind"] for e in events] == ["command", "plan_applied", "plan_rejected"]
    assert events[2]["data"]["reason"] == "outside the geofence"
    assert [m.data for _, m in _by_topic(messages, "/skysim/planner_latency")] == [0.125]


def test_markers_show_drones_goals_and_geofence(recorded):
    _, ticks, _, _, messages = recorded
    markers = _by_topic(messages, "/skysim/markers")
    assert len(markers) == TICKS
    drones, goals, fence = markers[-1][1].markers
    assert (drones.ns, drones.type, goals.ns, fence.ns, fence.type) == (
        "drones", 7, "goals", "geofence", 5)
    assert [(p.x, p.y, p.z) for p in drones.points] == [tuple(r) for r in ticks[-1]["positions"]]
    assert len(goals.points) == N and len(fence.points) == 24
    corners = {(p.x, p.y, p.z) for p in fence.points}
    assert corners == {(x, y, z) for x in (-10, 10) for y in (-10, 10) for z in (0.2, 5.0)}
    assert drones.header.frame_id == "world" and drones.text == "" and not drones.frame_locked


def test_metadata_and_read_run_round_trip(recorded):
    path, ticks, *_ = recorded
    run = read_run(path)
    assert run.complete and run.names == drone_names(N)
    assert run.steps == [("form a line", 30.0)]
    assert run.config == Config()
    np.testing.assert_array_equal(run.start_positions, ticks[0]["positions"])
    np.testing.assert_array_equal(run.recording.positions[-1], ticks[-1]["positions"])
    np.testing.assert_array_equal(run.recording.goals[4], np.full((N, 3), 2.0))
    assert [e.kind for e in run.recording.events] == ["command", "plan_applied", "plan_rejected"]
    assert run.recording.events[1].data["latency_s"] == 0.125


def test_large_swarms_thin_the_per_drone_topics_but_not_the_state(tmp_path):
    n = 150  # stride 2: 300 per-drone messages every other tick
    path = tmp_path / "big.mcap"
    positions = np.zeros((n, 3))
    positions[:, 0] = np.arange(n)
    with McapRecorder(path, positions) as recorder:
        assert recorder.per_drone_stride == 2
        for k in range(5):
            recorder.record(k * DT, SwarmState.at_rest(positions), positions, positions * 0)
    run = read_run(path)
    assert run.recording.ticks == 5
    with path.open("rb") as handle:
        counts = make_reader(handle).get_summary().statistics.channel_message_counts
        channels = make_reader(handle).get_summary().channels
    topics = {channels[c].topic: count for c, count in counts.items()}
    assert topics["/crazyflie/odom"] == 3 and topics["/swarm/state"] == 5


def test_missing_mcap_library_is_backend_unavailable(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "mcap.writer", None)
    with pytest.raises(BackendUnavailable, match=r"pip install 'skysim\[ros\]'"):
        McapRecorder(tmp_path / "x.mcap", np.zeros((1, 3)))
    assert not (tmp_path / "x.mcap").exists()


def test_run_recording_without_mcap_writes_nothing(tmp_path, monkeypatch):
    import skysim.telemetry.run_recording as module

    monkeypatch.setattr(module, "mcap_available", lambda: False)
    rec = RunRecording(tmp_path / "r.mcap")
    with rec:
        recorder = rec.attach(object())
        recorder.record(0.0, None, None, None)
    assert rec.files == [] and not (tmp_path / "r.mcap").exists()


def test_nan_filter_time_round_trips(tmp_path):
    path = tmp_path / "nan.mcap"
    with McapRecorder(path, np.zeros((2, 3)) + [[0, 0, 1], [1, 0, 1]]) as recorder:
        recorder.record(DT, SwarmState.at_rest([[0, 0, 1], [1, 0, 1]]), np.zeros((2, 3)),
                        np.zeros((2, 3)))
    assert math.isnan(read_run(path).recording.filter_ms[0])
