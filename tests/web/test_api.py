"""The ground-station API through FastAPI's test client: commands, settings, bad input,
the WebSocket protocol, downloads and secrets."""

import io
import json
import time
import zipfile

import pytest
from web_support import CIRCLE

pytest.importorskip("fastapi")
pytest.importorskip("httpx")
from fastapi.testclient import TestClient  # noqa: E402

from skysim.config import Config  # noqa: E402
from skysim.web.app import MAX_BODY_BYTES, create_app  # noqa: E402
from skysim.web.live import LiveSession  # noqa: E402

WS_URL = "ws://127.0.0.1/api/stream"
SECRET = "sk-test-secret-do-not-leak-12345"


@pytest.fixture
def client(monkeypatch):
    monkeypatch.setenv("OPENAI_API_KEY", SECRET)
    monkeypatch.setenv("GEMINI_API_KEY", SECRET)
    live = LiveSession(Config(), 10, time_scale=20.0)
    with TestClient(create_app(live), base_url="http://127.0.0.1") as test_client:
        yield test_client


def wait_for(client, command_id, statuses, timeout_s=20.0):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        info = client.get(f"/api/commands/{command_id}").json()
        if info["status"] in statuses:
            return info
        time.sleep(0.05)
    raise AssertionError(f"command {command_id} still {info['status']}")


def test_a_command_is_planned_flown_and_reported(client):
    reply = client.post("/api/command", json={"text": CIRCLE})
    assert reply.status_code == 202 and reply.json()["status"] == "planning"
    info = wait_for(client, reply.json()["id"], ("converged", "stalled", "failed"))
    assert info["status"] == "converged" and info["message"].startswith("converged in ")
    assert info["planner"] == "offline" and info["latency_s"] >= 0
    state = client.get("/api/state").json()
    assert state["n"] == 10 and len(state["positions"]) == 10 and len(state["goals"]) == 10
    assert state["stats"]["d_min_m"] > 1.5 and state["log"][-1]["id"] == info["id"]
    metrics = client.get("/api/metrics").json()
    assert metrics["collisions"] == 0 and metrics["d_min_m"] > 0.8 and metrics["commands"]
    archive = zipfile.ZipFile(io.BytesIO(client.get("/api/recording").content))
    assert sorted(archive.namelist()) == ["events.json", "metrics.json", "trajectory.csv"]


def test_unsafe_and_unknown_commands_are_reported_not_flown(client):
    rejected = client.post("/api/command", json={"text": "Form a circle of radius 40 m"})
    info = wait_for(client, rejected.json()["id"], ("rejected", "failed"))
    assert info["status"] == "rejected" and "geofence" in info["reason"]
    failed = client.post("/api/command", json={"text": "sing a song"}).json()
    assert wait_for(client, failed["id"], ("failed",))["reason"]


def test_settings_change_live_and_bad_values_are_422(client):
    settings = client.get("/api/settings").json()
    assert {"apf", "none"} <= set(settings["filters"]) and "offline" in settings["planners"]
    changed = client.patch("/api/settings", json={"filter": "none", "drones": 12}).json()
    assert changed["filter"] == "none" and changed["drones"] == 12
    assert client.get("/api/state").json()["n"] == 12
    for bad in ({"filter": "magic"}, {"drones": 0}, {"drones": 100000}, {"paused": "maybe"},
                {"colour": "red"}, {"planner": "x" * 500}):
        reply = client.patch("/api/settings", json=bad)
        assert reply.status_code == 422, bad
        assert reply.json()["error"]
    assert client.get("/api/settings").json()["filter"] == "none"


def test_pattern_stop_reset(client):
    drawn = client.post("/api/pattern", json={"points": [[0, 0, 2], [6, 0, 2], [0, 6, 3]]})
    assert drawn.status_code == 202 and drawn.json()["status"] in ("planning", "flying")
    wait_for(client, drawn.json()["id"], {"flying"})  # assigned off the loop
    stopped = client.post("/api/stop").json()
    assert stopped["status"] == "held"
    assert client.get(f"/api/commands/{drawn.json()['id']}").json()["status"] == "stopped"
    assert client.post("/api/reset").json()["episode"] == 1
    assert client.post("/api/pattern", json={"points": [[0, 0, 2]]}).status_code == 422
    assert client.post("/api/pattern", json={"points": [[0, 0]]}).status_code == 422
    outside = client.post("/api/pattern", json={"points": [[0, 0, 2], [0, 30, 2]]}).json()
    assert wait_for(client, outside["id"], {"rejected", "flying"})["status"] == "rejected"


@pytest.mark.parametrize("body", ['{"text": ""}', '{"text": 5}', "not json", "[]",
                                  '{"text": "hi", "extra": 1}',
                                  json.dumps({"text": "x" * 2001})])
def test_malformed_requests_get_an_error_reply(client, body):
    reply = client.post("/api/command", content=body,
                        headers={"Content-Type": "application/json"})
    assert reply.status_code == 422 and reply.json()["error"]


def test_oversized_bodies_and_foreign_hosts_are_refused(client):
    big = client.post("/api/command", content=b"x" * (MAX_BODY_BYTES + 1),
                      headers={"Content-Type": "application/json"})
    assert big.status_code == 413
    assert client.get("/api/state", headers={"Host": "evil.example"}).status_code == 421
    assert client.get("/api/command/404").status_code in (404, 405)
    assert client.get("/api/commands/99999").status_code == 404


def test_the_websocket_streams_state_and_answers_every_message(client):
    with client.websocket_connect(WS_URL) as ws:
        first = ws.receive_json()
        assert first["type"] == "state" and len(first["positions"]) == 10 and "goals" in first
        for bad in ("not json", "[1, 2]", '{"type": "launch_missiles"}', '{"type": 3}',
                    '{"type": "command"}', '{"type": "command", "text": ""}',
                    '{"type": "settings", "filter": "magic"}', "x" * 70000):
            ws.send_text(bad)
            assert next_reply(ws)["type"] == "error", bad
        ws.send_text(json.dumps({"type": "command", "text": CIRCLE}))
        ack = next_reply(ws)
        assert ack["type"] == "ack" and ack["command"]["status"] == "planning"
        ws.send_text('{"type": "ping"}')
        assert next_reply(ws) == {"type": "ack", "for": "ping"}
        assert ws.receive_json()["type"] == "state"  # the stream goes on


def test_no_secret_from_the_environment_reaches_a_reply(client):
    pages = [client.get(path).text for path in
             ("/", "/api/settings", "/api/state", "/api/openapi.json", "/static/js/main.js")]
    with client.websocket_connect(WS_URL) as ws:
        pages.append(json.dumps(ws.receive_json()))
    assert all(SECRET not in page for page in pages)
    assert "paths" in client.get("/api/openapi.json").json()


def test_cross_site_websockets_are_refused(client):
    from starlette.websockets import WebSocketDisconnect

    evil = {"Origin": "http://evil.example"}
    with pytest.raises(WebSocketDisconnect), \
            client.websocket_connect(WS_URL, headers=evil) as ws:
        ws.receive_json()


def next_reply(ws):
    """The next non-state message from the socket."""
    for _ in range(200):
        message = ws.receive_json()
        if message["type"] != "state":
            return message
    raise AssertionError("no reply")
