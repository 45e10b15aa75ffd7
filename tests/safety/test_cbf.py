"""The CBF filter: separation invariant, minimal invasiveness, limits, fallbacks, config."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.spatial.distance import pdist

from skysim.backends.kinematic import KinematicBackend
from skysim.config import Config, config_from_dict
from skysim.errors import ConfigError
from skysim.plugins import load_plugins
from skysim.safety import cbf as cbf_module
from skysim.safety.apf import attraction
from skysim.safety.base import FILTERS
from skysim.safety.cbf import CbfFilter, cbf_velocities, osqp_available
from skysim.types import SwarmState

DT = 0.05
BASE = Config()
R_SAFE = BASE.apf.r_min + BASE.cbf.margin_m
SOLVERS = ["decentralised", *(["osqp"] if osqp_available() else [])]


def config(**cbf) -> Config:
    return replace(BASE, filter="cbf", cbf=replace(BASE.cbf, **cbf))


def fly(filt, start, goals, ticks):
    """Positions (T+1, N, 3) m and the last FilterResult of flying ``ticks`` ticks."""
    backend = KinematicBackend(velocity_lag_s=0.0)
    state = backend.reset(start)
    trace, result = [state.positions], None
    for _ in range(ticks):
        result = filt.filter(state, goals, DT)
        state = backend.step(result.velocities, DT)
        trace.append(state.positions)
    return np.array(trace), result


def dense_safe_points(rng: np.random.Generator, n: int, box: float) -> np.ndarray:
    """n points in a box x box x 1 m slab at z in [1, 2], pairwise >= R_SAFE (rejection)."""
    points: list[np.ndarray] = []
    while len(points) < n:
        p = rng.uniform((-box, -box, 1.0), (box, box, 2.0))
        if all(np.linalg.norm(p - q) >= R_SAFE for q in points):
            points.append(p)
    return np.array(points)


def test_registered_and_built_from_a_config():
    load_plugins()
    assert isinstance(FILTERS.create("cbf", config()), CbfFilter)


@pytest.mark.parametrize("solver", SOLVERS)
def test_output_equals_the_nominal_command_when_no_constraint_is_active(solver):
    p = np.array([[0.0, 0.0, 1.0], [3.0, 0.0, 1.0], [0.0, 3.0, 2.0]])
    goals = p + np.array([[2.0, 0.0, 0.0], [0.0, 0.1, 0.2], [-0.3, 0.0, 0.0]])
    nominal, _ = attraction(p, goals, BASE.apf)
    u, info = cbf_velocities(p, nominal, DT, BASE.apf, BASE.cbf, BASE.geofence, solver)
    np.testing.assert_allclose(u, nominal, atol=1e-7 if solver == "osqp" else 0.0)
    result = CbfFilter(config(solver=solver)).filter(SwarmState.at_rest(p), goals, DT)
    np.testing.assert_allclose(result.velocities, nominal, atol=1e-7 if solver == "osqp" else 0)
    assert not result.active.any() and info["pairs"] == 0


@pytest.mark.parametrize("solver", SOLVERS)
@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(2, 14))
def test_separation_invariant_under_random_dense_states_and_goals(solver, seed, n):
    rng = np.random.default_rng(seed)
    start = dense_safe_points(rng, n, box=1.2 + 0.12 * n)
    goals = rng.uniform((-2.0, -2.0, 0.5), (2.0, 2.0, 2.5), (n, 3))  # may overlap
    trace, _ = fly(CbfFilter(config(solver=solver)), start, goals, ticks=30)
    worst = min(pdist(positions).min() for positions in trace)
    assert worst >= R_SAFE - 1e-9


@settings(max_examples=10, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_pairs_already_too_close_never_get_closer(seed):
    rng = np.random.default_rng(seed)
    start = rng.uniform((-0.6, -0.6, 1.0), (0.6, 0.6, 1.6), (6, 3))
    goals = np.tile(start.mean(axis=0), (6, 1))  # everyone pulled together
    trace, _ = fly(CbfFilter(config(solver="decentralised")), start, goals, ticks=20)
    first = pdist(trace[0])
    for positions in trace[1:]:
        assert (pdist(positions) >= np.minimum(first, R_SAFE) - 1e-9).all()


@pytest.mark.parametrize("solver", SOLVERS)
def test_speed_limit_and_geofence_are_respected(solver):
    fence = BASE.geofence
    rng = np.random.default_rng(3)
    start = np.column_stack([np.linspace(8.0, 9.6, 5), np.linspace(-9.5, 9.5, 5),
                             np.linspace(0.3, 4.8, 5)])
    goals = start + rng.uniform(-30, 30, start.shape)  # far outside the fence
    trace, result = fly(CbfFilter(config(solver=solver)), start, goals, ticks=200)
    assert (trace >= np.array(fence.lower) - 1e-9).all()
    assert (trace <= np.array(fence.upper) + 1e-9).all()
    speeds = np.linalg.norm(np.diff(trace, axis=0) / DT, axis=-1)
    assert speeds.max() <= BASE.apf.v_max + 1e-9


def head_on_pair() -> tuple[np.ndarray, np.ndarray]:
    start = np.array([[-3.0, 0.0, 2.0], [3.0, 0.0, 2.0]])
    return start, start[::-1].copy()


@pytest.mark.parametrize("solver", SOLVERS)
def test_head_on_deadlock_is_detected_and_resolved(solver):
    start, goals = head_on_pair()
    stuck, _ = fly(CbfFilter(config(solver=solver, deadlock=False)), start, goals, 600)
    assert np.linalg.norm(stuck[-1] - goals, axis=1).min() > 2.0  # the classic trap
    trace, result = fly(CbfFilter(config(solver=solver)), start, goals, 600)
    assert np.linalg.norm(trace[-1] - goals, axis=1).max() <= 0.1
    # Each turned to its own right: drone 0 (flying +X) towards -Y, drone 1 towards +Y.
    assert trace[:, 0, 1].min() < -0.2 and trace[:, 1, 1].max() > 0.2
    assert min(pdist(p).min() for p in trace) >= R_SAFE - 1e-9


def test_converging_on_one_point_settles_without_circling():
    start = np.array([[-2.0, 0.0, 2.0], [2.0, 0.0, 2.0], [0.0, 2.0, 2.0]])
    goals = np.zeros((3, 3)) + (0.0, 0.0, 2.0)
    trace, result = fly(CbfFilter(config(solver="decentralised")), start, goals, 200)
    assert np.abs(trace[-1] - trace[-2]).max() < 1e-4  # stopped, safely apart
    assert min(pdist(p).min() for p in trace) >= R_SAFE - 1e-9


@pytest.mark.skipif(not osqp_available(), reason="osqp not installed")
def test_a_failed_osqp_solve_says_so_and_falls_back_to_a_safe_command(monkeypatch):
    monkeypatch.setattr(cbf_module, "solve_osqp", lambda *a, **k: (None, {"osqp_status": "x"}))
    start, goals = head_on_pair()
    start = start * 0.2  # 1.2 m apart, closing
    trace, result = fly(CbfFilter(config(solver="osqp")), start, goals, 40)
    assert result.info["solver_failed"] and result.info["solver"] == "decentralised"
    assert min(pdist(p).min() for p in trace) >= R_SAFE - 1e-9


def test_cbf_config_section_from_toml_dict_and_validation():
    cfg = config_from_dict({"filter": "cbf", "cbf": {"gamma": 0.5, "solver": "decentralised"}})
    assert cfg.cbf.gamma == 0.5 and cfg.cbf.solver == "decentralised"
    with pytest.raises(ConfigError, match="cbf.gamma"):
        config_from_dict({"cbf": {"gamma": 1.5}})
    with pytest.raises(ConfigError, match="cbf.solver"):
        config_from_dict({"cbf": {"solver": "magic"}})
    with pytest.raises(ConfigError, match="sensing_radius_m"):
        CbfFilter(config(sensing_radius_m=0.85))
    with pytest.raises(ConfigError, match="cbf.route "):
        config_from_dict({"cbf": {"route": "sometimes"}})
    with pytest.raises(ConfigError, match="route_spacing_m"):
        CbfFilter(config(route_spacing_m=0.7))


def test_pair_rows_are_shared_out_by_who_closes_the_gap():
    p = np.array([[0.0, 0.0, 1.0], [0.85, 0.0, 1.0], [5.0, 0.0, 1.0], [5.85, 0.0, 1.0]])
    problem = cbf_module.barrier_problem(p, 0.05, BASE.apf, BASE.cbf, BASE.geofence)
    # drone 0 follows drone 1, which flies on; drones 2 and 3 are at rest
    nominal = np.array([[0.5, 0.0, 0.0], [0.5, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    owner, _, c = cbf_module.split_rows(problem, nominal)
    pairs = problem.i.size
    assert np.allclose(c[:pairs] + c[pairs:], -problem.b)  # the shares add up to row (1)
    assert (c <= 0).all()  # so u = 0 meets every share
    share = dict(zip(owner.tolist(), c.tolist(), strict=True))  # one pair row each here
    budget = {d: float(problem.b[(problem.i == d) | (problem.j == d)][0]) for d in range(4)}
    assert share[0] < -0.9 * budget[0]  # the follower gets most of the budget,
    assert share[1] > -0.1 * budget[1]  # the leader little more than "do not approach"
    assert np.isclose(share[2], -0.5 * budget[2])  # at rest: reciprocal halves
