"""The CBF's box barrier with drones on the ground: rest stays feasible, landing relaxes only
the floor, and the sides and the ceiling always hold."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from skysim.config import Config
from skysim.safety.cbf import CbfFilter, barrier_problem, cbf_velocities, osqp_available
from skysim.safety.fence_box import fence_box, landing_floor
from skysim.types import SwarmState

DT = 0.05
BASE = Config()
FENCE = BASE.geofence
SOLVERS = ["decentralised", *(["osqp"] if osqp_available() else [])]


def box(p, floor=None):
    return fence_box(np.asarray(p, dtype=float), DT, BASE.apf.v_max, BASE.cbf.geofence_gamma,
                     FENCE, floor)


def test_inside_the_fence_the_box_is_the_barrier_of_each_face():
    lo, hi = box([[0.0, 0.0, 0.25], [0.0, 9.99, 4.99]])
    g = BASE.cbf.geofence_gamma / DT
    np.testing.assert_allclose(lo[0], [-0.5, -0.5, -g * 0.05])
    np.testing.assert_allclose(hi[1], [0.5, g * 0.01, g * 0.01])


def test_a_drone_outside_a_face_may_rest_or_come_back_but_not_go_further():
    outside = [[0.0, 0.0, 0.0], [10.5, 0.0, 1.0], [0.0, -10.5, 5.5]]  # ground, x, y and top
    lo, hi = box(outside)
    assert (lo <= 0.0).all() and (hi >= 0.0).all()  # u = 0 is feasible
    assert lo[0, 2] == 0.0 and hi[0, 2] == BASE.apf.v_max  # on the ground: stay or climb
    assert hi[1, 0] == 0.0 and lo[1, 0] == -BASE.apf.v_max
    assert lo[2, 1] == 0.0 and hi[2, 2] == 0.0


def test_only_the_floor_of_a_landing_drone_is_relaxed():
    goals = np.array([[0.0, 0.0, 0.0], [10.0, 10.0, 0.0], [1.0, 0.0, 0.2]])
    floor = landing_floor(goals, FENCE)
    np.testing.assert_array_equal(floor, [0.0, 0.0, FENCE.z_min])
    p = np.array([[0.0, 0.0, 0.05], [10.0, 10.0, 0.5], [1.0, 0.0, 0.15]])
    lo, hi = box(p, floor)
    g = BASE.cbf.geofence_gamma / DT
    assert lo[0, 2] == pytest.approx(-g * 0.05)  # may descend to the ground
    assert lo[2, 2] == 0.0  # not landing: held at the fence floor
    np.testing.assert_array_equal(hi[1, :2], [0.0, 0.0])  # the corner still holds


@pytest.mark.parametrize("solver", SOLVERS)
def test_grounded_drones_may_rest_and_climb(solver):
    p = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]])
    nominal = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.5], [0.3, 0.0, 0.0]])
    u, _ = cbf_velocities(p, nominal, DT, BASE.apf, BASE.cbf, FENCE, solver)
    np.testing.assert_allclose(u, nominal, atol=1e-6)  # nothing forces a climb


@pytest.mark.parametrize("solver", SOLVERS)
def test_a_landing_descends_to_the_ground_and_never_below(solver):
    config = replace(BASE, filter="cbf", cbf=replace(BASE.cbf, solver=solver))
    filt = CbfFilter(config)
    p = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 1.0]])
    goals = p * [1.0, 1.0, 0.0]
    for _ in range(200):
        u = filt.filter(SwarmState.at_rest(p), goals, DT).velocities
        p = p + u * DT
        assert (p[:, 2] >= 0.0).all()
    assert p[:, 2].max() < 0.01


def test_the_problem_defaults_to_the_fence_floor():
    p = np.array([[0.0, 0.0, 0.25]])
    default = barrier_problem(p, DT, BASE.apf, BASE.cbf, FENCE)
    ground = barrier_problem(p, DT, BASE.apf, BASE.cbf, FENCE, np.zeros(1))
    assert ground.lo[0, 2] < default.lo[0, 2] < 0.0
