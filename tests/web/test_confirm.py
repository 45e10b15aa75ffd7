"""The confirmation gate: `--planner auto` with a local fallback, in the live session and
through the API. A fallback plan is parked (the swarm holds, the loop ticks) until a person
confirms it, cancels it, or 60 s pass."""

import time

import numpy as np
import pytest
from web_support import CIRCLE, FAKE_READ_BACK, REFUSED, FakeLocal, gated_planner, step_until

from skysim.config import Config
from skysim.errors import InvalidInput
from skysim.planners.auto import AutoPlanner
from skysim.planners.offline import OfflinePlanner
from skysim.web.live import LiveSession


def _parked(live):
    record = live.command(REFUSED)
    step_until(live, lambda: record.status != "planning")
    return record


def test_a_fallback_plan_waits_for_a_yes_while_the_loop_ticks_then_flies(gated):
    start = gated.session.state.positions.copy()
    record = _parked(gated)
    info = record.to_dict()
    assert info["status"] == "awaiting_confirmation" and gated.status == "confirming"
    assert info["planner"] == "local (fallback)" and info["read_back"] == FAKE_READ_BACK
    assert info["notes"][0].startswith("the offline parser refused")
    t = gated.session.time_s
    for _ in range(40):
        gated.step()
    assert gated.session.time_s > t + 1.9  # the loop keeps ticking
    assert np.array_equal(gated.session.goals, start)  # ... on the last goals
    gated.confirm(record.id, True)
    assert record.status == "planning"  # guard and assignment run off the loop
    step_until(gated, lambda: record.status != "planning")
    assert record.status == "flying"
    step_until(gated, lambda: record.done)
    assert record.status == "converged"
    assert np.allclose(gated.session.state.positions, start + [0, 0, 1], atol=0.11)


def test_cancel_flies_nothing(gated):
    start = gated.session.state.positions.copy()
    record = _parked(gated)
    gated.confirm(record.id, False)
    assert record.status == "cancelled" and "not confirmed" in record.message
    for _ in range(40):
        gated.step()
    assert np.array_equal(gated.session.goals, start)
    assert np.abs(gated.session.state.positions - start).max() < 1e-9
    with pytest.raises(InvalidInput, match="not awaiting confirmation"):
        gated.confirm(record.id, True)  # too late: it is gone


def test_an_unanswered_plan_is_cancelled_after_the_timeout(gated):
    gated.confirm_timeout_s = 0.05
    record = _parked(gated)
    time.sleep(0.08)
    gated.step()
    assert record.status == "cancelled" and "not confirmed within 0.05 s" in record.message
    assert gated.status == "holding"


def test_a_newer_command_replaces_the_parked_plan_and_the_parser_needs_no_yes(gated):
    parked = _parked(gated)
    record = gated.command(CIRCLE)
    assert parked.status == "superseded"
    step_until(gated, lambda: record.status != "planning")
    assert record.status == "flying" and record.planner == "offline"
    assert record.read_back.startswith("read back: a circle of radius 3 m")


def test_without_a_confirm_hook_the_fallback_plan_flies_at_once():
    live = LiveSession(Config(), 4, planner=AutoPlanner(OfflinePlanner(), FakeLocal()))
    try:
        record = live.command(REFUSED)
        step_until(live, lambda: record.status != "planning")
        assert record.status == "flying" and record.planner == "local (fallback)"
    finally:
        live.close()


def test_the_api_confirms_and_refuses_bad_answers():
    pytest.importorskip("fastapi")
    pytest.importorskip("httpx")
    from fastapi.testclient import TestClient

    from skysim.web.app import create_app

    live = LiveSession(Config(), 10, time_scale=20.0, planner=gated_planner())
    with TestClient(create_app(live), base_url="http://127.0.0.1") as client:
        sent = client.post("/api/command", json={"text": REFUSED}).json()
        info = _wait(client, sent["id"], "awaiting_confirmation")
        assert info["read_back"] == FAKE_READ_BACK and info["planner"] == "local (fallback)"
        assert client.get("/api/state").json()["status"] == "confirming"
        for bad in ({"id": sent["id"]}, {"id": sent["id"], "fly": "yes"}, {"fly": True},
                    {"id": sent["id"], "fly": 1},
                    {"id": sent["id"], "fly": True, "extra": 1}):
            assert client.post("/api/confirm", json=bad).status_code == 422, bad
        assert client.post("/api/confirm", json={"id": 999, "fly": True}).status_code == 404
        flown = client.post("/api/confirm", json={"id": sent["id"], "fly": True})
        assert flown.status_code == 200 and flown.json()["status"] == "planning"
        _wait(client, sent["id"], "flying")
        again = client.post("/api/confirm", json={"id": sent["id"], "fly": False})
        assert again.status_code == 409 and "not awaiting" in again.json()["error"]
        steps = client.post("/api/command", json={"text": "move 1 m up, then move 1 m down"})
        info = _wait(client, steps.json()["id"], "flying")
        assert [s["command"] for s in info["steps"]] == ["move 1 m up", "move 1 m down"]
        assert info["step"] in (0, 1)


def _wait(client, command_id, status, timeout_s=20.0):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        info = client.get(f"/api/commands/{command_id}").json()
        if info["status"] == status:
            return info
        time.sleep(0.02)
    raise AssertionError(f"command {command_id} is {info['status']}, not {status}")
