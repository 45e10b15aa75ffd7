"""The deadlock resolver's upward escape: a boxed-in drone climbs only into free air."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from skysim.config import Config
from skysim.safety import deadlock as dl
from skysim.safety.deadlock import DeadlockResolver, free_above

BASE = Config()


def test_free_above_sees_only_the_air_one_metre_up():
    p = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, 2.0], [5.0, 0.0, 1.0], [5.0, 0.0, 3.5]])
    assert free_above(p, np.array([0, 1, 2]), 0.8).tolist() == [False, True, True]


def resolver(stuck: np.ndarray, z_max: float = 5.0) -> DeadlockResolver:
    params = replace(BASE.cbf)
    r = DeadlockResolver(params, BASE.apf.r_min, BASE.sim.goal_tolerance_m, z_max)
    r.blocked_s = np.where(stuck, params.deadlock_detect_s, 0.0)
    return r


def test_only_deadlocked_drones_with_free_air_above_climb():
    # drone 0: deadlocked under drone 1; drone 2: deadlocked, free above; drone 3: free.
    p = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, 2.0], [5.0, 0.0, 1.0], [9.0, 0.0, 1.0]])
    g = p + (3.0, 0.0, 0.0)
    nominal = np.tile((0.5, 0.0, 0.0), (4, 1))
    r = resolver(np.array([True, False, True, False]))
    biased = r.bias(p, g, nominal)
    climbs = biased[:, 2] - dl.rotate_right(nominal, r.angles())[:, 2]
    assert climbs[2] > 0.1 and abs(climbs[0]) < 1e-12 and abs(climbs[3]) < 1e-12


def test_no_climb_above_the_ceiling():
    # goals top at 2 m, z_max 3.5 m: the ceiling is min(2 + ESCAPE_ABOVE_M,
    # 3.5 - ESCAPE_BELOW_TOP_M)
    ceiling = min(2.0 + dl.ESCAPE_ABOVE_M, 3.5 - dl.ESCAPE_BELOW_TOP_M)
    p = np.array([[0.0, 0.0, ceiling + 0.1], [5.0, 0.0, ceiling - 0.5]])
    g = np.array([[3.0, 0.0, 2.0], [8.0, 0.0, 2.0]])
    nominal = np.tile((0.5, 0.0, 0.0), (2, 1))
    r = resolver(np.array([True, True]), z_max=3.5)
    climbs = r.bias(p, g, nominal)[:, 2] - dl.rotate_right(nominal, r.angles())[:, 2]
    assert abs(climbs[0]) < 1e-12
    assert np.isclose(climbs[1], dl.CLIMB_MPS * 0.5)


def test_a_drone_held_only_by_the_fence_is_never_deadlocked():
    # on the fence face y = y_max with its goal straight above: once marked deadlocked,
    # the right-hand turn points its vertical nominal at the fence; with no neighbour
    # rows its timer must run down so it climbs instead of pressing into the wall
    from skysim.backends.kinematic import KinematicBackend
    from skysim.safety.cbf import CbfFilter

    start = np.array([[0.0, BASE.geofence.y_max, 0.4], [5.0, 0.0, 1.0]])
    goals = np.array([[0.0, BASE.geofence.y_max, 2.0], [5.0, 0.0, 1.0]])
    safety, backend = CbfFilter(BASE), KinematicBackend(velocity_lag_s=0.0)
    state = backend.reset(start)
    safety.filter(state, goals, BASE.sim.dt)
    safety.deadlock.blocked_s[0] = BASE.cbf.deadlock_detect_s
    for _ in range(200):
        state = backend.step(safety.filter(state, goals, BASE.sim.dt).velocities, BASE.sim.dt)
    assert np.linalg.norm(state.positions[0] - goals[0]) < BASE.sim.goal_tolerance_m
