"""The 20 Hz loop never goes quiet while a show is planned and validated: a 100-drone show
(the five scenes of examples/shows/five_shapes.toml, three times over) is planned (planner,
assignment, staggers) and validated at 20 Hz steps in the request's worker thread, and the
loop keeps ticking throughout: its largest gap stays far below the planning time (which a
plan made under the loop's lock would show as one gap)."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
from fastapi.testclient import TestClient
from web_support import tick_stamps, wait_until

from skysim.config import Config
from skysim.web.app import create_app
from skysim.web.live import LiveSession

FIVE = (Path(__file__).resolve().parents[2] / "examples" / "shows" / "five_shapes.toml"
        ).read_text()
SHOW = FIVE.replace('name = "five shapes"', 'name = "fifteen shapes"') + \
    FIVE[FIVE.index("[[scene]]"):] * 2
"""Fifteen scenes for 100 drones: about 1 s to plan and validate."""
GAP_LIMIT_TICKS = 5
"""Largest tick gap allowed, in control periods (a shared CI machine adds jitter)."""


def test_the_loop_ticks_on_while_a_100_drone_show_is_planned_and_validated():
    live = LiveSession(Config(), 100)
    with TestClient(create_app(live), base_url="http://127.0.0.1") as client:
        stamps = tick_stamps(live)
        wait_until(lambda: len(stamps) > 5)
        began = time.perf_counter()
        reply = client.post("/api/show?name=fifteen", content=SHOW.encode(),
                            headers={"content-type": "application/toml"})
        took = time.perf_counter() - began
        report = reply.json()
        assert reply.status_code == 200, report
        assert report["valid"] and report["drones"] == 100 and len(report["scenes"]) == 15
        assert report["min_distance_m"] >= live.config.apf.r_min
        during = np.array([s for s in stamps if began <= s <= began + took])
        dt = live.config.sim.dt
        assert took > 2 * GAP_LIMIT_TICKS * dt, f"planning took only {took:.2f} s"
        assert len(during) >= 0.6 * took / dt, f"{len(during)} ticks in {took:.2f} s"
        gaps = np.diff(np.concatenate([[began], during, [began + took]]))
        print(f"planned + validated 100 drones x 15 scenes in {took:.2f} s "
              f"(planning {report['planning_s']:.2f} s, validation "
              f"{report['validation_s']:.2f} s): {len(during)} ticks, largest gap "
              f"{gaps.max() * 1e3:.0f} ms, median {np.median(gaps) * 1e3:.0f} ms")
        assert gaps.max() < GAP_LIMIT_TICKS * dt, f"a {gaps.max() * 1e3:.0f} ms gap while planning"
        assert client.post("/api/show/play").status_code == 200
        wait_until(lambda: live.show.t > 0.5)  # it plays on the running loop
        assert client.get("/api/state").json()["status"] == "show"
