"""A show in the ground station, in Debian's chromium (headless, via Playwright): a user
uploads a small show file, sees it validated on a timeline of its scenes, presses Play (the
timeline advances, each drone's path ahead is drawn), pauses (the clock stops), scrubs (the
planned formation there is drawn as ghosts; nothing flies), plays on from the scrubbed time
and the show completes with the swarm in its last scene.

Skipped when chromium or Playwright is missing, unless SKYSIM_REQUIRE_BROWSER=1 (CI).
"""

from __future__ import annotations

import numpy as np
import pytest
from browser_support import artifacts, get_json, need_browser, open_page, serve

SHOW = """name = "small"
[[scene]]
command = "form a circle of radius 3 m at 2 m"
hold_s = 1
[[scene]]
command = "spin it at 8 deg/s for 6 s"
[[scene]]
command = "form a line 8 m long along the y axis at height 3 m"
hold_s = 1
"""
SCRUB_S = 25.0


@pytest.fixture
def page(tmp_path):
    need_browser()
    for url in serve(drones=10, time_scale=4.0):
        yield from open_page(tmp_path, url)


def _show(page) -> dict:
    return page.evaluate("window.skysim.show")


def test_a_user_plays_pauses_scrubs_and_finishes_a_show(page, tmp_path):
    page.wait_for_function("document.getElementById('hud-n').textContent === '10'")
    path = tmp_path / "small.toml"
    path.write_text(SHOW)
    page.set_input_files("#show-file", str(path))
    page.wait_for_selector("#show-summary[data-valid='true']")
    assert page.inner_text("#show-summary").startswith("small: valid · closest pair ")
    assert page.locator("#show-scenes .scene").count() == 3
    before = get_json(page.url + "api/state")["positions"]

    page.click("#show-play")
    page.wait_for_function("window.skysim.show && window.skysim.show.t > 2")
    assert _show(page)["status"] == "playing"
    assert page.evaluate("window.skysim.ahead") == 10  # paths ahead drawn
    assert float(page.inner_text("#show-time").split(" / ")[0]) > 1.0  # the timeline moves
    page.screenshot(path=str(artifacts(tmp_path) / "ground-station-show.png"))

    page.click("#show-pause")
    page.wait_for_function("window.skysim.show.status === 'paused'")
    paused_t = _show(page)["t"]
    page.wait_for_timeout(800)  # ~3 s simulated at 4x
    assert _show(page)["t"] == paused_t and page.is_visible("#show-play")

    _scrub(page, tmp_path)
    page.click("#show-play")
    page.wait_for_function("window.skysim.show.status === 'done'", timeout=90_000)
    assert page.inner_text("#show-state").startswith("done: 3 scenes")
    duration = get_json(page.url + "api/show")["duration_s"]
    last = np.array(get_json(page.url + f"api/show/preview?t={duration}")["positions"])
    page.wait_for_timeout(500)
    final = np.array(get_json(page.url + "api/state")["positions"])
    assert np.linalg.norm(final - last, axis=1).max() < 0.1  # the last scene reached
    assert np.linalg.norm(final - np.array(before), axis=1).max() > 1.0


def _scrub(page, tmp_path) -> None:
    """Drag the scrubber to `SCRUB_S`: the clock moves there, ghosts show the formation
    there, and no drone moves."""
    held = np.array(get_json(page.url + "api/state")["positions"])
    page.eval_on_selector("#show-scrub", """(e, t) => { e.value = String(t);
        e.dispatchEvent(new Event('input')); e.dispatchEvent(new Event('change')); }""",
                          SCRUB_S)
    page.wait_for_function(f"window.skysim.show.t === {SCRUB_S} && "
                           f"window.skysim.previewT === {SCRUB_S} && window.skysim.ghosts === 10")
    ghosts = np.array(get_json(page.url + f"api/show/preview?t={SCRUB_S}")["positions"])
    now = np.array(get_json(page.url + "api/state")["positions"])
    np.testing.assert_allclose(now, held, atol=0.05)  # scrubbing flies nothing
    assert np.linalg.norm(ghosts - held, axis=1).max() > 1.0
    page.screenshot(path=str(artifacts(tmp_path) / "ground-station-show-scrub.png"))
