"""End to end in Debian's chromium (headless, via Playwright; no browser download):
``skysim serve`` in a subprocess on 127.0.0.1, the page driven like a user would.

Skipped when chromium or Playwright is missing, unless SKYSIM_REQUIRE_BROWSER=1 (CI).
Artifacts (screenshots, fps.json) go to $SKYSIM_ARTIFACTS or the test's tmp dir; with
SKYSIM_UPDATE_DOCS=1 the screenshot is also copied to docs/images/ground-station.png.
"""

from __future__ import annotations

import json
import os
import shutil
import threading
import urllib.request

import pytest
from browser_support import (
    ROOT,
    artifacts,
    free_port,
    get_json,
    need_browser,
    open_page,
    serve,
    wait_until_up,
)
from web_support import CIRCLE, FAKE_READ_BACK, REFUSED, gated_planner


@pytest.fixture
def server():
    """`skysim serve` on a free port; yields its URL; always stopped."""
    need_browser()
    yield from serve()


@pytest.fixture
def gated_server():
    """The app in this process around a live session whose planner is `--planner auto`
    with a fake local fallback that needs confirming; yields its URL."""
    need_browser()
    import uvicorn

    from skysim.config import Config
    from skysim.web.app import create_app
    from skysim.web.live import LiveSession

    live = LiveSession(Config(), 10, time_scale=4.0, planner=gated_planner())
    port = free_port()
    server = uvicorn.Server(uvicorn.Config(create_app(live), host="127.0.0.1", port=port,
                                           log_level="warning"))
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    url = f"http://127.0.0.1:{port}/"
    try:
        wait_until_up(url, None)
        yield url
    finally:
        server.should_exit = True
        thread.join(timeout=10)


@pytest.fixture
def page(tmp_path, server):
    yield from open_page(tmp_path, server)


@pytest.fixture
def gated_page(tmp_path, gated_server):
    yield from open_page(tmp_path, gated_server)


def test_a_user_flies_a_circle_switches_the_filter_and_draws_a_pattern(page, tmp_path):
    page.wait_for_function("document.getElementById('hud-n').textContent === '10'")
    page.fill("#command-input", CIRCLE)
    page.press("#command-input", "Enter")
    done = page.wait_for_selector("#history li[data-status='converged']", timeout=60_000)
    assert done.query_selector(".outcome").inner_text().startswith("converged in ")
    assert "offline" in done.inner_text()
    assert page.inner_text("#hud-n") == "10"
    assert 1.5 < float(page.inner_text("#hud-dmin")) < 2.2  # 10 drones on r = 3 m: 1.85 m

    page.select_option("#filter", "none")
    page.wait_for_function("document.getElementById('hud-filter').textContent === 'none'")
    assert get_json(page.url + "api/settings")["filter"] == "none"

    box = page.query_selector("#draw").bounding_box()
    for fx, fy in ((0.5, 0.3), (0.3, 0.7), (0.7, 0.7)):  # a triangle on the top view
        page.mouse.click(box["x"] + fx * box["width"], box["y"] + fy * box["height"])
    assert page.inner_text("#draw-count") == "3 points"
    page.click("#draw-send")
    drawn = page.wait_for_selector("#history li[data-status='converged'] >> "
                                   "text=pattern of 3 drawn points", timeout=60_000)
    assert drawn is not None
    assert page.evaluate("window.skysim.fps") > 0  # the view animates (rate: the N=300 test)
    page.check("#show-radius")
    page.wait_for_timeout(300)
    shot = artifacts(tmp_path) / "ground-station.png"
    page.screenshot(path=str(shot))
    print(f"screenshot: {shot}")
    if os.environ.get("SKYSIM_UPDATE_DOCS") == "1":
        shutil.copy(shot, ROOT / "docs" / "images" / "ground-station.png")


def test_the_view_stays_smooth_with_300_drones(page, tmp_path):
    request = urllib.request.Request(page.url + "api/settings", method="PATCH",
                                     data=b'{"drones": 300, "filter": "apf"}',
                                     headers={"Content-Type": "application/json"})
    urllib.request.urlopen(request, timeout=10).close()
    page.wait_for_function("document.getElementById('hud-n').textContent === '300'")
    page.fill("#command-input", "Form a 15x20 grid at a height of 3 meters.")
    page.press("#command-input", "Enter")
    page.wait_for_selector("#history li[data-status='flying']")
    # The best of three 2 s windows (up to six on a busy machine): the view's capability,
    # not a moment when the other tests of the suite hold both cores.
    rates = [_frame_rate(page, 2000) for _ in range(3)]
    while max(rates) < 20 and len(rates) < 6:
        rates.append(_frame_rate(page, 2000))
    fps = max(rates)
    resolution = page.evaluate("window.skysim.resolution")
    (artifacts(tmp_path) / "fps.json").write_text(
        json.dumps({"drones": 300, "fps_windows": rates, "fps": fps, "resolution": resolution}))
    print(f"frame rate at N = 300: {fps:.1f} fps (2 s windows: {[round(r, 1) for r in rates]}, "
          f"render scale {resolution})")
    page.screenshot(path=str(artifacts(tmp_path) / "ground-station-300.png"))
    assert fps >= 20


def test_steps_show_in_order_and_a_local_plan_flies_only_after_a_click(gated_page, tmp_path):
    page = gated_page
    page.wait_for_function("document.getElementById('hud-n').textContent === '10'")
    page.fill("#command-input", "take off to 2 m, then move 1 m up")
    page.press("#command-input", "Enter")
    page.wait_for_selector("#current-step >> text=step 2/2: move 1 m up", timeout=60_000)
    assert "offline" in page.inner_text("#current-planner")
    done = page.wait_for_selector("#history li[data-status='converged']", timeout=60_000)
    assert done.query_selector(".steps li.current").inner_text().startswith("move 1 m up")

    page.fill("#command-input", REFUSED)
    page.press("#command-input", "Enter")
    page.wait_for_selector("#confirm-fly", state="visible")
    assert page.inner_text("#current-planner") == "local (fallback)"
    assert page.inner_text("#current-readback") == FAKE_READ_BACK
    assert "awaiting confirmation" in page.inner_text("#status")
    page.screenshot(path=str(artifacts(tmp_path) / "ground-station-confirm.png"))
    before = get_json(page.url + "api/state")["goals"]
    page.click("#confirm-fly")
    page.wait_for_selector("#history li[data-status='converged'] >> text=" + REFUSED,
                           timeout=60_000)
    after = get_json(page.url + "api/state")["goals"]
    assert abs(after[0][2] - before[0][2] - 1.0) < 0.15  # the fake plan flew: 1 m up
    assert page.is_hidden("#confirm-box")

    page.fill("#command-input", REFUSED)
    page.press("#command-input", "Enter")
    page.click("#confirm-cancel")
    page.wait_for_selector("#history li[data-status='cancelled']")
    assert get_json(page.url + "api/state")["goals"] == after  # cancelled: nothing moves


def _frame_rate(page, window_ms: int) -> float:
    """requestAnimationFrame callbacks per second over ``window_ms``."""
    start = page.evaluate("[window.skysim.frames, performance.now()]")
    page.wait_for_timeout(window_ms)
    end = page.evaluate("[window.skysim.frames, performance.now()]")
    return (end[0] - start[0]) / ((end[1] - start[1]) / 1000)
