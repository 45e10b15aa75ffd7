"""Push-to-talk end to end in Debian's chromium with a fake microphone that plays a WAV of
espeak-ng saying the paper's N = 10 circle: hold the button, release, the transcript (real
pocketsphinx) appears in the command box with its confidence, nothing flies until Send,
then the swarm converges; with "fly on release" it flies at once; a denied or missing
microphone says so. Chromium's fake capture plays the file from its start each time the
microphone opens (checked: the recording lines up with the file within 10 ms) and loops
it, so the button is held for the file's length and the file ends in silence.
"""

from __future__ import annotations

import io
import re
import wave

import pytest
from browser_support import artifacts, get_json, need_browser, open_page, serve
from web_support import SPOKEN_CIRCLE, speech

PAD_S = (0.6, 1.5)
"""Silence before and after the command in the fake microphone's file, s."""


@pytest.fixture
def fake_mic(tmp_path):
    """(path, seconds) of the WAV the fake microphone plays."""
    data = speech(SPOKEN_CIRCLE, pad_s=PAD_S)
    path = tmp_path / "fake-mic.wav"
    path.write_bytes(data)
    with wave.open(io.BytesIO(data)) as w:
        return path, w.getnframes() / w.getframerate()


@pytest.fixture
def voice_page(tmp_path, fake_mic):
    need_browser()
    for url in serve():
        yield from open_page(tmp_path, url, [
            "--use-fake-ui-for-media-stream", "--use-fake-device-for-media-stream",
            f"--use-file-for-fake-audio-capture={fake_mic[0]}"])


def talk(page, hold_s: float):
    """Hold the microphone button for ``hold_s`` once it records; returns the WAV sent."""
    page.hover("#mic")
    with page.expect_request("**/api/voice") as sent:
        page.mouse.down()
        page.wait_for_function("window.skysim.voice.state === 'recording'")
        page.wait_for_timeout(hold_s * 1000)
        page.mouse.up()
    page.wait_for_function("window.skysim.voice.state === 'idle'", timeout=60_000)
    return sent.value.post_data_buffer


def test_a_spoken_command_shows_in_the_box_and_flies_on_send(voice_page, fake_mic, tmp_path):
    page, hold_s = voice_page, fake_mic[1] - PAD_S[1] + 0.5
    page.wait_for_function("document.getElementById('hud-n').textContent === '10'")
    recording = talk(page, hold_s)
    with wave.open(io.BytesIO(recording)) as w:  # made in the page: 16 kHz mono 16-bit
        assert (w.getframerate(), w.getnchannels(), w.getsampwidth()) == (16000, 1, 2)
        seconds = w.getnframes() / 16000
        assert hold_s - 0.3 < seconds < hold_s + 3.0, seconds  # late release: a busy machine
    heard = page.evaluate("window.skysim.voice.last")
    print(f"heard {heard['transcript']!r}, confidence {heard['confidence']:.2f}, "
          f"{heard['latency_s']:.2f} s ({page.evaluate('window.skysim.voice.method')})")
    assert heard["understood"], heard
    assert page.input_value("#command-input") == heard["command"]
    shown = re.search(r"confidence (\d+) %", page.inner_text("#voice-status"))
    assert shown is not None  # the page rounds half up (Math.round), Python to even
    assert abs(int(shown.group(1)) - heard["confidence"] * 100) <= 0.5 + 1e-9
    assert get_json(page.url + "api/commands") == []  # shown, not flown
    page.click("#command-form button[type=submit]")
    done = page.wait_for_selector("#history li[data-status='converged']", timeout=60_000)
    assert "spoken" in done.inner_text()
    assert "sent what you said" in page.inner_text("#voice-status")
    assert 1.5 < float(page.inner_text("#hud-dmin")) < 2.2  # 10 drones on r = 3 m: 1.85 m
    page.screenshot(path=str(artifacts(tmp_path) / "ground-station-voice.png"))

    page.click("#reset")
    page.check("#fly-on-release")
    talk(page, hold_s)
    assert page.evaluate("window.skysim.voice.last.understood"), page.inner_text("#voice-status")
    page.wait_for_selector("#history li[data-status='converged'] >> nth=1", timeout=60_000)
    log = get_json(page.url + "api/commands")
    assert [c["source"] for c in log] == ["voice", "voice"], log
    assert 1.5 < float(page.inner_text("#hud-dmin")) < 2.2


def test_a_denied_or_missing_microphone_says_so_and_nothing_flies(voice_page):
    page = voice_page
    page.evaluate("""() => { navigator.mediaDevices.getUserMedia = () =>
        Promise.reject(new DOMException("Permission denied", "NotAllowedError")); }""")
    page.hover("#mic")
    page.mouse.down()
    page.mouse.up()
    page.wait_for_selector("#voice-status[data-kind='error']")
    assert "microphone access denied" in page.inner_text("#voice-status")
    page.evaluate("() => { Object.defineProperty(navigator, 'mediaDevices', "
                  "{ value: undefined }); }")
    page.hover("#mic")
    page.mouse.down()
    page.mouse.up()
    page.wait_for_selector("#voice-status >> text=microphone unavailable")
    assert page.evaluate("window.skysim.voice.state") == "idle"
    assert get_json(page.url + "api/commands") == []


UNSURE = {"transcript": "form a circle of radius tree", "command": "form a circle of radius tree",
          "confidence": 0.31, "duration_s": 2.0, "transcriber": "pocketsphinx",
          "understood": False, "min_confidence": 0.5, "latency_s": 0.2,
          "did_you_mean": "form a circle of radius three meters",
          "reason": "not sure enough: confidence 0.31 < 0.50; not flown"}


def test_an_unsure_transcript_is_shown_not_flown_even_on_release(voice_page):
    """The page's side of a reply below min_confidence (the reply itself is
    test_voice_api's): shown with its did-you-mean, never put in the box, never flown."""
    page = voice_page
    page.route("**/api/voice", lambda route: route.fulfill(json=UNSURE))
    page.check("#fly-on-release")
    talk(page, 1.0)
    status = page.inner_text("#voice-status")
    assert "confidence 31 %" in status and "not flown" in status, status
    assert page.get_attribute("#voice-status", "data-kind") == "unsure"
    assert page.input_value("#command-input") == ""
    page.click("#voice-suggestion")
    assert page.input_value("#command-input") == UNSURE["did_you_mean"]
    page.wait_for_timeout(500)
    assert get_json(page.url + "api/commands") == []
