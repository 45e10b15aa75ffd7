"""Recorded odometry carries the quadrotor's real attitude and a body-frame twist.

Decoded with mcap's own reader and mcap-ros2-support (not SkySim's reader), rotated with
scipy's Rotation (not skysim.frames)."""

from __future__ import annotations

import mujoco  # noqa: F401  (the physics extra; this test flies the MuJoCo quadrotor)
import numpy as np
import pytest
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from scipy.spatial.transform import Rotation

from skysim.backends.quadrotor import make_quadrotor_backend
from skysim.config import Config
from skysim.ros2.names import drone_names
from skysim.telemetry.mcap_reader import read_odometry
from skysim.telemetry.mcap_recorder import STATE_TOPIC, McapRecorder

START = np.array([[0.0, 0.0, 1.0], [1.5, 0.0, 1.0]])
GOALS = np.array([[1.0, 1.0, 1.5], [0.5, -1.0, 1.0]])
DT = 0.05


@pytest.fixture(scope="module")
def quadrotor_recording(tmp_path_factory):
    path = tmp_path_factory.mktemp("attitude") / "recording.mcap"
    quad = make_quadrotor_backend(Config())
    state = quad.reset(START)
    with McapRecorder(path, START) as recorder:
        for k in range(60):  # 3 s towards the goals: accelerating tilts the airframe
            error = GOALS - state.positions
            cmd = error * np.minimum(1.0, 0.5 / np.linalg.norm(error, axis=1))[:, None]
            state = quad.step(cmd, DT)
            recorder.record((k + 1) * DT, state, GOALS, cmd)
    odom: dict[str, list] = {}
    world: dict[int, np.ndarray] = {}
    with path.open("rb") as handle:
        reader = make_reader(handle, decoder_factories=[DecoderFactory()])
        for _, channel, message, decoded in reader.iter_decoded_messages():
            if channel.topic == STATE_TOPIC:
                world[message.log_time] = np.asarray(decoded.data).reshape(len(START), 9)
            elif channel.topic.endswith("/odom"):
                odom.setdefault(channel.topic, []).append((message.log_time, decoded))
    return path, odom, world


def test_odometry_quaternion_is_the_quadrotors_attitude_not_identity(quadrotor_recording):
    _, odom, _ = quadrotor_recording
    for name in drone_names(len(START)):
        quaternions = np.array([[m.pose.pose.orientation.x, m.pose.pose.orientation.y,
                                 m.pose.pose.orientation.z, m.pose.pose.orientation.w]
                                for _, m in odom[f"/{name}/odom"]])
        np.testing.assert_allclose(np.linalg.norm(quaternions, axis=1), 1.0, atol=1e-9)
        tilt = np.degrees(Rotation.from_quat(quaternions).magnitude())
        assert tilt.max() > 1.0, tilt.max()  # the airframe tilts to accelerate
        assert {m.child_frame_id for _, m in odom[f"/{name}/odom"]} == {f"{name}/base_link"}


def test_twist_in_the_child_frame_rotates_back_to_the_recorded_world_velocity(
        quadrotor_recording):
    path, odom, world = quadrotor_recording
    worst = 0.0
    for i, name in enumerate(drone_names(len(START))):
        for log_time, m in odom[f"/{name}/odom"]:
            q = m.pose.pose.orientation
            body = m.twist.twist.linear
            turned = Rotation.from_quat([q.x, q.y, q.z, q.w]).apply([body.x, body.y, body.z])
            recorded = world[log_time][i, 3:6]
            np.testing.assert_allclose(turned, recorded, atol=1e-9)
            worst = max(worst, float(np.linalg.norm(np.array([body.x, body.y, body.z])
                                                    - recorded)))
    assert worst > 1e-3  # the twist really is in the body frame, not the world's
    tracks = read_odometry(path)  # SkySim's reader turns it back the same way
    for i, name in enumerate(drone_names(len(START))):
        stamps = [log_time for log_time, _ in odom[f"/{name}/odom"]]
        np.testing.assert_allclose(tracks[name].velocities,
                                   [world[t][i, 3:6] for t in stamps], atol=1e-9)
        np.testing.assert_allclose(tracks[name].positions,
                                   [world[t][i, 0:3] for t in stamps], atol=1e-12)


def test_kinematic_states_record_identity_and_the_world_twist(tmp_path):
    from skysim.types import SwarmState

    path = tmp_path / "k.mcap"
    v = np.array([[0.3, -0.2, 0.1]])
    with McapRecorder(path, np.zeros((1, 3))) as recorder:
        recorder.record(0.05, SwarmState(np.zeros((1, 3)), v, 0.05), np.zeros((1, 3)), v)
    track = read_odometry(path)["crazyflie"]
    np.testing.assert_array_equal(track.orientations, [[0.0, 0.0, 0.0, 1.0]])
    np.testing.assert_array_equal(track.velocities, v)
