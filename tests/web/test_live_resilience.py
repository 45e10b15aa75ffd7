"""The live loop outlives what goes wrong below it and never waits on slow work: a tick
that raises is logged once and the swarm holds; planner construction (a local model loads
for seconds) and the assignment of 1000 drones happen while the loop ticks on."""

from __future__ import annotations

import time

import numpy as np
import pytest
from web_support import tick_stamps, wait_until

from skysim.config import Config
from skysim.planners.base import PLANNERS
from skysim.planners.offline import OfflinePlanner
from skysim.web import controls
from skysim.web.live import LiveSession


class BrokenFilter:
    """Raises on its first ``failures`` calls, then delegates to the real filter."""

    def __init__(self, real, failures: int) -> None:
        self.real, self.left = real, failures

    def filter(self, state, goals, dt):
        if self.left > 0:
            self.left -= 1
            raise RuntimeError("matrix not positive definite")
        return self.real.filter(state, goals, dt)


def test_a_tick_that_raises_is_logged_once_the_swarm_holds_and_the_loop_goes_on():
    live = LiveSession(Config(), 4, time_scale=5.0)
    try:
        live.start()
        live.session.safety = BrokenFilter(live.session.safety, failures=30)
        wait_until(lambda: live.health.failed_ticks >= 1)
        assert controls.frame(live)["health"]["ok"] is False
        assert "matrix not positive definite" in controls.frame(live)["health"]["last_error"]
        wait_until(lambda: live.health.failed_ticks == 30 and live.health.to_dict()["ok"])
        t = live.session.time_s
        wait_until(lambda: live.session.time_s > t + 1.0)  # still ticking
        assert live._thread is not None and live._thread.is_alive()
        events = live.session.recorder.recording().events
        failed = [e for e in events if e.kind == "tick_failed"]
        assert len(failed) == 1 and failed[0].data["error"].startswith("RuntimeError")
        np.testing.assert_allclose(live.session.goals, live.session.state.positions,
                                   atol=0.05)  # held where it was
    finally:
        live.close()


@pytest.fixture
def slow_planner():
    @PLANNERS.register("slow-to-build")
    def build(config):
        time.sleep(1.0)  # a GGUF model loading
        return OfflinePlanner()

    yield "slow-to-build"
    PLANNERS._factories.pop("slow-to-build")


def test_the_loop_ticks_while_a_new_planner_is_built(slow_planner):
    live = LiveSession(Config(), 4)
    try:
        live.start()
        stamps = tick_stamps(live)
        began = time.perf_counter()
        settings = controls.apply_settings(live, {"planner": slow_planner, "filter": "none"})
        assert time.perf_counter() - began >= 1.0
        assert settings["planner"] == slow_planner and settings["filter"] == "none"
        during = np.array([s for s in stamps if s < began + 1.0])
        assert len(during) >= 10  # ~20 ticks at 20 Hz
        assert np.diff(during).max() < 0.3  # not the 1 s it takes to build (slack: load)
    finally:
        live.close()


@pytest.mark.solo
def test_assigning_a_thousand_drones_never_delays_a_tick():
    """Solo (after the parallel suite): a 1000-drone loop at 20 Hz and the assignment in
    the planning thread want both cores' worth of time slices to hold 3 ticks."""
    live = LiveSession(Config(), 1000)
    try:
        live.start()
        stamps = tick_stamps(live)
        wait_until(lambda: len(stamps) > 5)
        record = live.command("Form a 25x40 grid at 3 m")
        wait_until(lambda: record.status != "planning")
        assert record.status == "flying", record.message
        wait_until(lambda: len(stamps) > 40)
        gaps = np.diff(stamps)
        assert gaps.max() < 3 * live.config.sim.dt, f"a {gaps.max() * 1e3:.0f} ms gap"
    finally:
        live.close()
