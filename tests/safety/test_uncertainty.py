"""Uncertain drones in the filters: pairs keep r + u_i + u_j, uncertain drones hold still."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from skysim.config import Config
from skysim.safety.apf import ApfFilter, apf_velocities
from skysim.safety.cbf import CbfFilter, osqp_available
from skysim.safety.uncertainty import grown_pairs, uncertainty_of
from skysim.types import SwarmState

DT = 0.05


def _state(p, u=None, v=None):
    p = np.asarray(p, dtype=float)
    return SwarmState(p, np.zeros_like(p) if v is None else v, 0.0, uncertainty_m=u)


def test_grown_pairs_match_brute_force():
    rng = np.random.default_rng(3)
    p = rng.uniform(-4, 4, (80, 3))
    u = np.zeros(80)
    u[[5, 17, 60]] = [0.4, 1.3, 0.05]
    i, j, radius = grown_pairs(p, 0.8, u)
    d = np.linalg.norm(p[:, None] - p[None], axis=2)
    want = {(a, b) for a in range(80) for b in range(a + 1, 80) if d[a, b] < 0.8 + u[a] + u[b]}
    found = set(zip(i.tolist(), j.tolist(), strict=True))
    assert want <= found
    assert (i < j).all() and len(found) == i.size  # unique, ordered
    np.testing.assert_allclose(radius, 0.8 + u[i] + u[j])


def test_uncertainty_is_checked_and_zero_means_none():
    assert uncertainty_of(_state(np.zeros((2, 3)))) is None
    assert uncertainty_of(_state(np.zeros((2, 3)), np.zeros(2))) is None
    with pytest.raises(ValueError, match="shape"):
        uncertainty_of(_state(np.zeros((2, 3)), np.zeros(3)))
    with pytest.raises(ValueError, match=">= 0"):
        uncertainty_of(_state(np.zeros((2, 3)), np.array([0.0, -1.0])))


def test_apf_repels_inside_the_grown_radius_and_holds_the_uncertain_drone():
    p = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 1.0]])  # 1 m apart: outside r_min = 0.8
    apf = ApfFilter(Config())
    quiet = apf.filter(_state(p), p, DT)
    np.testing.assert_array_equal(quiet.velocities, 0.0)
    assert quiet.info["pairs"] == 0
    grown = apf.filter(_state(p, np.array([0.3, 0.0])), p, DT)
    # r_min + u_0 + u_1 = 1.1 m > 1 m: Krep (1.1 - 1.0) = 0.2 m/s pushes drone 1 along +X
    np.testing.assert_allclose(grown.velocities[1], [0.2, 0.0, 0.0], atol=1e-12)
    np.testing.assert_array_equal(grown.velocities[0], 0.0)  # the stale drone: zero
    assert grown.active.all() and grown.info["pairs"] == 1


def test_apf_without_uncertainty_is_bit_for_bit_the_papers():
    rng = np.random.default_rng(0)
    p, g = rng.uniform(-2, 2, (40, 3)), rng.uniform(-2, 2, (40, 3))
    params = Config().apf
    plain = apf_velocities(p, g, params)
    zero = apf_velocities(p, g, params, None)
    np.testing.assert_array_equal(plain[0], zero[0])
    none = ApfFilter(replace(Config(), apf=replace(params, deadlock=False)))
    np.testing.assert_array_equal(none.filter(_state(p, np.zeros(40)), g, DT).velocities,
                                  plain[0])


def _approach(filter_, u0: float, seconds: float = 12.0) -> float:
    """Drone 1 flies at stale drone 0 (goal beyond it); the closest centre distance, m."""
    p = np.array([[0.0, 0.0, 1.5], [3.0, 0.0, 1.5]])
    goals = np.array([[0.0, 0.0, 1.5], [-2.0, 0.0, 1.5]])
    u = np.array([u0, 0.0])
    closest = np.inf
    for _ in range(round(seconds / DT)):
        result = filter_.filter(_state(p, u), goals, DT)
        assert not result.velocities[0].any() or u0 == 0.0
        p = p + result.velocities * DT
        closest = min(closest, float(np.linalg.norm(p[1] - p[0])))
    return closest


def test_apf_equilibrium_moves_out_by_the_uncertainty():
    config = replace(Config(), apf=replace(Config().apf, deadlock=False))
    base = _approach(ApfFilter(config), 0.0)
    grown = _approach(ApfFilter(config), 0.5)
    assert grown - base == pytest.approx(0.5, abs=0.02), (base, grown)


@pytest.mark.parametrize("solver", ["decentralised", "osqp"])
def test_cbf_keeps_r_safe_plus_the_uncertainty(solver):
    if solver == "osqp" and not osqp_available():
        pytest.skip("osqp not installed")
    config = replace(Config(), filter="cbf", cbf=replace(Config().cbf, solver=solver,
                                                         deadlock=False))
    r_safe = config.apf.r_min + config.cbf.margin_m
    assert _approach(CbfFilter(config), 0.0) >= r_safe - 1e-9
    closest = _approach(CbfFilter(config), 0.6)
    assert r_safe + 0.6 - 1e-9 <= closest < r_safe + 0.6 + 0.05, closest


def test_orca_holds_the_uncertain_drone_and_keeps_most_of_the_grown_distance():
    from skysim.safety.orca import OrcaFilter

    config = replace(Config(), filter="orca")
    r_safe = config.apf.r_min + config.cbf.margin_m
    plain = _approach(OrcaFilter(config), 0.0)
    grown = _approach(OrcaFilter(config), 0.6)
    assert plain >= r_safe - 0.05, plain
    assert grown >= r_safe + 0.6 - 0.05, (plain, grown)  # measured 1.48 m (0.91 plain)
    filter_ = OrcaFilter(config)
    _approach(filter_, 0.6, seconds=0.5)
    assert filter_._sim.getAgentRadius(filter_._agents[0]) == pytest.approx(r_safe / 2 + 0.6)
    _approach(filter_, 0.0, seconds=0.5)  # data back: the radius shrinks again
    assert filter_._sim.getAgentRadius(filter_._agents[0]) == pytest.approx(r_safe / 2)
