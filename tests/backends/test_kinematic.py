"""The kinematic backend: exact single-integrator steps, the first-order lag, bad commands."""

from __future__ import annotations

import math

import numpy as np
import pytest

import skysim.backends  # noqa: F401  (registers the backend)
from skysim.backends.base import BACKENDS
from skysim.backends.kinematic import KinematicBackend
from skysim.config import Config, SimParams

START = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [0.0, 1.0, 1.0]])


def test_registered_and_built_from_config():
    assert "kinematic" in BACKENDS.names()
    backend = BACKENDS.create("kinematic", Config(sim=SimParams(velocity_lag_s=0.3)))
    assert isinstance(backend, KinematicBackend) and backend.name == "kinematic"
    assert backend.velocity_lag_s == 0.3


def test_reset_places_drones_at_rest_and_copies_the_input():
    backend = KinematicBackend()
    start = START.copy()
    state = backend.reset(start)
    start[0] = 99.0
    np.testing.assert_array_equal(state.positions, START)
    np.testing.assert_array_equal(backend.state.positions, START)
    np.testing.assert_array_equal(state.velocities, 0.0)
    assert backend.time == 0.0 and state.time_s == 0.0


def test_ideal_tracking_integrates_exactly():
    backend = KinematicBackend(velocity_lag_s=0.0)
    backend.reset(START)
    cmd = np.array([[0.5, 0.0, 0.0], [0.0, -0.25, 0.1], [0.0, 0.0, 0.0]])
    for _ in range(20):
        state = backend.step(cmd, 0.05)
    np.testing.assert_allclose(state.positions, START + cmd * 1.0, atol=1e-14)
    np.testing.assert_array_equal(state.velocities, cmd)
    assert backend.time == pytest.approx(1.0) and state.time_s == backend.time


def test_lag_reaches_one_minus_e_inverse_after_tau():
    tau, dt = 0.5, 0.05
    backend = KinematicBackend(velocity_lag_s=tau)
    backend.reset(START[:1])
    cmd = np.array([[1.0, 0.0, 0.0]])
    for _ in range(round(tau / dt)):
        state = backend.step(cmd, dt)
    assert state.velocities[0, 0] == pytest.approx(1 - math.exp(-1), abs=1e-12)
    # The position is the exact step response x(t) = t - tau (1 - exp(-t / tau)).
    expected = tau - tau * (1 - math.exp(-1))
    assert state.positions[0, 0] - START[0, 0] == pytest.approx(expected, abs=1e-12)


def test_state_is_a_copy():
    backend = KinematicBackend()
    backend.reset(START)
    backend.state.positions[:] = 42.0
    backend.step(np.zeros((3, 3)), 0.05).velocities[:] = 7.0
    np.testing.assert_array_equal(backend.state.positions, START)
    np.testing.assert_array_equal(backend.state.velocities, 0.0)


def test_non_finite_commands_are_held_and_counted():
    backend = KinematicBackend()
    backend.reset(START)
    cmd = np.array([[np.nan, 0.0, 0.0], [0.5, 0.0, 0.0], [0.0, np.inf, -np.inf]])
    state = backend.step(cmd, 0.1)
    assert np.isfinite(state.positions).all()
    np.testing.assert_allclose(state.positions, START + [[0, 0, 0], [0.05, 0, 0], [0, 0, 0]])
    np.testing.assert_array_equal(state.velocities[[0, 2]], 0.0)
    assert backend.rejected_commands == 2
    assert np.isnan(cmd[0, 0])  # the caller's array is not modified
    backend.step(cmd, 0.1)
    assert backend.rejected_commands == 4
    backend.reset(START)
    assert backend.rejected_commands == 0


def test_held_drone_decelerates_through_the_lag():
    backend = KinematicBackend(velocity_lag_s=0.2)
    backend.reset(START[:1])
    for _ in range(10):
        backend.step([[1.0, 0.0, 0.0]], 0.05)
    moving = backend.state.velocities[0, 0]
    state = backend.step([[np.nan, 0.0, 0.0]], 0.05)
    assert state.velocities[0, 0] == pytest.approx(moving * math.exp(-0.25))


@pytest.mark.parametrize("cmd", [np.zeros((2, 3)), np.zeros((3, 2)), np.zeros(9)])
def test_wrong_command_shape_is_a_value_error(cmd):
    backend = KinematicBackend()
    backend.reset(START)
    with pytest.raises(ValueError, match=r"shape \(3, 3\)"):
        backend.step(cmd, 0.05)


@pytest.mark.parametrize("dt", [0.0, -0.05, math.nan, math.inf])
def test_bad_dt_is_a_value_error(dt):
    backend = KinematicBackend()
    backend.reset(START)
    with pytest.raises(ValueError, match="dt"):
        backend.step(np.zeros((3, 3)), dt)


@pytest.mark.parametrize("positions", [np.zeros((0, 3)), np.zeros((3, 2)),
                                       [[0.0, math.nan, 1.0]]])
def test_bad_reset_positions_are_value_errors(positions):
    with pytest.raises(ValueError, match="positions"):
        KinematicBackend().reset(positions)


def test_step_before_reset_says_what_to_do():
    with pytest.raises(RuntimeError, match="reset"):
        KinematicBackend().step(np.zeros((1, 3)), 0.05)


def test_negative_lag_is_refused():
    with pytest.raises(ValueError, match="velocity_lag_s"):
        KinematicBackend(velocity_lag_s=-0.1)


@pytest.mark.parametrize("lag", [0.0, 0.2])
def test_the_ground_is_solid(lag):
    backend = KinematicBackend(velocity_lag_s=lag)
    backend.reset([[0.0, 0.0, 0.1], [1.0, 0.0, 1.0]])
    for _ in range(40):
        state = backend.step([[0.2, 0.0, -0.5], [0.0, 0.0, -0.5]], 0.05)
        assert (state.positions[:, 2] >= 0.0).all()
    np.testing.assert_allclose(state.positions[0], [0.4, 0.0, 0.0], atol=0.05 if lag else 1e-12)
    assert state.velocities[0, 2] == 0.0  # resting on it, not sinking
    state = backend.step([[0.0, 0.0, 0.5], [0.0, 0.0, 0.5]], 0.05)
    assert (state.positions[:, 2] > 0.0).all()  # and it can climb off it
