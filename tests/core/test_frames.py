"""skysim.frames: quaternions (x, y, z, w), yaw and body <-> world rotations."""

from __future__ import annotations

import math

import numpy as np

from skysim import frames
from skysim.types import SwarmState


def test_yaw_quaternions_round_trip_and_rotate_like_r_z():
    yaw = np.array([0.0, math.pi / 2, -3 * math.pi / 4, 3.0])
    q = frames.from_yaw(yaw)
    np.testing.assert_allclose(frames.yaw_of(q), yaw, atol=1e-12)
    v = np.tile([1.0, 0.0, 0.5], (4, 1))
    np.testing.assert_allclose(frames.rotate(q, v), frames.yaw_rotate(v, yaw), atol=1e-12)
    np.testing.assert_allclose(frames.rotate(q[1:2], [[1.0, 0.0, 0.0]]), [[0.0, 1.0, 0.0]],
                               atol=1e-12)  # yaw 90 deg: body forward is world left


def test_unrotate_inverts_rotate_for_any_attitude():
    rng = np.random.default_rng(0)
    q = frames.unit_quaternions(rng.normal(size=(50, 4)))
    v = rng.normal(size=(50, 3))
    np.testing.assert_allclose(frames.unrotate(q, frames.rotate(q, v)), v, atol=1e-12)
    matrices = _matrices(q)
    np.testing.assert_allclose(frames.rotate(q, v), np.einsum("nij,nj->ni", matrices, v),
                               atol=1e-12)


def test_bad_quaternions_become_identity_and_mujoco_order_is_reordered():
    q = frames.unit_quaternions([[0, 0, 0, 0], [np.nan, 0, 0, 1], [0, 0, 0, 2]])
    np.testing.assert_array_equal(q, frames.identity(3))
    np.testing.assert_array_equal(frames.from_wxyz([[1.0, 2.0, 3.0, 4.0]]), [[2, 3, 4, 1]])


def test_swarm_state_yaw_defaults_to_zero():
    state = SwarmState.at_rest(np.zeros((2, 3)))
    assert state.orientations is None and state.uncertainty_m is None
    np.testing.assert_array_equal(state.yaw_rad, [0.0, 0.0])
    yawed = SwarmState(state.positions, state.velocities, 0.0,
                       orientations=frames.from_yaw([0.5, -1.0]))
    np.testing.assert_allclose(yawed.yaw_rad, [0.5, -1.0])


def _matrices(q: np.ndarray) -> np.ndarray:
    x, y, z, w = q.T
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
        np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
        np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
    ], 1)
