"""Metrics on hand-made recordings whose answers are known."""

import json

import numpy as np
import pytest
from scipy.spatial.distance import pdist

from skysim.config import ApfParams, SimParams
from skysim.errors import InvalidInput
from skysim.telemetry import (
    Recording,
    collision_pairs,
    compute_metrics,
    convergence_time,
    min_distance_series,
    speed_series,
)
from skysim.telemetry.metrics import landed_mask
from skysim.types import Event

DT = 0.05


def _pair(separation, times):
    """Two drones on the X axis, ``separation`` (T,) m apart, centred at the origin, z=1."""
    positions = np.zeros((times.size, 2, 3))
    positions[:, 0, 0], positions[:, 1, 0] = -separation / 2, separation / 2
    positions[:, :, 2] = 1.0
    return positions


def test_two_drones_approaching_to_half_a_metre():
    times = np.arange(101) * DT  # 0 .. 5 s
    separation = 3.0 - np.minimum(times, 5.0 - times)  # 3 m -> 0.5 m at t=2.5 -> 3 m
    rec = Recording.from_arrays(times, _pair(separation, times))
    series = min_distance_series(rec.positions)
    np.testing.assert_allclose(series, separation)
    metrics = compute_metrics(rec, SimParams(), ApfParams(r_min=0.77))
    assert metrics["d_min_m"] == pytest.approx(0.5)
    assert metrics["d_min_time_s"] == pytest.approx(2.5)
    assert metrics["collisions"] == 0
    # below 0.77 m while |t - 2.5| < 0.27 s: ticks 2.25 .. 2.75 (11 ticks of 0.05 s)
    assert metrics["below_r_min_s"] == pytest.approx(11 * DT)


def test_kd_tree_path_matches_brute_force_for_large_swarms():
    rng = np.random.default_rng(3)
    positions = rng.uniform(-5, 5, size=(4, 260, 3))
    expected = [pdist(p).min() for p in positions]
    np.testing.assert_allclose(min_distance_series(positions), expected)
    small = positions[:, :40]
    np.testing.assert_allclose(min_distance_series(small), [pdist(p).min() for p in small])


def test_a_pair_dipping_below_contact_counts_once():
    times = np.arange(40) * DT
    positions = np.zeros((40, 3, 3))
    positions[..., 2] = 1.0  # flying (two landed drones touching are parked, see below)
    positions[:, 1, 0] = 1.0
    positions[10:20, 1, 0] = 0.05  # drones 0 and 1 touch for ten ticks
    positions[:, 2, 1] = 0.11  # drone 2 sits exactly at the contact distance: no collision
    rec = Recording.from_arrays(times, positions)
    assert collision_pairs(rec.positions, 0.11) == {(0, 1)}
    metrics = compute_metrics(rec, SimParams(), ApfParams())
    assert metrics["collisions"] == 1 and metrics["collision_pairs"] == [[0, 1]]
    assert metrics["d_min_m"] == pytest.approx(0.05)


def test_convergence_time_is_the_last_entry_into_tolerance():
    times = np.arange(61) * 0.1  # 0 .. 6 s
    x = np.maximum(0.0, 1.0 - 0.5 * times)  # reaches the goal (x=0) at t=2
    x[30:33] = 0.5  # knocked out of tolerance at t=3.0 .. 3.2, back at 3.3 s
    positions = np.zeros((61, 1, 3))
    positions[:, 0, 0] = x
    goals = np.zeros((1, 3))
    assert convergence_time(times, positions, goals, 0.12, 0.0) == pytest.approx(3.3)
    assert convergence_time(times, positions, goals, 0.12, 0.0, end_time=2.9) == \
        pytest.approx(1.8)  # 1 - 0.5 t <= 0.12 first at t = 1.8
    assert convergence_time(times, positions, goals, 0.12, 1.0, end_time=2.9) == \
        pytest.approx(0.8)  # measured from the start time
    assert convergence_time(times, positions, goals, 0.12, 0.0, end_time=3.1) is None
    assert convergence_time(times, positions + 1.0, goals, 0.12, 0.0) is None
    assert convergence_time(times, positions, goals, 0.12, 99.0) is None


def test_speeds_and_peaks():
    times = np.arange(4) * DT
    velocities = np.zeros((4, 2, 3))
    velocities[:, 0] = [0.3, 0.4, 0.0]  # 0.5 m/s
    velocities[2, 1] = [0.0, 0.0, -0.2]
    rec = Recording.from_arrays(times, np.zeros((4, 2, 3)) + [[0, 0, 1], [2, 0, 1]],
                                velocities=velocities)
    np.testing.assert_allclose(speed_series(velocities)[:, 0], 0.5)
    metrics = compute_metrics(rec)
    assert metrics["v_peak_mps"] == pytest.approx(0.5)
    assert metrics["v_mean_peak_mps"] == pytest.approx(0.35)


def _two_plan_run(reject_at=3.0):
    """One drone: hover at x=0, plan A (x=1) at t=1, rejected plan at 3 s, plan B (x=-1)
    at 6 s; it moves at 1 m/s straight to each goal."""
    times = np.round(np.arange(201) * DT, 10)  # 0 .. 10 s
    goals = np.zeros((201, 1, 3))
    goals[times >= 1.0, 0, 0] = 1.0
    goals[times >= 6.0, 0, 0] = -1.0
    x = np.zeros(201)
    for k in range(1, 201):
        x[k] = x[k - 1] + np.clip(goals[k - 1, 0, 0] - x[k - 1], -DT, DT)
    positions = np.zeros((201, 1, 3))
    positions[:, 0, 0] = x
    events = [
        Event(0.0, "command", "form A"),
        Event(1.0, "plan_applied", "A", {"command": "A", "planner": "offline",
                                          "latency_s": 0.2}),
        Event(reject_at, "plan_rejected", "bad", {"command": "bad", "reason": "geofence",
                                             "latency_s": 0.4}),
        Event(6.0, "plan_applied", "B", {"command": "B", "latency_s": 0.3}),
    ]
    return Recording.from_arrays(times, positions, goals=goals, events=events,
                                 filter_ms=np.linspace(0.0, 2.0, 201))


def test_segments_split_at_plan_events():
    metrics = compute_metrics(_two_plan_run(), SimParams(goal_tolerance_m=0.12), ApfParams())
    segments = metrics["segments"]
    assert [s["outcome"] for s in segments] == ["applied", "rejected", "applied"]
    assert [s["command"] for s in segments] == ["A", "bad", "B"]
    assert [s["start_s"] for s in segments] == [1.0, 3.0, 6.0]
    assert segments[1]["reason"] == "geofence"
    # A: x = t - 1 from t = 1; within 0.12 m of x=1 first at x = 0.9, t = 1.9
    assert segments[0]["convergence_time_s"] == pytest.approx(0.9)
    assert segments[1]["convergence_time_s"] == pytest.approx(0.0)  # already holding
    assert segments[2]["convergence_time_s"] == pytest.approx(1.9)  # x=1 -> -0.9
    assert all(s["converged"] for s in segments)
    assert segments[0]["v_peak_mps"] == pytest.approx(1.0)
    assert metrics["converged"] is True
    assert metrics["convergence_time_s"] == pytest.approx(1.9)
    assert metrics["planner_latency_s"] == pytest.approx(0.3)
    assert metrics["planner_latencies_s"] == pytest.approx([0.2, 0.4, 0.3])
    assert metrics["final_error_m"]["max"] == pytest.approx(0.0, abs=1e-9)
    assert metrics["filter_ms"]["max"] == pytest.approx(2.0)
    assert metrics["filter_ms"]["p50"] == pytest.approx(1.0)
    assert metrics["ticks"] == 201 and metrics["duration_s"] == pytest.approx(10.0)
    assert metrics["rate_hz"] == pytest.approx(20.0)


def test_a_rejection_mid_flight_does_not_cut_the_flight_short():
    metrics = compute_metrics(_two_plan_run(reject_at=1.5), SimParams(goal_tolerance_m=0.12))
    first, rejected, _ = metrics["segments"]
    assert first["converged"] and first["convergence_time_s"] == pytest.approx(0.9)
    assert rejected["converged"] and rejected["convergence_time_s"] == pytest.approx(0.4)
    assert first["end_s"] == 1.5 and metrics["converged"] is True


def test_a_segment_cut_short_is_not_converged():
    rec = _two_plan_run()
    cut = Recording.from_arrays(rec.times[:140], rec.positions[:140], goals=rec.goals[:140],
                                events=rec.events)  # ends at 6.95 s, B still flying
    metrics = compute_metrics(cut)
    assert metrics["segments"][2]["converged"] is False
    assert metrics["converged"] is False and metrics["convergence_time_s"] is None


def test_single_drone_metrics_are_json_clean():
    times = np.arange(10) * DT
    rec = Recording.from_arrays(times, np.ones((10, 1, 3)))
    metrics = compute_metrics(rec)
    assert metrics["drones"] == 1 and metrics["d_min_m"] is None
    assert metrics["d_min_time_s"] is None and metrics["collisions"] == 0
    assert metrics["below_r_min_s"] == 0.0 and metrics["segments"] == []
    assert metrics["converged"] is True and metrics["convergence_time_s"] == 0.0
    assert metrics["filter_ms"] == {"p50": None, "p99": None, "max": None}
    assert metrics["planner_latency_s"] is None
    json.dumps(metrics, allow_nan=False)
    assert np.isinf(min_distance_series(rec.positions)).all()


def test_empty_recording_is_refused():
    empty = Recording.from_arrays(np.zeros(0), np.zeros((0, 2, 3)))
    with pytest.raises(InvalidInput, match="empty"):
        compute_metrics(empty)



def test_landed_drones_are_parked_not_colliding_but_a_flyer_near_them_counts():
    times = np.arange(40) * DT
    positions = np.zeros((40, 3, 3))
    positions[:, 1, 0] = 0.05  # drones 0 and 1 rest on the ground 5 cm apart
    positions[:, 2] = [5.0, 0.0, 1.0]  # drone 2 flies ...
    positions[30:, 2] = [0.0, 0.5, 0.5]  # ... and comes to 0.71 m of drone 0
    rec = Recording.from_arrays(times, positions)
    landed = landed_mask(rec.positions)
    assert landed[:, :2].all() and not landed[:, 2].any()
    assert collision_pairs(rec.positions, 0.11) == {(0, 1)}  # without the landed mask
    metrics = compute_metrics(rec, SimParams(), ApfParams())
    assert metrics["collisions"] == 0 and metrics["collision_pairs"] == []
    assert metrics["d_min_m"] == pytest.approx(np.hypot(0.5, 0.5))
    assert metrics["below_r_min_s"] == pytest.approx(10 * DT)  # the flyer, not the parked


@pytest.mark.parametrize("n", [40, 260])  # all pairs, and the KD-tree path
def test_landed_pairs_are_left_out_of_d_min_on_both_paths(n):
    rng = np.random.default_rng(5)
    positions = rng.uniform((-5, -5, 0.5), (5, 5, 3), size=(3, n, 3))
    positions[:, :n // 2, 2] = 0.0  # half of them landed ...
    positions[:, 1, :2] = positions[:, 0, :2] + 0.01  # ... two of those 1 cm apart
    landed = landed_mask(positions)
    i, j = np.triu_indices(n, 1)
    expected = [np.linalg.norm(p[i] - p[j], axis=1)[~(down[i] & down[j])].min()
                for p, down in zip(positions, landed, strict=True)]
    np.testing.assert_allclose(min_distance_series(positions, landed), expected)
    everyone_down = np.zeros_like(landed) | True
    assert np.isinf(min_distance_series(positions, everyone_down)).all()
