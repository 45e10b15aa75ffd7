"""The ``openai`` transcriber against a loopback server speaking the real
/v1/audio/transcriptions wire format (multipart upload, json / verbose_json answers)."""

from __future__ import annotations

import io
import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.io import wavfile
from whisper_wire import Answer, WhisperServer

from skysim.config import Config
from skysim.errors import BackendUnavailable, SkySimError
from skysim.voice import make_transcriber, transcribe_wav
from skysim.voice.openai_whisper import clean_text


@pytest.fixture()
def server():
    wire = WhisperServer().start()
    yield wire
    wire.stop()


def _config(url: str, **voice: object) -> Config:
    base = Config()
    return replace(base, voice=replace(base.voice, transcriber="openai", base_url=url,
                                       **voice)).validate()


def test_uploads_16k_mono_wav_and_reads_verbose_json(server, speech):
    server.script(Answer("Form a sphere of radius 2 meters.", avg_logprob=-0.2,
                         no_speech_prob=0.1))
    heard = make_transcriber(_config(server.url, model="tiny.en")).transcribe(
        *_decoded(speech))
    assert heard.text == "form a sphere of radius 2 meters"
    assert heard.transcriber == "openai"
    assert heard.confidence == pytest.approx(math.exp(-0.2) * 0.9)
    request = server.requests[-1]
    assert request["path"] == "/v1/audio/transcriptions"
    headers = {k.lower(): v for k, v in request["headers"].items()}
    assert headers["content-type"].startswith("multipart/form-data")
    assert request["fields"]["model"] == "tiny.en"
    assert request["fields"]["response_format"] == "verbose_json"
    assert request["fields"]["language"] == "en"
    rate, sent = wavfile.read(io.BytesIO(request["file"]["bytes"]))
    assert request["file"]["name"].endswith(".wav")
    assert (rate, sent.dtype, sent.ndim) == (16000, np.int16, 1)
    assert abs(len(sent) / rate - heard.duration_s) < 0.01


def test_any_input_format_reaches_the_server_as_16k_mono(server):
    stereo = (0.3 * np.sin(np.arange(44100)[:, None] * [0.05, 0.07])).astype(np.float32)
    out = io.BytesIO()
    wavfile.write(out, 44100, stereo)
    server.script("Land.")
    assert transcribe_wav(out.getvalue(), _config(server.url)).text == "land"
    rate, sent = wavfile.read(io.BytesIO(server.requests[-1]["file"]["bytes"]))
    assert rate == 16000 and sent.ndim == 1 and abs(len(sent) - 16000) <= 1


def test_plain_json_answer_has_full_confidence(server, speech, monkeypatch):
    import skysim.voice.openai_whisper as adapter

    server.script("Move 2.5 m forward!")
    transcriber = make_transcriber(_config(server.url))
    monkeypatch.setattr(transcriber, "_request", lambda wav: transcriber.client.audio
                        .transcriptions.create(model="m", file=("a.wav", wav, "audio/wav"),
                                               response_format="json"))
    heard = transcriber.transcribe(*_decoded(speech))
    assert (heard.text, heard.confidence) == ("move 2.5 m forward", 1.0)
    assert server.requests[-1]["fields"]["response_format"] == "json"
    assert adapter.segment_confidence(object()) == 1.0


def test_http_error_is_one_line(server, speech):
    server.script(Answer(status=500))
    with pytest.raises(SkySimError, match=r"^openai: HTTP 500 from http://127\.0\.0\.1"):
        make_transcriber(_config(server.url)).transcribe(*_decoded(speech))


def test_unreachable_server_is_one_line(speech):
    with pytest.raises(SkySimError, match="cannot connect to http://127.0.0.1:9/v1"):
        make_transcriber(_config("http://127.0.0.1:9/v1")).transcribe(*_decoded(speech))


def test_official_url_needs_a_key(monkeypatch):
    monkeypatch.delenv("OPENAI_API_KEY", raising=False)
    monkeypatch.delenv("OPENAI_BASE_URL", raising=False)
    with pytest.raises(BackendUnavailable, match="OPENAI_API_KEY"):
        make_transcriber(_config(""))


def test_key_is_sent_as_bearer(server, speech, monkeypatch):
    monkeypatch.setenv("OPENAI_API_KEY", "sk-test-123")
    server.script("Land.")
    make_transcriber(_config(server.url)).transcribe(*_decoded(speech))
    headers = {k.lower(): v for k, v in server.requests[-1]["headers"].items()}
    assert headers["authorization"] == "Bearer sk-test-123"


def test_clean_text_keeps_decimals_and_drops_punctuation():
    assert clean_text("Form a 5x6 grid, at 2.5 m!") == "form a 5x6 grid at 2.5 m"
    assert clean_text("Don't land.") == "don't land"


def _decoded(wav: bytes):
    from skysim.voice import decode_wav

    return decode_wav(wav)
