"""The bridge writes cmd_vel as pre-encoded CDR; a reader decoding with the binding's own
types gets exactly the velocities sent, and the bytes equal the binding's serialisation."""

from __future__ import annotations

import time

import numpy as np
from test_ros2_bridge import dds_env  # noqa: F401

from skysim.ros2.cdr import TwistBatch
from skysim.ros2.dds import DdsNode, DdsSwarmLink
from skysim.ros2.names import cmd_vel_topic, drone_names


def test_twist_batch_bytes_equal_the_bindings_serialisation(dds_env):  # noqa: F811
    node = DdsNode()
    t = node.types
    velocities = np.random.default_rng(3).normal(size=(5, 3))
    ours = TwistBatch(5).encode(velocities)
    for data, (x, y, z) in zip(ours, velocities.tolist(), strict=True):
        assert data == t.Twist_(linear=t.Vector3_(x, y, z)).serialize(use_version_2=False)


def test_encoded_cmd_vel_is_read_back_exactly(monkeypatch, dds_env):  # noqa: F811
    for key, value in dds_env.items():
        monkeypatch.setenv(key, value)
    names = drone_names(3)
    link = DdsSwarmLink(names)
    peer = DdsNode()
    readers = [peer.reader(cmd_vel_topic(m), peer.types.Twist_) for m in names]
    velocities = np.array([[0.1, -0.2, 0.3], [0.0, 0.5, -0.5], [1e-3, 2.0, 0.25]])
    got: list = [None] * 3
    give_up = time.monotonic() + 10.0
    while any(g is None for g in got) and time.monotonic() < give_up:
        link.publish_cmd_vel(velocities)
        time.sleep(0.05)
        for i, reader in enumerate(readers):
            samples = [s for s in reader.take(N=10) if isinstance(s, peer.types.Twist_)]
            if samples:
                got[i] = samples[-1]
    assert all(g is not None for g in got), "no cmd_vel seen"
    for sample, v in zip(got, velocities, strict=True):
        np.testing.assert_array_equal([sample.linear.x, sample.linear.y, sample.linear.z], v)
        assert (sample.angular.x, sample.angular.y, sample.angular.z) == (0.0, 0.0, 0.0)
    link.close()
    peer.close()


def test_odometry_batch_bytes_equal_the_bindings_serialisation():
    from skysim.ros2.cdr import OdometryBatch
    from skysim.ros2.names import WORLD_FRAME, body_frame

    node = DdsNode()
    t = node.types
    names = drone_names(4)
    rng = np.random.default_rng(5)
    p, v = rng.normal(size=(4, 3)), rng.normal(size=(4, 3))
    q = rng.normal(size=(4, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    ours = OdometryBatch(WORLD_FRAME, [body_frame(m) for m in names]).encode(
        12.5, p, v, orientations=q)
    for i, data in enumerate(ours):
        pose = t.Pose_(position=t.Point_(*p[i]), orientation=t.Quaternion_(*q[i]))
        theirs = t.Odometry_(header=t.Header_(t.Time_(12, 500_000_000), WORLD_FRAME),
                             child_frame_id=body_frame(names[i]),
                             pose=t.PoseWithCovariance_(pose=pose),
                             twist=t.TwistWithCovariance_(twist=t.Twist_(
                                 linear=t.Vector3_(*v[i]))))
        assert data == theirs.serialize(use_version_2=False)


def test_encoded_goals_are_read_back_by_a_peer_as_a_pose_array(monkeypatch, dds_env):  # noqa: F811
    from skysim.ros2.names import GOALS_TOPIC, WORLD_FRAME

    for key, value in dds_env.items():
        monkeypatch.setenv(key, value)
    link = DdsSwarmLink(drone_names(2))
    peer = DdsNode()
    reader = peer.reader(GOALS_TOPIC, peer.types.PoseArray_)
    goals = np.random.default_rng(8).normal(size=(1000, 3))
    got = []
    give_up = time.monotonic() + 10.0
    while not got and time.monotonic() < give_up:
        link.publish_goals(3.25, goals)
        time.sleep(0.1)
        got = [s for s in reader.take(N=10) if isinstance(s, peer.types.PoseArray_)]
    assert got, "no goals seen"
    message = got[-1]
    assert (message.header.frame_id, message.header.stamp.sec,
            message.header.stamp.nanosec) == (WORLD_FRAME, 3, 250_000_000)
    np.testing.assert_array_equal(
        [[p.position.x, p.position.y, p.position.z] for p in message.poses], goals)
    assert {(p.orientation.x, p.orientation.w) for p in message.poses} == {(0.0, 1.0)}
    link.close()
    peer.close()
