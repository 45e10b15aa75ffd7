"""POST /api/voice with the real pocketsphinx transcriber and speech from espeak-ng: a
spoken command comes back as text with its confidence and is not flown; bad audio (empty,
not WAV, too big, too long, silent) gets a one-line error and nothing moves; the 20 Hz loop
keeps ticking while a long recording is transcribed; the transcriber is built once."""

from __future__ import annotations

import io
import os
import time
import wave

import numpy as np
import pytest
from fastapi.testclient import TestClient
from web_support import SPOKEN_CIRCLE, speech, tick_stamps, wait_until

from skysim.config import Config
from skysim.web.app import create_app
from skysim.web.live import LiveSession
from skysim.web.voice import MAX_VOICE_BYTES, Heard, reply
from skysim.web.voice_process import WorkerLate, WorkerProcess
from skysim.web.voice_worker import nearest

SPOKEN = SPOKEN_CIRCLE


@pytest.fixture(scope="module")
def said() -> bytes:
    return speech(SPOKEN)


@pytest.fixture
def station():
    """(client, live session) with the loop running at real time."""
    live = LiveSession(Config(), 10)
    with TestClient(create_app(live), base_url="http://127.0.0.1") as client:
        yield client, live


def post(client: TestClient, body: bytes):
    return client.post("/api/voice", content=body, headers={"Content-Type": "audio/wav"})


def wav(samples: np.ndarray, rate: int = 16000) -> bytes:
    """samples: (S,) float in [-1, 1] -> 16-bit mono WAV bytes."""
    out = io.BytesIO()
    with wave.open(out, "wb") as w:
        w.setnchannels(1), w.setsampwidth(2), w.setframerate(rate)
        w.writeframes((np.clip(samples, -1, 1) * 32767).astype("<i2").tobytes())
    return out.getvalue()


def test_a_spoken_command_comes_back_as_text_and_is_not_flown(station, said):
    client, live = station
    goals = live.session.goals.copy()
    began = time.perf_counter()
    first = post(client, said)
    cold_s = time.perf_counter() - began
    assert first.status_code == 200, first.text
    heard = first.json()
    assert heard["transcriber"] == "pocketsphinx" and 0.0 <= heard["confidence"] <= 1.0
    assert heard["understood"] and heard["transcript"], heard
    assert "circle" in heard["transcript"] and abs(heard["duration_s"] - 3.6) < 1.5
    again = post(client, said).json()
    print(f"voice: cold {cold_s:.2f} s (worker start + model), warm transcription "
          f"{again['latency_s']:.2f} s for {again['duration_s']:.1f} s of speech")
    assert again["understood"] and "circle" in again["transcript"]
    assert client.app.state.voice.worker.started == 1  # built once, reused
    assert client.get("/api/commands").json() == []  # nothing flown: the person sends it
    np.testing.assert_array_equal(live.session.goals, goals)
    sent = client.post("/api/command", json={"text": heard["transcript"], "source": "voice"})
    assert sent.status_code == 202 and sent.json()["source"] == "voice"


@pytest.mark.parametrize("body, status, error", [
    (b"", 400, "audio is empty"),
    (b'{"text": "form a circle"}', 400, "not a WAV file"),
    (wav(np.zeros(16000)), 400, "silent"),
    (wav(0.3 * np.sin(np.arange(8000 * 31) * 0.3), rate=8000), 400, "too long"),
    (b"RIFF" + bytes(MAX_VOICE_BYTES), 413, f"over {MAX_VOICE_BYTES} bytes"),
])
def test_bad_audio_gets_a_one_line_error_and_nothing_moves(station, body, status, error):
    client, live = station
    goals = live.session.goals.copy()
    answer = post(client, body)
    assert answer.status_code == status, answer.text
    message = answer.json()["error"]
    assert error in message and "\n" not in message, message
    assert client.get("/api/commands").json() == []
    np.testing.assert_array_equal(live.session.goals, goals)


def test_ten_minutes_is_refused_by_its_size_before_it_is_read(station):
    client, _ = station
    ten_minutes = wav(np.full(16000 * 600, 0.1))
    answer = post(client, ten_minutes)
    assert answer.status_code == 413 and "bytes" in answer.json()["error"]


def test_an_unsure_transcript_is_not_understood_and_offers_the_nearest_command():
    assert nearest("form a circle of radius tree").startswith("form a circle of radius three")
    assert nearest("make a three d cube") == "form a 3d cube"  # as the planner reads it
    assert nearest("") is None
    for kept in ("do not land", "don't take off", "if the wind land", "should I land?"):
        assert nearest(kept) is None  # never offered without its negation or condition
    unsure = reply(Heard("form a circle of radius tree", 0.2, 2.0, "pocketsphinx", 0.3,
                         nearest="form a circle of radius three metres"), 0.5)
    assert not unsure["understood"] and "0.20 < 0.50" in unsure["reason"]
    assert unsure["did_you_mean"] == "form a circle of radius three metres"
    nothing = reply(Heard("", 0.0, 2.0, "pocketsphinx", 0.3), 0.5)
    assert not nothing["understood"] and nothing["did_you_mean"] is None
    sure = reply(Heard("form a circle", 0.9, 2.0, "pocketsphinx", 0.3), 0.5)
    assert sure["understood"] and "did_you_mean" not in sure
    torn = reply(Heard("form a circle", 0.06, 2.0, "whisper", 0.3,
                       heard_otherwise="form a star"), 0.5)
    assert not torn["understood"] and torn["did_you_mean"] is None
    assert torn["reason"] == 'also heard as "form a star", another command; not flown: speak again'


def test_the_loop_keeps_ticking_while_a_long_recording_is_transcribed(station, said):
    client, live = station
    post(client, said)  # the worker is up and its model built: time the decoding alone
    long = speech(SPOKEN, repeat=6)  # ~22 s of speech
    stamps = tick_stamps(live)
    wait_until(lambda: len(stamps) > 5)
    began = time.perf_counter()
    answer = post(client, long)
    ended = time.perf_counter()
    assert answer.status_code == 200, answer.text
    during = np.array([s for s in stamps if began <= s <= ended])
    gaps = np.diff(during)
    print(f"voice: {answer.json()['duration_s']:.1f} s transcribed in {ended - began:.2f} s; "
          f"{len(during)} ticks meanwhile, longest gap {gaps.max() * 1e3:.0f} ms")
    assert ended - began > 0.5  # long enough to matter
    assert len(during) >= 0.6 * (ended - began) / live.config.sim.dt
    # 50-75 ms here on 2 idle cores (in a thread: 2.0 s); slack for cores other jobs share
    assert gaps.max() < 0.3, f"a {gaps.max() * 1e3:.0f} ms gap"


def test_a_worker_that_dies_is_replaced_on_the_next_recording(station, said):
    client, _ = station
    assert post(client, said).status_code == 200
    worker = client.app.state.voice.worker
    os.kill(worker._process.pid, 9)
    answer = post(client, said)
    assert answer.status_code in (200, 503), answer.text
    if answer.status_code == 503:  # it died mid-request: the next one is served
        answer = post(client, said)
    assert answer.status_code == 200 and worker.started == 2


def test_pressing_the_button_warms_the_transcriber_up_off_the_request(station, said):
    client, _ = station
    worker = client.app.state.voice.worker
    assert worker.started == 0  # lazily: nothing until the microphone is used
    began = time.perf_counter()
    assert client.post("/api/voice/warm").status_code == 202
    assert time.perf_counter() - began < 0.5  # it does not wait for the model
    wait_until(lambda: worker.started == 1)
    answer = post(client, said)
    assert answer.status_code == 200 and worker.started == 1


def test_a_worker_that_does_not_answer_in_time_is_stopped():
    worker = WorkerProcess()
    try:
        with pytest.raises(WorkerLate, match="no answer within 0.01 s"):
            worker.call(("build", Config(), None), timeout_s=0.01)  # starting takes longer
        assert worker._process is None and worker.started == 1
        assert worker.call(("build", Config(), None), timeout_s=60.0) == ("ok", None)
    finally:
        worker.close()
