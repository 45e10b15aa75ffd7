"""Attitude and frame maths for swarms: quaternions, yaw, body <-> world rotations.

Quaternions are ROS order (x, y, z, w), unit, rotating the body frame into the world frame
(X forward, Y left, Z up): v_world = R(q) v_body. Arrays hold one row per drone; every
function is vectorised over N and allocates no per-drone Python objects.
"""

from __future__ import annotations

from typing import Any

import numpy as np

IDENTITY = (0.0, 0.0, 0.0, 1.0)
"""The level, yaw-0 attitude (x, y, z, w)."""


def identity(n: int) -> np.ndarray:
    """(n, 4) identity quaternions (x, y, z, w)."""
    q = np.zeros((n, 4))
    q[:, 3] = 1.0
    return q


def unit_quaternions(q: Any) -> np.ndarray:
    """q (N, 4) as float64 unit quaternions; rows of zero or non-finite norm become identity."""
    q = np.array(q, dtype=np.float64).reshape(-1, 4)
    norm = np.sqrt(np.einsum("nk,nk->n", q, q))
    bad = ~(np.isfinite(norm) & (norm > 1e-12))
    q[bad] = IDENTITY
    norm[bad] = 1.0
    return q / norm[:, None]


def from_yaw(yaw_rad: Any) -> np.ndarray:
    """(N, 4) quaternions of a level attitude turned by yaw_rad (N,) rad about world Z."""
    half = 0.5 * np.asarray(yaw_rad, dtype=np.float64).reshape(-1)
    q = np.zeros((half.size, 4))
    q[:, 2], q[:, 3] = np.sin(half), np.cos(half)
    return q


def yaw_of(q: Any) -> np.ndarray:
    """(N,) rad in (-pi, pi]: the heading (Z-Y-X yaw) of quaternions q (N, 4)."""
    x, y, z, w = unit_quaternions(q).T
    return np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def rotate(q: Any, v: Any) -> np.ndarray:
    """R(q) v: vectors v (N, 3) in the body frame of attitudes q (N, 4) -> world (N, 3)."""
    q = unit_quaternions(q)
    v = np.asarray(v, dtype=np.float64).reshape(-1, 3)
    u, w = q[:, :3], q[:, 3:]
    t = 2.0 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


def unrotate(q: Any, v: Any) -> np.ndarray:
    """R(q)^T v: world vectors v (N, 3) -> the body frames of attitudes q (N, 4), (N, 3)."""
    conjugate = unit_quaternions(q)
    conjugate[:, :3] *= -1.0
    return rotate(conjugate, v)


def yaw_rotate(v: Any, yaw_rad: Any) -> np.ndarray:
    """R_z(yaw) v: vectors v (N, 3) turned by yaw_rad (N,) rad about Z (z unchanged).

    With ``-yaw`` this takes a world-frame velocity into a drone's heading frame, the
    frame Crazyflie and Gazebo velocity controllers read ``cmd_vel`` in."""
    v = np.asarray(v, dtype=np.float64).reshape(-1, 3)
    yaw = np.asarray(yaw_rad, dtype=np.float64).reshape(-1)
    c, s = np.cos(yaw), np.sin(yaw)
    out = v.copy()
    out[:, 0] = c * v[:, 0] - s * v[:, 1]
    out[:, 1] = s * v[:, 0] + c * v[:, 1]
    return out


def from_wxyz(q: Any) -> np.ndarray:
    """(N, 4) ROS (x, y, z, w) from scalar-first (w, x, y, z) quaternions (MuJoCo's order)."""
    q = np.asarray(q, dtype=np.float64).reshape(-1, 4)
    return q[:, [1, 2, 3, 0]]
