"""The ``[ros2]`` config section: frames of the ROS 2 topics and the odometry watchdog.

Kept out of ``config.py`` (which holds one as ``Config.ros2``); imports nothing but the
error type, so reading a config never imports DDS or rclpy.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from skysim.errors import ConfigError

FRAMES = ("body", "world")
"""body: the drone's heading frame (world turned by its yaw; Crazyflie and Gazebo velocity
controllers, and nav_msgs/Odometry's twist in child_frame_id); world: X forward, Y left,
Z up."""


@dataclass(frozen=True)
class Ros2Params:
    """Settings of the ROS 2 backend and bridge (``skysim ros2 bridge``, ``--backend ros2``)."""

    cmd_vel_frame: str = "body"
    """Frame of the published ``/{name}/cmd_vel`` linear velocity: "body" turns SkySim's
    world-frame command by minus the drone's current yaw (from its odometry); "world"
    sends it as is."""
    odom_twist_frame: str = "body"
    """Frame of the linear twist in the received ``/{name}/odom``: "body" (nav_msgs: the
    child frame; rotated to world with the odometry's orientation) or "world"."""
    odom_stale_s: float = 0.5
    """A drone whose latest odometry arrived longer ago than this (wall clock) is stale:
    it is commanded zero velocity and its neighbours keep v_max x age further away, s."""

    def validate(self) -> None:
        for name in ("cmd_vel_frame", "odom_twist_frame"):
            value = getattr(self, name)
            if value not in FRAMES:
                raise ConfigError(f"ros2.{name} must be one of {', '.join(FRAMES)}, "
                                  f"got {value!r}")
        if not (math.isfinite(self.odom_stale_s) and self.odom_stale_s > 0):
            raise ConfigError(f"ros2.odom_stale_s must be > 0, got {self.odom_stale_s!r}")
