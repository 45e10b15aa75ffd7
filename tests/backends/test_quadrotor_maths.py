"""The quadrotor's pure maths (no MuJoCo): airframes, mixer, cascade, disturbances, config."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from skysim.backends.quadrotor import controller as ctl
from skysim.backends.quadrotor import disturbances as dist
from skysim.backends.quadrotor.airframe import AIRFRAME_DIR, GRAVITY_MPS2, load_airframe
from skysim.config import config_from_dict
from skysim.config.quadrotor import AIRFRAMES, QuadrotorParams
from skysim.errors import ConfigError

LEVEL = np.eye(3).reshape(9, 1)  # one drone, component-major (9, N)


@pytest.mark.parametrize("name", AIRFRAMES)
def test_every_airframe_number_has_a_source_comment(name):
    frame = load_airframe(name)
    assert 1.2 < frame.thrust_to_weight < 3.0
    for line in (AIRFRAME_DIR / f"{name}.toml").read_text().splitlines():
        if re.match(r"^\w+\s*=\s*[-\d\[]", line):
            assert "#" in line and len(line.split("#", 1)[1].strip()) > 3, line


def test_unknown_airframe_is_a_config_error_listing_the_valid_ones():
    with pytest.raises(ConfigError, match="cf21"):
        load_airframe("nope")


def test_mixer_and_allocation_invert_and_hover_splits_evenly():
    frame = load_airframe("cf21")
    tables = ctl.make_tables(frame)
    np.testing.assert_allclose(ctl.mixer(frame) @ tables.allocation, np.eye(4), atol=1e-9)
    motors = tables.allocation @ np.array([frame.weight_n, 0.0, 0.0, 0.0])
    np.testing.assert_allclose(motors, frame.weight_n / 4)
    # a positive roll torque comes from the left motors (+y), pitch from the back ones (-x)
    roll = tables.allocation @ np.array([0.0, 1e-4, 0.0, 0.0])
    assert (roll[[2, 3]] > 0).all() and (roll[[0, 1]] < 0).all()
    pitch = tables.allocation @ np.array([0.0, 0.0, 1e-4, 0.0])
    assert (pitch[[1, 2]] > 0).all() and (pitch[[0, 3]] < 0).all()


def test_velocity_loop_limits_tilt_and_thrust():
    tables = ctl.make_tables(load_airframe("cf21"))
    v_cmd = np.array([[10.0, 0.0, 0.0], [0.0, 0.0, 10.0], [0.0, 0.0, 0.0]]).T  # 3 drones
    acc, integral = ctl.desired_acceleration(v_cmd, np.zeros((3, 3)), np.zeros((3, 3)),
                                             tables, 0.01)
    tilt = np.degrees(np.arctan2(np.hypot(acc[0], acc[1]), acc[2]))
    assert tilt[0] == pytest.approx(tables.gains.tilt_max_deg)
    assert (np.abs(integral) <= tables.gains.integral_limit_m).all()
    target, thrust = ctl.attitude_target(acc, np.repeat(LEVEL, 3, axis=1), tables)
    assert thrust[1] == pytest.approx(4 * tables.thrust_max_n * tables.gains.thrust_headroom)
    assert thrust[2] == pytest.approx(tables.mass_kg * GRAVITY_MPS2)  # hold: hover thrust
    np.testing.assert_allclose(target[:, 2], 0.0, atol=1e-12)
    # forward: pitch the nose down (+pitch about y) by the limit; target a = -sin(pitch)
    assert target[1, 0] == pytest.approx(-math.sin(math.radians(tables.gains.tilt_max_deg)))


def test_inner_loop_is_the_cascade_and_clamps_motors():
    frame = load_airframe("cf21")
    tables = ctl.make_tables(frame)
    target = np.array([[0.1], [0.0], [0.0]])  # roll (left side up) target, one drone
    bias = ctl.motor_bias(target, np.array([frame.weight_n]), tables)
    out, scratch = np.zeros((4, 1)), np.zeros((4, 1))
    motors = ctl.inner_loop(LEVEL, np.zeros((6, 1)), bias, tables, out, scratch)
    wrench = ctl.mixer(frame) @ np.clip(bias[:, 0], frame.thrust_min_n, frame.thrust_max_n)
    np.testing.assert_allclose(ctl.mixer(frame) @ motors[:, 0], wrench)
    assert wrench[1] > 0 and abs(wrench[2]) < 1e-12  # a pure positive roll torque
    spin = np.zeros((6, 1))
    spin[3, 0] = 50.0  # fast roll rate: the rate loop brakes it, within the motor limits
    motors = ctl.inner_loop(LEVEL, spin, bias, tables, out, scratch)
    assert (motors >= frame.thrust_min_n).all() and (motors <= frame.thrust_max_n).all()
    assert (ctl.mixer(frame) @ motors[:, 0])[1] < 0


def test_apply_wrench_points_thrust_along_body_z():
    tables = ctl.make_tables(load_airframe("cf21"))
    pitch = math.radians(10)
    rot = np.array([[math.cos(pitch), 0, math.sin(pitch), 0, 1, 0,
                     -math.sin(pitch), 0, math.cos(pitch)]]).T
    out = ctl.apply_wrench(np.full((4, 1), 0.05), rot, tables, np.zeros((6, 1)),
                           np.zeros((4, 1)))
    np.testing.assert_allclose(out[:3, 0], 0.2 * np.array([math.sin(pitch), 0,
                                                           math.cos(pitch)]))
    np.testing.assert_allclose(out[3:, 0], 0.0, atol=1e-15)
    assert ctl.tilt_deg(rot)[0] == pytest.approx(10.0)


def test_motor_lag_is_exact_first_order():
    thrust = np.zeros((4, 1))
    alpha = -math.expm1(-0.002 / 0.03)
    for _ in range(15):  # 30 ms = one time constant
        ctl.motor_lag(np.ones((4, 1)), thrust, alpha)
    np.testing.assert_allclose(thrust, 1 - math.exp(-1), rtol=1e-9)


def test_gusts_are_seeded_and_have_the_stationary_std():
    rng_a, rng_b = np.random.default_rng(3), np.random.default_rng(3)
    gust_a = gust_b = np.zeros((3, 2000))
    for _ in range(40):
        gust_a = dist.gust_step(gust_a, 0.05, 2.0, 0.4, rng_a)
        gust_b = dist.gust_step(gust_b, 0.05, 2.0, 0.4, rng_b)
    np.testing.assert_array_equal(gust_a, gust_b)
    # after 2 s (one correlation time) the variance is 1 - e^-2 of the stationary one
    expected = 0.4 * math.sqrt(1 - math.exp(-2.0))
    assert gust_a[0].std() == pytest.approx(expected, rel=0.1)
    assert gust_a[2].std() == pytest.approx(expected / 2, rel=0.1)


def test_downwash_pushes_only_the_drone_below():
    positions = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, 1.3], [3.0, 0.0, 1.0]])
    force = dist.downwash_force(positions, np.full(3, 0.265))
    assert force[0, 2] < -0.01 and force[1, 2] == 0 and force[2, 2] == 0
    np.testing.assert_array_equal(force[:, :2], 0.0)
    side = dist.downwash_force(np.array([[0.0, 0.0, 1.0], [0.5, 0.0, 1.3]]), np.full(2, 0.265))
    assert -0.01 < side[0, 2] <= 0.0  # off the wake axis: much weaker


def test_air_force_is_drag_against_the_moving_air():
    force = dist.air_force(np.array([[1.0, 0.0, 0.0]]), np.array([0.0, 2.0, 0.0]),
                           np.zeros((1, 3)), 0.01)
    np.testing.assert_allclose(force, [[-0.01, 0.02, 0.0]])


def test_quadrotor_section_loads_from_toml_and_is_validated():
    config = config_from_dict({"quadrotor": {"airframe": "cf21_brushless", "physics_hz": 1000,
                                             "wind_x_mps": 1, "downwash": True}})
    assert config.quadrotor.physics_hz == 1000.0 and config.quadrotor.disturbed
    assert config.quadrotor.wind_mps == (1.0, 0.0, 0.0)
    assert not QuadrotorParams().disturbed
    for bad in ({"airframe": "x"}, {"physics_hz": 50}, {"command_drop_rate": 1.0},
                {"thrust_mismatch": -0.1}, {"nope": 1}):
        with pytest.raises(ConfigError, match="quadrotor"):
            config_from_dict({"quadrotor": bad})


def test_fused_loops_match_the_reference_cascade():
    frame = load_airframe("cf21")
    tables = ctl.make_tables(frame)
    rng = np.random.default_rng(3)
    n, dt, alpha = 64, 0.01, 0.06
    # random small attitudes (yaw included) as row-major rotation matrices, (9, N)
    angles = rng.uniform(-0.4, 0.4, (n, 3))
    rot = np.stack([_zyx(*a).ravel() for a in angles], axis=1)
    v_cmd, v = rng.normal(0, 2, (3, n)), rng.normal(0, 2, (3, n))
    v_cmd[:, :4] = 0.0
    v[:, :4] = 0.0  # hover: zero horizontal acceleration
    loop = ctl.FusedVelocityLoop(tables, n, dt)
    integral = rng.uniform(-0.6, 0.6, (3, n))
    loop.integral[:] = integral
    acc, integral = ctl.desired_acceleration(v_cmd, v, integral, tables, dt)
    target, thrust = ctl.attitude_target(acc, rot, tables)
    bias = ctl.motor_bias(target, thrust, tables)
    fused_bias, fused_thrust = loop(v_cmd, v, rot)
    np.testing.assert_allclose(loop.integral, integral, atol=1e-12)
    np.testing.assert_allclose(fused_thrust, thrust, rtol=1e-12)
    np.testing.assert_allclose(fused_bias, bias, rtol=1e-9, atol=1e-12)
    # one physics step of the inner loops, motor lag and wrench
    joint = rng.normal(0, 3, (6, n))
    motors = rng.uniform(0.0, 0.15, (4, n))
    gains = rng.uniform(0.8, 1.2, (4, n))
    rows = (np.ascontiguousarray(rot.T), np.ascontiguousarray(joint.T),
            np.ascontiguousarray(motors.T), np.zeros((n, 6)))
    external = np.zeros((n, 6))
    external[:, :3] = rng.normal(0, 0.01, (n, 3))  # drag: a world force at the body origin
    fused = ctl.FusedCascade(tables, *rows, alpha, np.ascontiguousarray(gains.T), external)
    fused.set_bias(bias)
    fused.step()
    out, scratch = np.zeros((4, n)), np.zeros((4, n))
    ctl.motor_lag(ctl.inner_loop(rot, joint, bias, tables, out, scratch), motors, alpha)
    force = ctl.apply_wrench(motors * gains, rot, tables, np.zeros((6, n)), np.zeros((4, n)))
    np.testing.assert_allclose(rows[2], motors.T, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(rows[3], force.T + external, rtol=1e-9, atol=1e-15)


def _zyx(roll: float, pitch: float, yaw: float) -> np.ndarray:
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch),
                              math.sin(pitch), math.cos(yaw), math.sin(yaw))
    return (np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
            @ np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
            @ np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]]))


def test_contact_counter_paths_agree():
    from types import SimpleNamespace

    from skysim.backends.quadrotor import contacts

    owner = np.array([-1, 0, 1, 2, 3, -1])  # ground, four drones, an obstacle
    steps = [[[0, 1], [2, 3]], [[0, 1], [2, 3]], [[3, 2], [5, 4]], [[1, 4]]]
    few, many = contacts.ContactCounter(owner), contacts.ContactCounter(owner)
    for geom in steps:
        data = SimpleNamespace(contact=SimpleNamespace(geom=np.array(geom, dtype=np.int32)))
        few.count(data)
        big = np.array(geom * (contacts._FEW + 1), dtype=np.int32)  # the numpy path
        many.count(SimpleNamespace(contact=SimpleNamespace(geom=big)))
    assert few.summary() == many.summary()
    assert few.summary()["drone_drone_pairs"] == [(0, 3), (1, 2)]
    assert few.drone_drone_steps == 4 and few.drone_world_steps == 3
    assert few.grounded == {0, 3}
