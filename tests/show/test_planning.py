"""Planning and validation: the issue's Done-means, a crafted head-on swap, the limits."""

import numpy as np
import pytest

from skysim.show import plan_show, show_from_dict, show_series
from skysim.show.fly import fly_show
from skysim.show.resolve import PathLimits, plan_transition
from skysim.show.segments import Timeline

SWAP = {"drones": 2, "scene": [{"command": "swap with the drone directly opposite"}]}


def test_five_scene_show_for_100_drones_validates_and_flies_without_collisions(five_shapes):
    plan = five_shapes
    assert plan.n == 100 and len(plan.scenes) == 5
    summary = show_series(plan.timeline, 0.05).summary(plan.limits)
    assert summary["valid"], summary["problems"]
    assert summary["min_distance_m"] >= plan.limits.r_min_m
    flight = fly_show(plan)
    assert flight.metrics["collisions"] == 0
    assert flight.metrics["d_min_m"] >= plan.limits.r_min_m
    assert flight.metrics["show_flight"]["intervention_fraction"] == 0.0  # a validated show
    assert flight.metrics["show_flight"]["tracking_error_m"]["max"] < 1e-6


def test_head_on_swap_is_invalid_straight_and_valid_resolved():
    spec = show_from_dict(SWAP)
    straight = plan_show(spec, resolve=False)
    crossing = show_series(straight.timeline, 0.05).summary(straight.limits)
    assert not crossing["valid"] and crossing["min_distance_m"] < 0.1
    assert "r_min" in crossing["problems"][0]
    resolved = plan_show(spec)
    summary = show_series(resolved.timeline, 0.01).summary(resolved.limits)
    assert summary["valid"], summary["problems"]
    row = resolved.scenes[0].row()
    assert row["staggered_drones"] + row["detoured_drones"] >= 1
    assert row["unresolved_pairs"] == 0


def test_unresolved_crossing_makes_the_filter_intervene_in_flight():
    flight = fly_show(plan_show(show_from_dict(SWAP), resolve=False))
    assert flight.metrics["show_flight"]["intervened_drone_ticks"] > 0
    assert flight.metrics["show_flight"]["max_deviation_mps"] > 0.01
    assert flight.metrics["collisions"] == 0  # the runtime safety net held


@pytest.mark.parametrize("a_max", [0.3, 1.0])
def test_transitions_keep_speed_and_acceleration_limits(a_max):
    rng = np.random.default_rng(7)
    start = np.column_stack([np.arange(8.0) * 1.5, np.zeros(8), np.full(8, 2.0)])
    end = start[[1, 0, 3, 2, 5, 4, 7, 6]] + rng.uniform(-0.3, 0.3, (8, 3))  # head-on swaps
    limits = PathLimits(0.45, a_max, 0.85, 0.1, 0.5, 5.0, r_min_m=0.8)
    resolution = plan_transition(start, end, limits)
    assert resolution.detoured + resolution.staggered >= 4 and not len(resolution.conflicts)
    transition = resolution.transition
    t = np.arange(0.0, transition.duration_s, 0.01)
    pos, vel, acc = transition.sample(t)
    assert np.linalg.norm(vel, axis=2).max() <= 0.45 * (1 + 1e-6)
    assert np.linalg.norm(acc, axis=2).max() <= a_max * (1 + 1e-6)
    np.testing.assert_allclose(pos[-1], end, atol=1e-9)
    np.testing.assert_allclose(np.gradient(pos, t, axis=0)[1:-1], vel[1:-1], atol=2e-3)


def test_transition_s_is_a_minimum_and_slows_the_move():
    data = {"drones": 4, "scene": [{"command": "form a line at height 2 m", "hold_s": 0}]}
    quick = plan_show(show_from_dict(data))
    data["scene"][0]["transition_s"] = 30
    slow = plan_show(show_from_dict(data))
    assert quick.timeline.duration_s < 30 <= slow.timeline.duration_s
    speeds = [show_series(p.timeline, 0.05).max_speed.max() for p in (quick, slow)]
    assert speeds[1] < speeds[0]


def test_timeline_samples_are_continuous_across_segments(five_shapes):
    timeline: Timeline = five_shapes.timeline
    for start in timeline.starts[1:]:
        before, after = timeline.sample(np.array([start - 1e-7, start + 1e-7]))[0]
        np.testing.assert_allclose(before, after, atol=1e-5)


def test_a_scene_of_several_steps_gets_one_transition_per_step():
    data = {"drones": 4, "scene": [
        {"command": "form a line at height 2 m, then form a square at height 3 m",
         "hold_s": 1}]}
    plan = plan_show(show_from_dict(data))
    scene = plan.scenes[0]
    assert scene.steps == ("form a line at height 2 m", "form a square at height 3 m")
    assert len(scene.resolutions) == 2
    end = plan.timeline.sample(np.array([plan.timeline.duration_s]))[0][0]
    np.testing.assert_allclose(end[:, 2], 3.0)


def test_landing_pairs_on_the_ground_do_not_count():
    data = {"drones": 9, "scene": [{"command": "form a grid at height 2 m", "hold_s": 0},
                                   {"command": "land", "hold_s": 1}]}
    plan = plan_show(show_from_dict(data))
    summary = show_series(plan.timeline, 0.05).summary(plan.limits)
    assert summary["valid"], summary["problems"]
    end = plan.timeline.sample(np.array([plan.timeline.duration_s]))[0][0]
    np.testing.assert_allclose(end[:, 2], 0.0)


def test_a_single_drone_show_has_no_pair_and_is_valid():
    plan = plan_show(show_from_dict({"drones": 1, "scene": [{"command": "move 2 m forward"}]}))
    summary = show_series(plan.timeline, 0.05).summary(plan.limits)
    assert summary["valid"] and summary["min_distance_m"] is None
