"""Flight phases on MuJoCo: drones start resting on the ground, take off, land, stop motors."""

from __future__ import annotations

from dataclasses import replace
from types import SimpleNamespace

import mujoco  # noqa: F401  (the physics extra is part of `all`; these tests need it)
import numpy as np

from skysim.backends.quadrotor import landing, make_quadrotor_backend
from skysim.backends.quadrotor.contacts import ContactCounter
from skysim.config import Config
from skysim.control.session import Session
from skysim.telemetry.metrics import compute_metrics
from skysim.types import Plan


class PhasePlanner:
    """The offline planner's contract for "take off" (to 1 m) and "land"."""

    name = "phases"

    def plan(self, command, state, ctx):
        goals = state.positions.copy()
        goals[:, 2] = 0.0 if command == "land" else 1.0
        action = "land" if command == "land" else "takeoff"
        return Plan(command, self.name, goals, ordered=True,
                    spec={"kind": "relative", "action": action})


def test_landing_rules_stop_and_restart_motors():
    on = np.array([True, True, True, False, False, False])
    z = np.array([0.02, 0.02, 0.5, 0.0, 0.0, 0.0])
    speed = np.array([0.05, 0.05, 0.0, 0.0, 0.0, 0.0])
    cmd = np.array([[0.0, 0.0, -0.02],  # landing: motors stop
                    [0.3, 0.0, -0.02],  # asked to move sideways: keeps flying
                    [0.0, 0.0, -0.3],  # high up: keeps flying
                    [0.0, 0.0, 0.5],  # commanded up: restarts
                    [0.0, 0.0, 0.001],  # held where it rests: stays off
                    [0.4, 0.0, 0.01]])  # a far goal a little higher: restarts
    phase = landing.landing_phase(on, z, speed, cmd)
    np.testing.assert_array_equal(phase.motors_on, [False, True, True, True, False, True])
    np.testing.assert_array_equal(phase.ground_ok, [True, False, False, True, True, True])
    assert phase.command is cmd  # no touchdown descent: nothing is changed
    low = landing.landing_phase(np.array([True]), np.array([0.08]), np.array([0.08]),
                                np.array([[0.0, 0.0, -0.08]]))
    assert low.command[0, 2] == -landing.TOUCHDOWN_SPEED_MPS and low.ground_ok[0]


def test_a_landing_contact_is_not_an_accident():
    owner = np.array([-1, 0, 1, -1])  # the ground, two drones, an obstacle
    counter = ContactCounter(owner, ground_geom=0)
    counter.set_ground_ok(np.array([True, False]))
    for geom in ([[0, 1], [0, 2]], [[0, 1], [0, 2]], [[3, 1]]):
        counter.count(SimpleNamespace(contact=SimpleNamespace(geom=np.array(geom))))
    summary = counter.summary()
    assert counter.landed == {0} and counter.grounded == {1, 0}  # 0 hit the obstacle
    assert summary["drone_landed"] == 1 and summary["drone_ground_steps"] == 3


def test_a_drone_starts_resting_on_the_ground_with_its_motors_off():
    quad = make_quadrotor_backend(Config())
    quad.reset(np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 1.0]]))
    np.testing.assert_array_equal(quad.motors_on, [False, True])
    for _ in range(20):
        quad.step(np.zeros((2, 3)), 0.05)
    assert abs(quad.true_state.positions[0, 2]) < 0.005  # resting, not sinking or hopping
    assert (quad.motor_thrusts[0] == 0.0).all() and (quad.motor_thrusts[1] > 0.0).all()
    assert quad.diagnostics()["contacts"]["drone_ground"] == 0


def test_three_drones_take_off_from_the_ground_and_land_through_the_session():
    config = replace(Config(backend="quadrotor", filter="cbf"),
                     sim=replace(Config().sim, start="ground"))
    session = Session(config, 3, planner=PhasePlanner())
    quad = session.backend
    assert not quad.motors_on.any()
    up = session.command("take off", max_time_s=20.0)
    assert up.outcome == "converged", up.reason
    assert quad.motors_on.all()
    np.testing.assert_allclose(session.state.positions[:, 2], 1.0, atol=0.1)
    down = session.command("land", max_time_s=20.0)
    assert down.outcome == "converged", down.reason  # and settled for sim.settle_time_s
    assert not quad.motors_on.any() and (quad.motor_thrusts == 0.0).all()
    z = session.recorder.recording().positions[..., 2]
    assert z.min() > -0.005 and np.abs(z[-1]).max() < 0.01  # on the floor, not in it
    metrics = compute_metrics(session.recorder.recording(), config.sim, config.apf)
    contacts = quad.diagnostics()["contacts"]
    assert metrics["converged"] and metrics["collisions"] == 0
    assert contacts["drone_ground"] == 0 and contacts["drone_landed"] == 3
    assert contacts["drone_drone"] == 0
