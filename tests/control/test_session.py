"""The loop end to end on the kinematic backend: the paper's Scenario B and failure modes."""

import threading
import time

import numpy as np
import pytest
from scipy.spatial.distance import pdist

from skysim.config import Config, PlannerParams
from skysim.control.session import Session
from skysim.formations.shapes import circle
from skysim.types import Plan

SWAP = "All drones swap positions with the drone directly opposite to you."
CIRCLE = "Form a circle of radius 3m at height 2m centered at zero."


def min_distance(recording):
    return min(pdist(p).min() for p in recording.positions)


def test_swap_at_n10_converges_without_collision_within_the_speed_limit():
    session = Session(Config(), 10)
    first = session.command(CIRCLE)
    assert first.outcome == "converged"
    before = session.state.positions.copy()
    swap = session.command(SWAP, max_time_s=90)
    assert swap.outcome == "converged", swap.reason
    after = session.state.positions
    # every drone ends where its antipode started
    centre = before.mean(axis=0)
    for i in range(10):
        mirrored = 2 * centre - before[i]
        assert np.linalg.norm(after[i] - mirrored) < 0.15
    recording = session.recorder.recording()
    assert min_distance(recording) > 0.11
    speeds = np.linalg.norm(recording.velocities, axis=2)
    assert speeds.max() <= 0.5 + 1e-9


def test_converge_on_one_point_at_n10_keeps_drones_apart():
    session = Session(Config(), 10)
    outcome = session.command("All drones converge on one point.", max_time_s=30)
    assert outcome.flown and outcome.outcome != "converged"  # APF keeps them apart
    recording = session.recorder.recording()
    assert min_distance(recording) > 0.11
    assert np.linalg.norm(recording.velocities, axis=2).max() <= 0.5 + 1e-9


def test_without_a_filter_the_swap_collides():
    session = Session(Config(filter="none"), 10)
    session.command(CIRCLE)
    session.command(SWAP, max_time_s=30)
    assert min_distance(session.recorder.recording()) < 0.11


def test_an_out_of_fence_plan_is_rejected_and_the_swarm_holds():
    session = Session(Config(), 6)
    start = session.state.positions.copy()
    outcome = session.command("Form a circle of radius 15 m at height 2 m.")
    assert outcome.outcome == "rejected" and "geofence" in outcome.reason
    session.hold(2.0)
    np.testing.assert_allclose(session.state.positions, start, atol=1e-9)
    kinds = [e.kind for e in session.recorder.recording().events]
    assert kinds[:2] == ["command", "plan_rejected"]


def test_nonsense_is_not_flown_and_recorded():
    session = Session(Config(), 4)
    outcome = session.command("make me a sandwich")
    assert outcome.outcome == "failed"
    assert any(e.kind == "plan_failed" for e in session.recorder.recording().events)


class SlowPlanner:
    """A planner that takes ``delay`` s of wall time, to exercise the worker."""

    name = "slow"

    def __init__(self, delay, goals=None):
        self.delay = delay
        self.goals = goals
        self.release = threading.Event()

    def plan(self, command, state, ctx):
        self.release.wait(self.delay)
        goals = state.positions + [0, 0, 1] if self.goals is None else self.goals
        return Plan(command, self.name, np.asarray(goals, dtype=float), ordered=True,
                    latency_s=self.delay)


def test_the_swarm_holds_while_a_plan_is_pending():
    planner = SlowPlanner(1.0)
    session = Session(Config(), 3, planner=planner)
    start = session.state.positions.copy()
    outcome = session.command("up")
    assert outcome.outcome == "converged"
    recording = session.recorder.recording()
    applied = next(e.time_s for e in recording.events if e.kind == "plan_applied")
    assert applied >= 0.25  # hold ticks ran at wall pace after the 0.5 s grace
    held = recording.times < applied
    assert held.sum() >= 4
    expected = np.broadcast_to(start, (held.sum(), 3, 3))
    np.testing.assert_allclose(recording.positions[held], expected, atol=1e-12)


def test_a_plan_within_the_grace_window_costs_no_simulated_time():
    session = Session(Config(), 3, planner=SlowPlanner(0.2))
    session.command("up")
    applied = next(e for e in session.recorder.recording().events if e.kind == "plan_applied")
    assert applied.time_s == 0.0


def test_a_planner_timeout_holds_the_last_goals():
    planner = SlowPlanner(30.0)
    config = Config(planner=PlannerParams("offline", timeout_s=0.3))
    session = Session(config, 3, planner=planner)
    began = time.perf_counter()
    outcome = session.command("up")
    assert time.perf_counter() - began < 5
    assert outcome.outcome == "failed" and "within 0.3 s" in outcome.reason
    planner.release.set()


@pytest.mark.parametrize("goals", [[[np.nan, 0, 1]] * 3, [[0, 0, 1]] * 2])
def test_malformed_plans_are_rejected(goals):
    session = Session(Config(), 3, planner=SlowPlanner(0.0, goals))
    assert session.command("x").outcome == "rejected"


def test_a_crashing_planner_does_not_take_the_loop_down():
    class Broken:
        name = "broken"

        def plan(self, command, state, ctx):
            raise ZeroDivisionError("oops")

    session = Session(Config(), 3, planner=Broken())
    outcome = session.command("x")
    assert outcome.outcome == "failed" and "ZeroDivisionError" in outcome.reason


def test_runs_are_deterministic():
    def fly():
        session = Session(Config(), 10, circle(10, 4.0) + [0, 0, 2])
        session.command(SWAP, max_time_s=20)
        return session.recorder.recording().positions

    np.testing.assert_array_equal(fly(), fly())


def test_realtime_mode_ticks_on_the_wall_clock():
    session = Session(Config(), 3, realtime=True)
    began = time.perf_counter()
    session.hold(0.5)
    elapsed = time.perf_counter() - began
    assert session.recorder.recording().ticks == 10
    assert 0.45 <= elapsed < 2.0


def test_simulated_time_runs_faster_than_the_wall_clock():
    session = Session(Config(), 3)
    began = time.perf_counter()
    session.hold(5.0)
    assert time.perf_counter() - began < 1.0
    assert session.time_s == pytest.approx(5.0)


def test_the_traffic_mode_of_a_dense_swarm_is_logged_and_shown():
    from dataclasses import replace

    from skysim.config import Geofence

    fence = Geofence(x_min=-4.0, x_max=4.0, y_min=-4.0, y_max=4.0, z_min=0.2, z_max=5.0)
    config = Config(geofence=fence, filter="cbf")
    config = replace(config, cbf=replace(config.cbf, route_min_drones=50))
    shown: list[str] = []
    session = Session(config, 81, heartbeat=shown.append)  # one 9 x 9 layer: a lattice
    outcome = session.command(SWAP, max_time_s=120)
    assert outcome.outcome == "converged", outcome.reason
    traffic = [e.message for e in session.recorder.recording().events if e.kind == "traffic"]
    assert traffic[0] == "planning routes"
    assert traffic[-1].startswith("routes planned: ring turn of 180 deg")
    assert f"  traffic: {traffic[-1]}" in shown
    quiet = Session(Config(filter="cbf"), 10)
    quiet.command(CIRCLE)
    assert not [e for e in quiet.recorder.recording().events if e.kind == "traffic"]
