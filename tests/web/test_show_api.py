"""Shows in the ground station through its API: load (planned and validated, nothing
flown), play (the swarm tracks the planned reference), pause (the clock and the swarm
stop), seek (only the preview moves), resume from the scrubbed time (rejoining first), the
end (the last scene reached); bad files refused in one line; a newer command or a reset
stops the show; moving formations and shows stream their paths ahead."""

from __future__ import annotations

import numpy as np
import pytest
from fastapi.testclient import TestClient
from web_support import step_until

from skysim.config import ApfParams, Config
from skysim.web.app import create_app
from skysim.web.live import LiveSession

SMALL = b"""name = "small"
[[scene]]
command = "form a circle of radius 3 m at 2 m"
hold_s = 1
[[scene]]
command = "spin it at 8 deg/s for 6 s"
[[scene]]
command = "form a line 8 m long along the y axis at height 3 m"
hold_s = 1
"""
TOML = {"content-type": "application/toml"}


@pytest.fixture
def station():
    """(client, live): the app around a 10-drone live session stepped by the test."""
    live = LiveSession(Config(), 10)
    with TestClient(create_app(live, start_loop=False), base_url="http://127.0.0.1") as client:
        yield client, live


def _load(client: TestClient) -> dict:
    reply = client.post("/api/show?name=small", content=SMALL, headers=TOML)
    assert reply.status_code == 200, reply.text
    return reply.json()


def _show(live: LiveSession) -> dict:
    return live.show.to_frame()


def test_a_loaded_show_is_validated_and_nothing_flies_until_play(station):
    client, live = station
    before = live.session.state.positions.copy()
    report = _load(client)
    assert report["valid"] is True and report["problems"] == []
    assert report["min_distance_m"] >= live.config.apf.r_min
    assert report["max_speed_mps"] <= live.config.apf.v_max
    assert [s["command"] for s in report["scenes"]][1] == "spin it at 8 deg/s for 6 s"
    assert report["scenes"][-1]["end_s"] == pytest.approx(report["duration_s"])
    assert report["show"]["status"] == "loaded" and report["show"]["t"] == 0.0
    for _ in range(40):
        live.step()
    np.testing.assert_allclose(live.session.state.positions, before, atol=1e-6)
    assert client.get("/api/show").json()["name"] == "small"


def test_play_tracks_the_plan_pause_holds_seek_moves_only_the_preview(station):
    client, live = station
    _load(client)
    assert client.post("/api/show/play").status_code == 200
    for _ in range(100):
        live.step()
    frame = client.get("/api/state").json()
    assert frame["status"] == "show" and frame["show"]["status"] == "playing"
    t = frame["show"]["t"]
    assert t == pytest.approx(100 * live.config.sim.dt, abs=0.06)
    reference = np.array(client.get(f"/api/show/preview?t={t}").json()["positions"])
    np.testing.assert_allclose(live.session.state.positions, reference, atol=0.05)
    assert np.array(frame["ahead"]).shape == (10, 6, 3)  # the paths drawn ahead

    paused = client.post("/api/show/pause").json()["show"]
    held = live.session.state.positions.copy()
    for _ in range(60):
        live.step()
    assert _show(live)["status"] == "paused" and _show(live)["t"] == paused["t"]
    np.testing.assert_allclose(live.session.state.positions, held, atol=0.02)

    sought = client.post("/api/show/seek", json={"t": 25.0}).json()["show"]
    assert sought["t"] == 25.0 and sought["scene"] == 3
    for _ in range(40):
        live.step()
    np.testing.assert_allclose(live.session.state.positions, held, atol=0.02)  # not flown
    ghost = np.array(client.get("/api/show/preview?t=25").json()["positions"])
    assert np.linalg.norm(ghost - held, axis=1).max() > 1.0  # the preview is elsewhere


def test_play_after_a_scrub_rejoins_then_completes_at_the_last_scene(station):
    client, live = station
    report = _load(client)
    client.post("/api/show/seek", json={"t": 20.0})
    client.post("/api/show/play")
    live.step()
    assert _show(live)["status"] == "rejoining" and _show(live)["t"] == 20.0  # clock waits
    step_until(live, lambda: _show(live)["status"] == "playing", max_steps=1200)
    rejoined = _show(live)["t"]
    assert rejoined == pytest.approx(20.0, abs=0.1)
    d_min = []
    steps = step_until(live, lambda: (d_min.append(live.stats["d_min_m"]) or
                                      _show(live)["status"] == "done"), max_steps=1000)
    assert steps * live.config.sim.dt == pytest.approx(report["duration_s"] - 20.0, abs=0.2)
    for _ in range(20):
        live.step()
    last = np.array(client.get(f"/api/show/preview?t={report['duration_s']}").json()
                    ["positions"])
    np.testing.assert_allclose(live.session.state.positions, last, atol=0.05)
    assert np.allclose(last[:, 2], 3.0) and np.ptp(last[:, 1]) == pytest.approx(8.0)
    assert min(d_min[1:]) >= live.config.apf.r_min - 0.05
    kinds = [e.kind for e in live.session.recorder.recording().events]
    assert {"show_loaded", "show_play", "show_scene", "show_done"} <= set(kinds)


@pytest.mark.parametrize(("body", "headers", "needle"), [
    (b"[[scene]\n", TOML, "not valid TOML"),
    (b"[[scene]]\ncommand = 3\n", TOML, 'scene 1 needs a command = "..." string'),
    (b"[[scene]]\ncommand = \"do a barrel roll\"\n", TOML, "could not understand"),
    (b"[[scene]]\ncommand = \"form a circle\"\nwobble = 1\n", TOML, "unknown key(s) wobble"),
    (b'{"command": "form a circle, then spin it at 90 deg/s for 5 s"}',
     {"content-type": "application/json"}, "deg/s fits"),
    (b'{"example": "scalable"}', {"content-type": "application/json"}, "changes geofence"),
    (b'{"show": 1}', {"content-type": "application/json"}, "send a show TOML file"),
])
def test_a_bad_show_is_refused_in_one_line_and_nothing_changes(station, body, headers, needle):
    client, live = station
    _load(client)
    goals, positions = live.session.goals.copy(), live.session.state.positions.copy()
    reply = client.post("/api/show", content=body, headers=headers)
    assert reply.status_code == 400
    error = reply.json()["error"]
    assert needle in error and "\n" not in error
    assert live.show.report["name"] == "small" and _show(live)["status"] == "loaded"
    live.step()
    assert np.array_equal(live.session.goals, goals)
    np.testing.assert_allclose(live.session.state.positions, positions, atol=1e-6)


def test_an_invalid_show_loads_with_its_problems_and_play_is_refused(station):
    client, live = station
    report = client.post("/api/show", json={"command": "form a circle of radius 0.5 m at 2 m"}
                         ).json()
    assert report["valid"] is False and "< r_min" in report["problems"][0]
    reply = client.post("/api/show/play")
    assert reply.status_code == 400 and reply.json()["error"].startswith("not flown")
    assert live.status == "holding"


def test_no_show_loaded_is_a_404_and_a_bad_seek_a_one_line_error(station):
    client, _ = station
    assert client.post("/api/show/play").status_code == 404
    assert "no show is loaded" in client.get("/api/show/preview").json()["error"]
    _load(client)
    assert client.post("/api/show/seek", json={"t": "soon"}).status_code == 422
    assert client.post("/api/show/seek", json={"t": 1e9}).json()["show"]["t"] == \
        pytest.approx(client.get("/api/show").json()["duration_s"], abs=1e-3)


def test_a_newer_command_or_a_reset_stops_the_show(station):
    client, live = station
    _load(client)
    client.post("/api/show/play")
    for _ in range(60):
        live.step()
    record = live.command("move 1 m up")
    assert _show(live)["status"] == "stopped" and "newer command" in _show(live)["message"]
    step_until(live, lambda: record.done)
    assert record.status == "converged" and live.status == "holding"
    client.post("/api/show/play")
    for _ in range(5):
        live.step()
    assert live.status == "show"
    client.post("/api/reset")
    assert _show(live)["status"] == "stopped" and live.status != "show"
    t = _show(live)["t"]
    for _ in range(20):
        live.step()
    assert _show(live)["t"] == t


def test_a_moving_formation_streams_each_drones_path_ahead():
    live = LiveSession(Config(apf=ApfParams(v_max=1.0)), 8)
    try:
        record = live.command("form a circle of radius 2 m at 2 m")
        step_until(live, lambda: record.done)
        assert "ahead" not in TestClient(create_app(live, start_loop=False),
                                         base_url="http://127.0.0.1").get("/api/state").json()
        live.command("spin the circle at 15 deg/s for 10 s")
        step_until(live, lambda: live._motion is not None)
        for _ in range(10):
            live.step()
        from skysim.web.controls import frame

        ahead = np.array(frame(live)["ahead"])  # (8, 6, 3): 0.5 s apart over 3 s
        assert ahead.shape == (8, 6, 3)
        arm0 = live.session.state.positions[0, :2]
        turn = np.degrees(np.arctan2(ahead[0, -1, 1], ahead[0, -1, 0]) -
                          np.arctan2(arm0[1], arm0[0])) % 360
        assert turn == pytest.approx(45.0, abs=3.0)  # 3 s ahead at 15 deg/s
    finally:
        live.close()
