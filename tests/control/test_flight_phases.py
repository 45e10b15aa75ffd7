"""Flight phases end to end on the kinematic backend: start on the ground, take off, land.

The plans are made by hand, as the offline planner will make them ("take off [to h]":
ordered goals straight up, spec action "takeoff"; "land": each drone's (x, y) at z = 0,
spec action "land"), so these tests do not depend on its English.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from skysim.config import Config
from skysim.control.session import Session
from skysim.safety.orca import import_rvo23d
from skysim.telemetry.metrics import compute_metrics
from skysim.types import Plan

FILTERS = ["cbf", "apf", "none"]


def orca_installed() -> bool:
    try:
        import_rvo23d()
    except Exception:
        return False
    return True


class PhasePlanner:
    """The planner's contract for "take off" (to 1 m) and "land", nothing else."""

    name = "phases"

    def __init__(self, height_m: float = 1.0, action: str | None = None) -> None:
        self.height_m = height_m
        self.action = action  # overrides the spec's action (to test the guard)

    def plan(self, command, state, ctx):
        goals = state.positions.copy()
        landing = command == "land"
        goals[:, 2] = 0.0 if landing else self.height_m
        action = self.action or ("land" if landing else "takeoff")
        return Plan(command, self.name, goals, ordered=True,
                    spec={"kind": "relative", "action": action})


def session(filter_name: str, start: str = "ground", n: int = 9, **plan) -> Session:
    config = Config(filter=filter_name)
    config = replace(config, sim=replace(config.sim, start=start))
    return Session(config, n, planner=PhasePlanner(**plan))


def assert_never_below_ground(s: Session) -> None:
    assert s.recorder.recording().positions[..., 2].min() >= 0.0


@pytest.mark.parametrize("filter_name", FILTERS)
def test_from_a_ground_start_take_off_reaches_1_m(filter_name):
    s = session(filter_name)
    start = s.state.positions.copy()
    assert (start[:, 2] == 0.0).all()
    outcome = s.command("take off")
    assert outcome.outcome == "converged", outcome.reason
    np.testing.assert_allclose(s.state.positions[:, :2], start[:, :2], atol=0.02)
    np.testing.assert_allclose(s.state.positions[:, 2], 1.0, atol=0.1)
    assert_never_below_ground(s)


@pytest.mark.parametrize("filter_name", [*FILTERS, *(["orca"] if orca_installed() else [])])
def test_a_landing_from_1_m_ends_on_the_ground_converged(filter_name):
    s = session(filter_name, start="hover")
    outcome = s.command("land")
    assert outcome.outcome == "converged", outcome.reason
    assert s.state.positions[:, 2].max() <= 0.1
    assert_never_below_ground(s)
    metrics = compute_metrics(s.recorder.recording(), s.config.sim, s.config.apf)
    assert metrics["converged"] and metrics["collisions"] == 0


@pytest.mark.parametrize("filter_name", FILTERS)
def test_take_off_then_land_then_take_off_again(filter_name):
    s = session(filter_name)
    outcomes = [s.command(text).outcome for text in ("take off", "land", "take off")]
    assert outcomes == ["converged"] * 3
    np.testing.assert_allclose(s.state.positions[:, 2], 1.0, atol=0.1)
    assert_never_below_ground(s)


def test_ground_goals_are_rejected_unless_the_plan_lands():
    s = session("cbf", start="hover", action="takeoff")  # "land" goals, takeoff action
    start = s.state.positions.copy()
    outcome = s.command("land")
    assert outcome.outcome == "rejected" and "outside the geofence" in outcome.reason
    np.testing.assert_allclose(s.state.positions, start)


def test_landed_drones_at_rest_need_no_filter_intervention():
    s = session("cbf")  # drones below the fence floor, goals where they are
    s.hold(1.0)
    recording = s.recorder.recording()
    assert np.abs(recording.commands).max() == 0.0
    assert (recording.positions[..., 2] == 0.0).all()
