"""Time-varying commands: parsed, resolved against v_max and the fence, read back, refused
when they cannot be flown as said."""

import numpy as np
import pytest

from skysim.errors import CommandNotUnderstood, NotFlown, PlanRejected
from skysim.formations.motion import Motion, end_positions
from skysim.planners import PlanContext
from skysim.planners.offline import OfflinePlanner, parse_command
from skysim.planners.offline.sequence import split_steps
from skysim.planners.timed import MotionRequest, motion_of
from skysim.types import SwarmState


def _circle(radius: float = 3.0, n: int = 10, z: float = 2.0) -> SwarmState:
    angles = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return SwarmState.at_rest(np.c_[radius * np.cos(angles), radius * np.sin(angles),
                                    np.full(n, z)])


def _plan(text: str, state: SwarmState | None = None, v_max: float = 1.0):
    return OfflinePlanner().plan(text, state or _circle(), PlanContext(v_max=v_max))


@pytest.mark.parametrize(("text", "expected"), [
    ("rotate the circle continuously at 12 degrees per second for 15 seconds",
     MotionRequest("spin", rate_deg_s=12.0, duration_s=15.0, continuous=True)),
    ("spin the sphere for 20 s", MotionRequest("spin", duration_s=20.0)),
    ("orbit the point (2, 0) once every 30 s",
     MotionRequest("orbit", period_s=30.0, pivot=(2.0, 0.0))),
    ("breathe: grow and shrink the circle by 1 m every 8 s",
     MotionRequest("breathe", period_s=8.0, amplitude_m=1.0)),
    ("a wave along the line", MotionRequest("wave")),
    ("hold for 5 s", MotionRequest("hold", duration_s=5.0)),
    ("spin it at 6 deg/s clockwise for half a minute",
     MotionRequest("spin", rate_deg_s=6.0, duration_s=30.0, clockwise=True)),
    ("rotate the formation 90 degrees in 10 seconds",
     MotionRequest("spin", duration_s=10.0, angle_deg=90.0)),
    ("spin twice at 0.05 turns per second", MotionRequest("spin", rate_deg_s=18.0, turns=2.0)),
])
def test_the_issue_commands_parse_to_motions(text, expected):
    assert parse_command(text) == expected


def test_grow_and_shrink_is_one_step_and_then_splits():
    assert split_steps("breathe: grow and shrink the circle by 1 m every 8 s") == [
        "breathe: grow and shrink the circle by 1 m every 8 s"]
    assert split_steps("form a circle, spin it for 10 s, then make a star and land") == [
        "form a circle", "spin it for 10 s", "make a star", "land"]


def test_spin_reads_back_in_words_and_ends_turned():
    plan = _plan("rotate the circle at 12 degrees per second for 15 seconds")
    assert "spinning at 12 deg/s counter-clockwise for 15 s" in plan.notes[0]
    assert "about (0, 0)" in plan.notes[0]
    motion = motion_of(plan.spec)
    assert motion is not None and motion.rate_deg_s == 12.0
    assert motion.duration_s == pytest.approx(15.0 + motion.ramp_s)
    start = _circle().positions
    turned = np.degrees(np.arctan2(plan.goals[0, 1], plan.goals[0, 0]) -
                        np.arctan2(start[0, 1], start[0, 0]))
    assert turned % 360 == pytest.approx(180.0, abs=1e-6)  # 12 deg/s x 15 s, the ramps included
    assert plan.ordered


def test_a_said_rate_too_fast_for_v_max_is_refused_with_the_rate_that_fits():
    with pytest.raises(PlanRejected, match=r"at most 8.5 deg/s fits.*0.63 m/s"):
        _plan("rotate the circle at 12 degrees per second for 15 seconds", v_max=0.5)


def test_a_chosen_rate_is_slowed_and_the_notes_say_so():
    plan = _plan("spin the circle for 20 s", _circle(radius=5.0), v_max=0.5)
    motion = motion_of(plan.spec)
    assert motion is not None
    assert abs(motion.rate_deg_s) * np.pi / 180 * 5.0 == pytest.approx(0.45, rel=1e-3)
    assert any(note.startswith("slowed to fit the speed limit") for note in plan.notes)


def test_an_orbit_leaving_the_fence_is_refused():
    with pytest.raises(PlanRejected, match="out of the geofence"):
        _plan("orbit the point (8, 0) once every 60 s", v_max=2.0)


def test_breathing_too_tight_is_refused():
    with pytest.raises(PlanRejected, match="below the safety radius"):
        _plan("shrink and grow the circle by 1.8 m every 20 s", _circle(radius=2.0))


@pytest.mark.parametrize("text", [
    "don't spin the circle for 10 s", "spin the circle for 10 s if it is calm",
    "never orbit the point (2, 0)", "can you tell me how long you would hold for 5 s?",
])
def test_negated_conditional_or_questioning_motions_are_not_flown(text):
    with pytest.raises(NotFlown):
        parse_command(text)


@pytest.mark.parametrize(("text", "match"), [
    ("spin the circle for 10 s wildly", "wildly"),
    ("spin the circle for 10 s at 5 deg/s every 20 s", "both a rate and a period"),
    ("spin for 10 s for 20 s", "two durations"),
    ("form a circle for 5 s", "circle"),
    ("orbit every 30 s", "point to circle"),
    ("a breathing wave along the line", "one motion at a time"),
])
def test_unclear_motions_are_refused_in_one_line(text, match):
    with pytest.raises(CommandNotUnderstood, match=match) as caught:
        _plan(text)
    assert "\n" not in str(caught.value)


def test_steps_plan_each_motion_from_the_one_before():
    plan = _plan("form a circle of radius 3 m at 2 m, then rotate it at 12 deg/s for 15 s, "
                 "then hold for 5 s")
    kinds = [step.spec.get("motion") for step in plan.steps]
    assert kinds == [None, "spin", "hold"]
    assert np.allclose(plan.steps[2].goals, plan.steps[1].goals)


def test_motion_dict_round_trip():
    motion = Motion("orbit", 31.0, rate_deg_s=-12.0, pivot=(2.0, 0.0), ramp_s=1.0)
    assert Motion.from_dict({"kind": "motion", **motion.to_dict()}) == motion
    base = _circle().positions
    assert end_positions(base, Motion("hold", 5.0)) == pytest.approx(base)
