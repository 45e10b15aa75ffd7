"""Commands of several steps in the live session: flown in order, each re-planned from where
the drones are when the one before it ends (converged, stalled or past its time limit)."""

from dataclasses import replace

import numpy as np
from web_support import step_until

from skysim.config import Config
from skysim.errors import PlanRejected
from skysim.planners.offline import OfflinePlanner
from skysim.web.live import LiveSession

SEQUENCE = "take off to 2 m, then form a circle of radius 3 m, then land"


def test_the_steps_fly_in_order_and_each_converges(live):
    record = live.command(SEQUENCE)
    step_until(live, lambda: record.status == "flying")
    info = record.to_dict()
    assert [s["command"] for s in info["steps"]] == ["take off to 2 m",
                                                     "form a circle of radius 3 m", "land"]
    assert info["step"] == 0 and info["message"] == "step 1/3: take off to 2 m"
    assert info["read_back"].startswith("3 steps: 1. take-off")
    assert all(s["read_back"].startswith("read back: ") for s in info["steps"])
    seen = set()
    step_until(live, lambda: seen.add((record.step, record.steps[record.step]["status"]))
               or record.done, max_steps=6000)
    assert {(1, "flying"), (2, "flying")} <= seen  # each step became current in turn
    assert record.status == "converged", record.message
    assert [s["status"] for s in record.steps] == ["converged"] * 3
    assert record.message == f"converged in {record.convergence_time_s:.1f} s (3 steps)"
    assert np.abs(live.session.state.positions[:, 2]).max() <= 0.11  # landed
    radii = np.hypot(*live.session.state.positions[:, :2].T)
    assert np.allclose(radii, 3.0, atol=0.11)  # landed where the circle was
    live.step()
    events = live.session.recorder.recording().events
    applied = [e.data["command"] for e in events if e.kind == "plan_applied"]
    assert applied == ["take off to 2 m", "form a circle of radius 3 m", "land"]


def test_a_step_past_its_time_limit_hands_over_to_the_next_planned_from_here():
    sim = replace(Config().sim, max_time_s=1.0)
    live = LiveSession(replace(Config(), sim=sim), 10)
    try:
        start = live.session.state.positions.copy()
        record = live.command("move 4 m forward, then move 1 m up")
        step_until(live, lambda: record.step == 1 and record.steps[1]["status"] == "flying")
        assert record.steps[0]["status"] == "time_limit" and record.status == "flying"
        goals = live.session.goals
        moved = goals[:, 0] - start[:, 0]
        # Re-planned from where the drones were at the hand-over (about 0.5 m forward at
        # 0.5 m/s), not from step 1's goals 4 m ahead.
        assert moved.min() > 0.2 and moved.max() < 1.5
        assert np.allclose(goals[:, 2] - start[:, 2], 1.0, atol=0.05)
        step_until(live, lambda: record.done)
        assert record.status == "converged" and "(2 steps)" in record.message
    finally:
        live.close()


def test_a_newer_command_mid_sequence_skips_the_steps_left(live):
    record = live.command(SEQUENCE)
    step_until(live, lambda: record.status == "flying")
    held = live.stop_all()
    assert held.status == "held" and record.status == "stopped"
    assert [s["status"] for s in record.steps] == ["stopped", "skipped", "skipped"]
    for _ in range(100):
        live.step()
    assert live.status == "holding" and record.step == 0


class _NoLanding(OfflinePlanner):
    """Plans a whole sequence, but refuses "land" asked on its own (as a re-plan is)."""

    def plan(self, command, state, ctx):
        if command == "land":
            raise PlanRejected("the landing pad is closed")
        return super().plan(command, state, ctx)


def test_a_step_whose_re_plan_fails_ends_the_command_and_holds():
    live = LiveSession(Config(), 6, planner=_NoLanding())
    try:
        record = live.command("take off to 2 m, then land")
        step_until(live, lambda: record.done)
        assert record.status == "rejected" and "step 2 ('land')" in record.reason
        assert "landing pad is closed" in record.message
        assert [s["status"] for s in record.steps] == ["converged", "rejected"]
        assert np.allclose(live.session.goals[:, 2], 2.0)  # holding the take-off goals
    finally:
        live.close()


def test_a_command_with_an_impossible_step_is_refused_before_anything_moves(live):
    goals = live.session.goals.copy()
    record = live.command("take off to 2 m, then form a circle of radius 30 m")
    step_until(live, lambda: record.done)
    assert record.status == "rejected" and "step 2" in record.reason
    assert record.steps == [] and np.array_equal(live.session.goals, goals)
