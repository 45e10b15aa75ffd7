"""The same bridge as an rclpy node, for machines with ROS 2 (Jazzy) installed.

    source /opt/ros/jazzy/setup.bash
    python -m skysim.ros2.rclpy_node --drones 3 [--command "Form a triangle ..."]
    ros2 param set /skysim_bridge use_apf false      # the paper's parameter

Only the link differs from ``skysim ros2 bridge`` (`skysim.ros2.bridge.Bridge` flies it).
NOT TESTED in SkySim's suite: rclpy is not installable from PyPI; the DDS link shares the
bridge, topics and types and is tested instead. Callbacks run in an executor thread and
write under a lock; the bridge polls.
"""

from __future__ import annotations

import argparse
import threading
import time
from collections.abc import Sequence
from typing import Any

import numpy as np

from skysim.errors import BackendUnavailable
from skysim.frames import identity
from skysim.ros2.names import (
    COMMAND_TOPIC,
    EVENTS_TOPIC,
    GOALS_TOPIC,
    USE_APF_TOPIC,
    WORLD_FRAME,
    cmd_vel_topic,
    drone_names,
    odom_topic,
)


def _ros() -> dict[str, Any]:
    try:
        import rclpy
        from geometry_msgs.msg import Pose, PoseArray, Twist
        from nav_msgs.msg import Odometry
        from std_msgs.msg import Bool, String
    except ImportError:
        raise BackendUnavailable("the rclpy node needs a ROS 2 environment: source "
                                 "/opt/ros/jazzy/setup.bash (or use skysim ros2 bridge, "
                                 "which needs only pip install 'skysim[ros]')") from None
    return {"rclpy": rclpy, "Pose": Pose, "PoseArray": PoseArray, "Twist": Twist,
            "Odometry": Odometry, "Bool": Bool, "String": String}


class RclpyLink:
    """The bridge's link over rclpy publishers and subscriptions on ``node``."""

    def __init__(self, node: Any, names: Sequence[str]) -> None:
        self.m, self.node, self.names = _ros(), node, list(names)
        n, self._lock = len(self.names), threading.Lock()
        self.positions, self.velocities = np.zeros((n, 3)), np.zeros((n, 3))
        self.orientations = identity(n)
        self.seen = np.zeros(n, bool)
        self.received_s = np.full(n, -np.inf)
        self._latest = np.zeros((n, 10))
        self._latest[:, 9] = 1.0  # identity quaternion until the first message
        self._arrived = np.full(n, -np.inf)
        self._commands: list[str] = []
        self._use_apf: list[bool] = []
        m = self.m
        for i, name in enumerate(self.names):
            node.create_subscription(m["Odometry"], odom_topic(name),
                                     lambda msg, i=i: self._on_odom(i, msg), 10)
        self._cmd = [node.create_publisher(m["Twist"], cmd_vel_topic(x), 10) for x in self.names]
        self._goals = node.create_publisher(m["PoseArray"], GOALS_TOPIC, 10)
        self._events = node.create_publisher(m["String"], EVENTS_TOPIC, 10)
        node.create_subscription(m["String"], COMMAND_TOPIC, self._on_command, 10)
        node.create_subscription(m["Bool"], USE_APF_TOPIC, self._on_use_apf, 10)

    def _on_odom(self, i: int, msg: Any) -> None:
        p, q, v = msg.pose.pose.position, msg.pose.pose.orientation, msg.twist.twist.linear
        arrived = time.monotonic()
        with self._lock:
            self._latest[i] = (p.x, p.y, p.z, v.x, v.y, v.z, q.x, q.y, q.z, q.w)
            self._arrived[i] = arrived
            self.seen[i] = True

    def _on_command(self, msg: Any) -> None:
        with self._lock:
            self._commands.append(msg.data)

    def _on_use_apf(self, msg: Any) -> None:
        with self._lock:
            self._use_apf.append(bool(msg.data))

    def poll_odometry(self) -> None:
        """The latest odometry as `skysim.ros2.dds.DdsSwarmLink` holds it (velocities as
        sent, orientations (x, y, z, w), received_s stamped in the callback)."""
        with self._lock:
            latest, self.received_s = self._latest.copy(), self._arrived.copy()
        self.positions, self.velocities = latest[:, :3], latest[:, 3:6]
        self.orientations = latest[:, 6:]

    def publish_cmd_vel(self, velocities: np.ndarray) -> None:
        for publisher, (x, y, z) in zip(self._cmd, np.asarray(velocities).tolist(), strict=True):
            msg = self.m["Twist"]()
            msg.linear.x, msg.linear.y, msg.linear.z = x, y, z
            publisher.publish(msg)

    def publish_goals(self, t: float, goals: np.ndarray) -> None:
        msg = self.m["PoseArray"]()
        msg.header.frame_id = WORLD_FRAME
        msg.header.stamp = self.node.get_clock().now().to_msg()
        for x, y, z in np.asarray(goals).tolist():
            pose = self.m["Pose"]()
            pose.position.x, pose.position.y, pose.position.z = x, y, z
            msg.poses.append(pose)
        self._goals.publish(msg)

    def publish_event(self, text: str) -> None:
        self._events.publish(self.m["String"](data=text))

    def poll_commands(self) -> list[str]:
        with self._lock:
            out, self._commands = self._commands, []
        return out

    def poll_use_apf(self) -> bool | None:
        with self._lock:
            out, self._use_apf = self._use_apf, []
        return out[-1] if out else None

    def close(self) -> None:
        self.node.destroy_node()


def main(argv: Sequence[str] | None = None) -> int:
    """Spin the node in a thread and fly commands as they arrive (``use_apf`` parameter)."""
    from skysim.config import Config
    from skysim.ros2.bridge import Bridge

    parser = argparse.ArgumentParser(prog="python -m skysim.ros2.rclpy_node")
    parser.add_argument("--drones", type=int, default=3)
    parser.add_argument("--names", help="comma-separated (default crazyflie, crazyflie2, ...)")
    parser.add_argument("--command", action="append", default=[])
    parser.add_argument("--once", action="store_true")
    args = parser.parse_args(argv)
    rclpy = _ros()["rclpy"]
    rclpy.init()
    node = rclpy.create_node("skysim_bridge")
    node.declare_parameter("use_apf", True)
    names = drone_names(args.drones, args.names.split(",") if args.names else None)
    threading.Thread(target=rclpy.spin, args=(node,), daemon=True).start()
    bridge = Bridge(Config(), args.drones, names=names,
                    link_factory=lambda names: RclpyLink(node, names), progress=print)
    node.add_on_set_parameters_callback(lambda params: _on_params(bridge, params))
    try:
        bridge.serve(args.command, once=args.once)
    except KeyboardInterrupt:
        pass
    finally:
        bridge.close()
        rclpy.try_shutdown()
    return 0


def _on_params(bridge: Any, params: Sequence[Any]) -> Any:
    from rcl_interfaces.msg import SetParametersResult

    for param in params:
        if param.name == "use_apf":
            bridge.set_use_apf(bool(param.value))
    return SetParametersResult(successful=True)


if __name__ == "__main__":
    raise SystemExit(main())
