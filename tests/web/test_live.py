"""The live session, stepped by hand: commands, refusals, stop all and live settings."""

import time

import numpy as np
import pytest
from web_support import CIRCLE, step_until

from skysim.config import Config
from skysim.errors import InvalidInput, UnknownName
from skysim.web import controls
from skysim.web.live import LiveSession


def test_the_circle_converges_and_says_so_in_words(live):
    record = live.command(CIRCLE)
    assert record.status == "planning" and live.status == "planning"
    step_until(live, lambda: record.done)
    assert record.status == "converged", record.message
    assert record.message == f"converged in {record.convergence_time_s:.1f} s"
    assert record.planner == "offline" and record.latency_s < 1 and record.notes
    radii = np.hypot(*live.session.state.positions[:, :2].T)
    assert np.allclose(radii, 3.0, atol=0.11) and live.stats["d_min_m"] > 1.5
    assert live.status == "holding"
    live.step()  # events are recorded with the next tick
    kinds = [e.kind for e in live.session.recorder.recording().events]
    assert kinds[:3] == ["command", "plan_applied", "converged"]


def test_a_refused_command_holds_the_last_goals(live):
    record = live.command("Form a circle of radius 30 m at height 2 m")
    goals = live.session.goals.copy()
    step_until(live, lambda: record.done)
    assert record.status == "rejected" and "geofence" in record.reason
    assert "holding position" in record.message
    assert np.array_equal(live.session.goals, goals)
    gibberish = live.command("make me a sandwich")
    step_until(live, lambda: gibberish.done)
    assert gibberish.status == "failed" and gibberish.reason


def test_stop_all_holds_everyone_at_once_and_drops_the_pending_plan(live):
    first = live.command(CIRCLE)
    step_until(live, lambda: first.status == "flying")
    for _ in range(20):
        live.step()
    second = live.command("Form a 2x5 grid at a height of 3 meters.")
    held = live.stop_all()
    assert second.status == "stopped" and first.status == "stopped" and held.status == "held"
    here = live.session.state.positions.copy()
    live.step()
    assert np.abs(live.session.state.positions - here).max() < 1e-9  # no drift at all
    assert live.status == "holding"


def test_a_newer_command_supersedes_the_flying_one(live):
    first = live.command(CIRCLE)
    step_until(live, lambda: first.status == "flying")
    second = live.command("move 1 m up")
    step_until(live, lambda: second.status != "planning")
    assert first.status == "superseded" and second.status == "flying"


def test_settings_switch_filter_and_drone_count_live(live):
    controls.apply_settings(live, {"filter": "none"})
    assert live.session.safety.name == "none" and live.config.filter == "none"
    before = live.session.state.positions.copy()
    controls.apply_settings(live, {"drones": 14})
    assert live.session.n == 14 and np.array_equal(live.session.state.positions[:10], before)
    controls.apply_settings(live, {"drones": 4})
    assert live.session.n == 4
    record = live.command(CIRCLE)
    step_until(live, lambda: record.done)
    assert record.status == "converged" and live.session.n == 4


def test_bad_settings_are_refused_and_leave_the_session_flying(live):
    with pytest.raises(UnknownName, match="valid: "):
        controls.apply_settings(live, {"filter": "magic"})
    for bad in ({"drones": 0}, {"drones": 5000}, {"paused": "yes"}, {"time_scale": 99},
                {"colour": "red"}):
        with pytest.raises(InvalidInput):
            controls.apply_settings(live, bad)
    assert live.config.filter == "apf" and live.session.n == 10
    live.step()


def test_pause_freezes_time_and_reset_returns_to_the_spawn_grid(live):
    record = live.command(CIRCLE)
    step_until(live, lambda: record.status == "flying")
    controls.apply_settings(live, {"paused": True})
    t = live.session.time_s
    live.step()
    assert live.session.time_s == t and live.status == "paused"
    controls.apply_settings(live, {"paused": False})
    controls.reset(live)
    assert record.status == "interrupted" and live.session.time_s == 0 and live.episode == 1
    assert np.allclose(live.session.state.positions[:, 2], 1.0)


def test_the_loop_thread_runs_in_real_time():
    live = LiveSession(Config(), 5, time_scale=10.0)
    live.start()
    try:
        time.sleep(0.5)
        assert 1.5 <= live.session.time_s <= 6.5  # 0.5 s wall at 10x = 5 s simulated
    finally:
        live.close()


def test_frames_carry_goals_and_log_only_when_they_change(live):
    full = controls.frame(live)
    assert {"positions", "goals", "log", "stats"} <= set(full)
    again = controls.frame(live, full["goals_version"], full["log_version"])
    assert "goals" not in again and "log" not in again and len(again["positions"]) == 10


def test_a_long_session_rolls_its_recording_over_instead_of_growing(live, monkeypatch):
    import skysim.web.live as live_module

    monkeypatch.setattr(live_module, "MAX_RECORDED_DRONE_TICKS", 10 * 50)
    first = live.session.recorder
    for _ in range(60):
        live.step()
    assert live.session.recorder is not first and live.episode == 1
    assert live.session.recorder.ticks < 20


def test_a_dense_swarm_shows_its_traffic_mode_among_the_notes():
    from dataclasses import replace

    from skysim.config import Geofence

    fence = Geofence(x_min=-4.0, x_max=4.0, y_min=-4.0, y_max=4.0, z_min=0.2, z_max=5.0)
    config = Config(geofence=fence, filter="cbf")
    live = LiveSession(replace(config, cbf=replace(config.cbf, route_min_drones=50)), 81)
    try:
        record = live.command("All drones swap positions with the drone directly opposite.")
        step_until(live, lambda: record.done, max_steps=3000)
        assert record.status == "converged", record.message
        traffic = [note for note in record.notes if note.startswith("traffic: ")]
        assert traffic == [traffic[-1]] and "ring turn of 180 deg" in traffic[0]
    finally:
        live.close()
