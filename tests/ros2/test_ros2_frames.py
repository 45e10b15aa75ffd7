"""Frames on the ROS 2 topics: body-frame cmd_vel from the odometry's yaw, and a yawed
stand-in flown over DDS."""

from __future__ import annotations

import math
import threading
import time
from dataclasses import replace

import numpy as np
import pytest
from test_ros2_bridge import (  # noqa: F401
    TRIANGLE,
    FakeLink,
    _skysim,
    _triangle_ok,
    dds_env,
    fly_triangle_over_dds,
)

from skysim.config import Config
from skysim.errors import InvalidInput
from skysim.frames import from_yaw, yaw_rotate
from skysim.ros2.backend import Ros2Backend, cmd_vel_in_frame
from skysim.ros2.params import Ros2Params

YAW = np.radians([90.0, 0.0, -135.0])


class YawedLink(FakeLink):
    """A FakeLink whose drones report headings YAW and a body-frame twist."""

    def __init__(self, names, start):
        super().__init__(names, start)
        self.orientations = from_yaw(YAW)
        self.published = []

    def publish_cmd_vel(self, velocities):
        self.published.append(np.array(velocities))


def _backend(**ros2) -> tuple[Ros2Backend, YawedLink]:
    config = replace(Config(), ros2=Ros2Params(**ros2))
    links = []
    backend = Ros2Backend(config, link_factory=lambda names: links.append(
        YawedLink(names, np.zeros((3, 3)))) or links[-1])
    backend.reset(np.zeros((3, 3)))
    return backend, links[0]


def test_published_body_frame_twist_is_r_of_minus_yaw_times_the_world_command():
    backend, link = _backend()
    world = np.array([[0.3, 0.0, 0.1], [0.2, -0.1, 0.0], [0.0, 0.4, -0.2]])
    backend.step(world, 0.001)
    body = link.published[-1]
    c, s = np.cos(-YAW), np.sin(-YAW)
    expected = np.stack([c * world[:, 0] - s * world[:, 1], s * world[:, 0] + c * world[:, 1],
                         world[:, 2]], axis=1)
    np.testing.assert_allclose(body, expected, atol=1e-12)
    np.testing.assert_allclose(body[0], [0.0, -0.3, 0.1], atol=1e-12)  # yaw 90: X is right
    np.testing.assert_allclose(backend.yaw, YAW, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(body, axis=1), np.linalg.norm(world, axis=1))


def test_world_frame_sends_the_command_as_is():
    backend, link = _backend(cmd_vel_frame="world")
    world = np.array([[0.3, 0.0, 0.1], [0.2, -0.1, 0.0], [0.0, 0.4, -0.2]])
    backend.step(world, 0.001)
    np.testing.assert_array_equal(link.published[-1], world)
    np.testing.assert_array_equal(cmd_vel_in_frame(world, YAW, "world"), world)


def test_odometry_twist_is_read_in_the_body_frame_and_turned_to_world():
    backend, link = _backend()
    link.velocities = np.array([[0.2, 0.0, 0.1], [0.0, 0.2, 0.0], [0.1, 0.0, 0.0]])
    state = backend.state()
    np.testing.assert_allclose(state.velocities, yaw_rotate(link.velocities, YAW), atol=1e-12)
    np.testing.assert_allclose(state.velocities[0], [0.0, 0.2, 0.1], atol=1e-12)
    np.testing.assert_allclose(state.yaw_rad, YAW, atol=1e-12)
    as_sent, _ = _backend(odom_twist_frame="world")
    as_sent.link.velocities = link.velocities
    np.testing.assert_array_equal(as_sent.state().velocities, link.velocities)


def test_dds_twist_on_the_wire_is_the_body_frame_command(dds_env, monkeypatch):  # noqa: F811
    """Backend on DdsSwarmLink, drones on DdsDroneLink, one process: what the drones read."""
    from skysim.ros2.dds import DdsDroneLink, DdsSwarmLink

    for key in ("CYCLONEDDS_URI", "ROS_DOMAIN_ID"):
        monkeypatch.setenv(key, dds_env[key])
    positions = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [2.0, 0.0, 1.0]])
    body_v = np.array([[0.1, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.1]])
    backend = Ros2Backend(link_factory=DdsSwarmLink, odom_timeout_s=10.0)
    drones = DdsDroneLink(["crazyflie", "crazyflie2", "crazyflie3"])
    stop = threading.Event()

    def publish() -> None:
        while not stop.is_set():
            drones.publish_odometry(0.0, positions, body_v, from_yaw(YAW))
            time.sleep(0.02)

    thread = threading.Thread(target=publish, daemon=True)
    thread.start()
    try:
        state = backend.reset(positions)
        np.testing.assert_allclose(state.yaw_rad, YAW, atol=1e-12)
        np.testing.assert_allclose(state.velocities, yaw_rotate(body_v, YAW), atol=1e-12)
        world = np.array([[0.3, 0.0, 0.1], [0.2, -0.1, 0.0], [0.0, 0.4, -0.2]])
        received: list = [None] * 3
        give_up = time.monotonic() + 10
        while any(r is None for r in received):
            backend.step(world, 0.02)
            received = [r if new is None else new
                        for r, new in zip(received, drones.poll_cmd_vel(), strict=True)]
            assert time.monotonic() < give_up, "no cmd_vel over DDS"
        np.testing.assert_allclose(np.array(received), yaw_rotate(world, -YAW), atol=1e-12)
    finally:
        stop.set()
        thread.join()
        backend.close()
        drones.close()


def test_yawed_standin_flies_the_triangle_over_dds(dds_env, tmp_path):  # noqa: F811
    """Headings 90, 0 and -135 degrees, body-frame cmd_vel on both sides (the defaults)."""
    out = tmp_path / "bridge"
    fly_triangle_over_dds(dds_env, out, "--yaw", "90,0,-135")
    from skysim.telemetry.mcap_reader import read_odometry, read_run

    run = read_run(out / "recording.mcap")
    _triangle_ok(run.recording.positions[-1])
    tracks = read_odometry(out / "recording.mcap")
    for name, yaw in zip(run.names, YAW, strict=True):
        np.testing.assert_allclose(tracks[name].orientations[-1], from_yaw([yaw])[0],
                                   atol=1e-9)
    speed = np.linalg.norm(run.recording.velocities, axis=2)
    assert speed.max() > 0.3  # it flew, and every tick's world velocity is bounded
    # a drone that read cmd_vel in the wrong frame would not have converged; the
    # world velocity the bridge saw points at each drone's goal at the start
    first = np.argmax(speed.max(axis=1) > 0.2)
    heading = run.recording.goals[first] - run.recording.positions[first]
    moving = run.recording.velocities[first]
    cosine = np.einsum("nk,nk->n", heading, moving) / (
        np.linalg.norm(heading, axis=1) * np.linalg.norm(moving, axis=1) + 1e-12)
    assert (cosine > 0.9).all(), cosine


@pytest.mark.parametrize(("text", "message"), [("north", "must be degrees"),
                                               ("0,90", "one finite heading or 3")])
def test_standin_yaw_option_is_checked(text, message):
    from skysim.cli.ros2 import _yaw_rad

    with pytest.raises(InvalidInput, match=message):
        _yaw_rad(text, 3)
    assert _yaw_rad("90", 2) == [math.pi / 2] * 2
