"""One and two Crazyflies on real MuJoCo: hover, velocity step, limits, disturbances."""

from __future__ import annotations

import os
import subprocess
import sys
from dataclasses import replace

import mujoco  # noqa: F401  (the physics extra is part of `all`; these tests need it)
import numpy as np
import pytest

from skysim.backends.base import BACKENDS
from skysim.backends.quadrotor import make_quadrotor_backend
from skysim.backends.quadrotor.controller import tilt_deg
from skysim.config import Config
from skysim.config.quadrotor import QuadrotorParams
from skysim.errors import BackendUnavailable
from skysim.plugins import load_plugins

START = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 1.0]])


def backend(**params):
    return make_quadrotor_backend(Config(quadrotor=QuadrotorParams(**params)))


def fly_velocity(quad, command, seconds, dt=0.01):
    """Hold command (N, 3) m/s; returns times (T,), true velocities (T, N, 3) and a list
    of (rotations, motor thrusts) per step."""
    times, velocities, samples = [], [], []
    for k in range(round(seconds / dt)):
        quad.step(command, dt)
        times.append((k + 1) * dt)
        velocities.append(quad.true_state.velocities)
        samples.append((quad.rotations, quad.motor_thrusts, quad.collective_thrust))
    return np.array(times), np.array(velocities), samples


def test_registered_lazily_and_missing_mujoco_names_the_extra(monkeypatch):
    load_plugins()
    assert "quadrotor" in BACKENDS.names()
    assert BACKENDS.create("quadrotor", Config()).name == "quadrotor"
    monkeypatch.setitem(sys.modules, "mujoco", None)  # as if not installed
    with pytest.raises(BackendUnavailable, match=r"pip install 'skysim\[physics\]'"):
        make_quadrotor_backend(Config())


def test_hover_holds_altitude_within_2_cm_for_10_s_with_motor_mismatch_and_gusts():
    quad = backend(thrust_mismatch=0.05, gust_std_mps=0.2, seed=4)
    state = quad.reset(START)
    goal = START.copy()
    heights = []
    for _ in range(200):  # 10 s at 20 Hz, the paper's P law holding the start
        state = quad.step(1.0 * (goal - state.positions), 0.05)
        heights.append(quad.true_state.positions[:, 2])
    error = np.abs(np.array(heights) - START[:, 2])
    assert error.max() < 0.02, error.max()
    assert error.max() > 1e-4  # the disturbances really acted


def test_velocity_step_settles_within_1_s_and_overshoots_less_than_20_percent():
    quad = backend()
    quad.reset(START[:1])
    times, v, _ = fly_velocity(quad, np.array([[0.5, 0.0, 0.0]]), 3.0)
    vx = v[:, 0, 0]
    outside = np.flatnonzero(np.abs(vx - 0.5) > 0.05 * 0.5)
    settle = times[outside[-1]] if len(outside) else 0.0
    assert settle <= 1.0, settle
    assert vx.max() <= 1.2 * 0.5 and vx.max() > 0.5  # reaches the command, small overshoot
    assert np.abs(v[:, 0, 1:]).max() < 0.05  # no cross-axis or vertical excursion


def test_tilt_and_thrust_limits_hold_under_extreme_commands():
    quad = backend()
    quad.reset(START[:1] + [0, 0, 1.0])
    frame, limit = quad.frame, quad.tables.gains.tilt_max_deg
    for command in ([[5.0, -5.0, 0.0]], [[0.0, 0.0, 3.0]], [[-4.0, 0.0, -1.0]]):
        _, _, samples = fly_velocity(quad, np.array(command), 1.0, dt=0.002)
        tilts = np.array([tilt_deg(rot.T)[0] for rot, _, _ in samples])
        motors = np.array([m for _, m, _ in samples])
        thrust = np.array([t for _, _, t in samples])
        assert tilts.max() <= 1.15 * limit, (command, tilts.max())
        assert motors.min() >= frame.thrust_min_n and motors.max() <= frame.thrust_max_n
        assert thrust.max() <= 4 * frame.thrust_max_n + 1e-12
    assert tilts.max() > 0.9 * limit  # the limit was reached, not just never approached
    _, _, samples = fly_velocity(quad, np.array([[0.0, 0.0, 3.0]]), 0.3, dt=0.002)
    cap = 4 * frame.thrust_max_n * quad.tables.gains.thrust_headroom
    assert max(t.max() for _, _, t in samples) == pytest.approx(cap)  # the climb is capped


def test_disturbances_change_the_flight_reproducibly_for_a_seed():
    disturbed = dict(odometry_noise_m=0.01, odometry_latency_s=0.1, command_drop_rate=0.2,
                     wind_x_mps=1.0, gust_std_mps=0.3, thrust_mismatch=0.05, downwash=True)

    def flight(**params):
        quad = backend(**params)
        state = quad.reset(START)
        seen, true = [], []
        for _ in range(40):
            state = quad.step(np.clip(START + [0.5, 0, 0] - state.positions, -0.5, 0.5), 0.05)
            seen.append(state.positions)
            true.append(quad.true_state.positions)
        return np.array(seen), np.array(true)

    calm_seen, calm = flight()
    seen_a, true_a = flight(**disturbed, seed=1)
    seen_b, true_b = flight(**disturbed, seed=1)
    _, true_c = flight(**disturbed, seed=2)
    np.testing.assert_array_equal(true_a, true_b)
    np.testing.assert_array_equal(seen_a, seen_b)
    assert np.abs(true_a - calm).max() > 0.01
    assert np.abs(true_a - true_c).max() > 1e-3
    np.testing.assert_array_equal(calm_seen, calm)  # off by default: odometry is the truth
    assert np.abs(seen_a - true_a).max() > 0.005  # noisy, late odometry


def test_odometry_latency_returns_the_state_of_earlier_ticks():
    quad = backend(odometry_latency_s=0.1)  # two 20 Hz ticks
    quad.reset(START)
    truths, seen = [], []
    for _ in range(6):
        seen.append(quad.step(np.full((2, 3), 0.3), 0.05).positions)
        truths.append(quad.true_state.positions)
    np.testing.assert_array_equal(seen[5], truths[3])


def test_downwash_sinks_the_lower_of_two_stacked_drones():
    stacked = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, 1.35]])

    def lowest(downwash):
        quad = backend(downwash=downwash)
        quad.reset(stacked)
        z = []
        for _ in range(10):
            quad.step(np.zeros((2, 3)), 0.05)
            z.append(quad.true_state.positions[:, 2])
        return np.array(z)

    calm, washed = lowest(False), lowest(True)
    assert washed[:, 0].min() < calm[:, 0].min() - 0.005
    assert np.abs(washed[:, 1] - calm[:, 1]).max() < 0.005


def test_bad_commands_hold_the_last_and_shapes_are_checked():
    quad = backend()
    quad.reset(START)
    quad.step(np.full((2, 3), 0.2), 0.05)
    quad.step(np.array([[np.nan, 0, 0], [0.2, 0.2, 0.2]]), 0.05)
    assert quad.rejected_commands == 1
    with pytest.raises(Exception, match="shape"):
        quad.step(np.zeros((3, 3)), 0.05)
    with pytest.raises(Exception, match="positions"):
        quad.reset(np.zeros((2, 2)))
    assert replace(Config(), backend="quadrotor").quadrotor.physics_hz >= 500


def test_offscreen_rendering_with_egl(tmp_path):
    script = (
        "import numpy as np\n"
        "from skysim.config import Config\n"
        "from skysim.backends.quadrotor import make_quadrotor_backend\n"
        "from skysim.backends.quadrotor.render import frame, save_gif\n"
        "quad = make_quadrotor_backend(Config())\n"
        "quad.reset(np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 1.0]]))\n"
        "frames = []\n"
        "for _ in range(3):\n"
        "    quad.step(np.full((2, 3), 0.3), 0.05)\n"
        "    frames.append(frame(quad, 160, 120))\n"
        "assert frames[0].shape == (120, 160, 3) and frames[0].std() > 1\n"
        f"save_gif(frames, {str(tmp_path / 'flight.gif')!r})\n")
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                            timeout=120, env={**os.environ, "MUJOCO_GL": "egl"})
    assert result.returncode == 0, result.stderr[-2000:]
    assert (tmp_path / "flight.gif").stat().st_size > 1000


def test_a_static_obstacle_is_hit_and_counted():
    quad = make_quadrotor_backend(Config(), obstacles=[((1.0, 0.0, 1.0), (0.2, 1.0, 1.0))])
    quad.reset(START[:1])
    for _ in range(40):
        quad.step(np.array([[0.5, 0.0, 0.0]]), 0.05)
    contacts = quad.diagnostics()["contacts"]
    assert contacts["drone_ground"] == 1 and contacts["drone_drone"] == 0
    assert quad.true_state.positions[0, 0] < 0.8  # stopped by the wall at x = 0.8
