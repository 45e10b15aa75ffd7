"""Helpers for the ground-station tests: step a live session until something happens."""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np
import pytest

from skysim.config import Config
from skysim.planners.auto import AutoPlanner
from skysim.planners.offline import OfflinePlanner
from skysim.types import Plan
from skysim.web.live import LiveSession

CIRCLE = "Form a circle of radius 3m at height 2m centered at zero."
REFUSED = "make a wobbly circle"
"""A command the offline parser refuses (so `--planner auto` asks its fallback)."""
FAKE_READ_BACK = "read back: everyone 1 m up (a fake local model)"


class FakeLocal:
    """A stand-in for the local model: every drone 1 m up, read back in its notes."""

    name = "local"

    def plan(self, command, state, ctx):
        return Plan(command, self.name, state.positions + np.array([0.0, 0.0, 1.0]),
                    ordered=True, notes=(FAKE_READ_BACK,))


def gated_planner() -> AutoPlanner:
    """`--planner auto --fallback local` as the CLI builds it: a local plan needs a yes
    (here a hook that would refuse; the ground station replaces it with its gate)."""
    return AutoPlanner(OfflinePlanner(), FakeLocal(), confirm=lambda plan: False)


def step_until(live: LiveSession, done: Callable[[], bool], max_steps: int = 4000) -> int:
    """Step ``live`` (no loop thread) until ``done()``; returns the steps taken."""
    for count in range(max_steps):
        if done():
            return count
        if live.status == "planning":
            time.sleep(0.002)  # the planner thread needs a moment
        live.step()
    raise AssertionError(f"not done after {max_steps} steps (status {live.status})")


@pytest.fixture
def live() -> LiveSession:
    session = LiveSession(Config(), 10)
    yield session
    session.close()


@pytest.fixture
def gated() -> LiveSession:
    """A live session whose planner is `gated_planner()`."""
    session = LiveSession(Config(), 10, planner=gated_planner())
    yield session
    session.close()
