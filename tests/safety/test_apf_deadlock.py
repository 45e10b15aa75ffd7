"""The right-hand deadlock rule under APF (issue 13): the paper's Scenario B swap from a circle."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from skysim.config import ApfParams, Config
from skysim.run import fly
from skysim.safety.apf import ApfFilter, apf_velocities
from skysim.scenario import Step
from skysim.types import SwarmState

SWAP = "All drones swap positions with the drone directly opposite to you."


def circle(n: int, radius: float, height: float = 2.0) -> np.ndarray:
    """(n, 3) m: n drones evenly on a horizontal circle, drone 0 on +X."""
    angle = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    return np.column_stack([radius * np.cos(angle), radius * np.sin(angle),
                            np.full(n, height)])


def apf_config(**apf: object) -> Config:
    config = Config(filter="apf")
    return replace(config, apf=replace(config.apf, **apf))


def swap_metrics(config: Config, n: int, radius: float) -> tuple[dict, float]:
    """Fly the swap from an exact circle; returns (metrics, largest final goal error m)."""
    result = fly(config, n, [Step(SWAP, 90.0)], positions=circle(n, radius))
    rec = result.recording
    error = np.linalg.norm(rec.positions[-1] - rec.goals[-1], axis=1).max()
    return result.metrics, float(error)


@pytest.mark.parametrize(("n", "radius", "d_floor"), [(10, 3.0, 0.45), (30, 6.0, 0.25)])
def test_apf_swap_from_a_circle_resolves_the_symmetric_deadlock(n, radius, d_floor):
    metrics, error = swap_metrics(Config(), n, radius)  # APF is the default filter
    assert metrics["filter"] == "apf"
    assert metrics["converged"] and metrics["segments"][-1]["converged"]
    assert error <= 0.1
    assert metrics["collisions"] == 0
    assert np.isfinite(metrics["d_min_m"]) and metrics["d_min_m"] > d_floor


def test_apf_deadlock_resolution_is_deterministic():
    first, second = swap_metrics(Config(), 10, 3.0)[0], swap_metrics(Config(), 10, 3.0)[0]
    for key in ("convergence_time_s", "d_min_m", "d_min_time_s", "ticks"):
        assert first[key] == second[key]


def test_paper_exact_apf_stalls_in_the_symmetric_equilibrium():
    metrics, error = swap_metrics(apf_config(deadlock=False), 10, 3.0)
    assert not metrics["converged"] and error > 3.0
    assert metrics["collisions"] == 0


@pytest.mark.parametrize("clamp", [True, False])
def test_no_blocked_drone_means_exactly_the_papers_equations(clamp):
    rng = np.random.default_rng(7)
    p = rng.uniform(-1.5, 1.5, (12, 3)) + [0.0, 0.0, 2.0]
    g = rng.uniform(-4.0, 4.0, (12, 3)) + [0.0, 0.0, 2.0]
    params = ApfParams(clamp_attraction=clamp)
    apf = ApfFilter(Config(apf=params))
    result = apf.filter(SwarmState.at_rest(p), g, 0.05)  # timers start at zero: no bias yet
    expected, active, info = apf_velocities(p, g, params)
    np.testing.assert_array_equal(result.velocities, expected)
    np.testing.assert_array_equal(result.active, active)
    assert info["pairs"] > 0 and result.info["pairs"] == info["pairs"]
    assert "deadlocked" in result.info


def test_blocked_pair_turns_right_and_keeps_the_speed_limit():
    p = np.array([[-0.3, 0.0, 2.0], [0.3, 0.0, 2.0]])  # head-on, inside r_min
    g = np.array([[3.0, 0.0, 2.0], [-3.0, 0.0, 2.0]])
    apf, state = ApfFilter(Config()), SwarmState.at_rest(p)
    for _ in range(30):
        v = apf.filter(state, g, 0.05).velocities
    assert (np.linalg.norm(v, axis=1) <= 0.5 + 1e-12).all()
    assert v[0, 1] < 0.0 < v[1, 1]  # each turns to its own right (clockwise from above)
    assert apf.deadlock is not None and (apf.deadlock.blocked_s > 0).all()
