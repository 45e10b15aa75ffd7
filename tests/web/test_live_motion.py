"""The ground station flies moving formations: a spin plays tick by tick from the formation
held (its motion shows in the swarm), pauses with the loop, and a newer command ends it."""

import numpy as np
from web_support import step_until

from skysim.config import ApfParams, Config
from skysim.web.live import LiveSession

CIRCLE = "form a circle of radius 2 m at 2 m"


def _circle_live() -> LiveSession:
    live = LiveSession(Config(apf=ApfParams(v_max=1.0)), 8)
    record = live.command(CIRCLE)
    step_until(live, lambda: record.done)
    assert record.status == "converged"
    return live


def _angle(live: LiveSession) -> float:
    arm = live.session.state.positions[0, :2] - live.session.state.positions[:, :2].mean(0)
    return float(np.degrees(np.arctan2(arm[1], arm[0])))


def test_a_spin_plays_at_its_rate_then_converges_where_it_ends():
    live = _circle_live()
    try:
        before, start = _angle(live), live.session.time_s
        record = live.command("spin the circle at 15 deg/s for 6 s")
        step_until(live, lambda: live.session.time_s - start >= 3.0)
        assert record.status == "flying"
        mid = (_angle(live) - before) % 360
        step_until(live, lambda: record.done)
        assert record.status == "converged", record.message
        turned = (_angle(live) - before) % 360
        assert abs(turned - 90.0) < 1.0  # 15 deg/s x 6 s
        assert 20 < mid < 70  # it turned on the way, not in one jump at the end
        radii = np.linalg.norm(live.session.state.positions[:, :2] -
                               live.session.state.positions[:, :2].mean(0), axis=1)
        assert np.allclose(radii, 2.0, atol=0.1)
    finally:
        live.close()


def test_a_paused_motion_waits_and_a_newer_command_ends_it():
    live = _circle_live()
    try:
        live.command("spin the circle at 15 deg/s for 20 s")
        for _ in range(40):
            live.step()
        live.paused = True
        frozen = live.session.goals.copy()
        for _ in range(20):
            live.step()
        assert np.array_equal(live.session.goals, frozen)
        live.paused = False
        record = live.command("hold position")
        step_until(live, lambda: record.done)
        assert record.status == "converged"
        held = live.session.goals.copy()
        for _ in range(20):
            live.step()
        assert np.array_equal(live.session.goals, held)  # the spin plays no more
    finally:
        live.close()
