"""The ground station's push-to-talk: WAV bytes -> a transcript, off the 20 Hz loop.

``POST /api/voice`` (see `VoiceInput.transcribe`) never flies anything: the page puts a
confident transcript in the command box, and it flies only through ``POST /api/command``
(the person's Send, or "fly on release"), planned and guarded like typed text.

The WAV is checked and decoded (empty, not WAV, too long, silent: one-line errors) in the
request's thread, so bad audio is refused at once; the transcription runs in one worker
process (`skysim.web.voice_process`), started on first use or on ``POST /api/voice/warm``
(the page sends it when the button is pressed), which builds the transcriber once and
reuses it. Nothing of this takes the loop's lock.
"""

from __future__ import annotations

import asyncio
import threading
from dataclasses import dataclass
from typing import Any

import numpy as np
from fastapi import FastAPI, Request
from fastapi.responses import JSONResponse

from skysim.config import Config
from skysim.errors import InvalidInput
from skysim.web.live import LiveSession
from skysim.web.models import ErrorOut, VoiceOut
from skysim.web.voice_process import WorkerGone, WorkerLate, WorkerProcess

MAX_VOICE_BYTES = 2 * 1024 * 1024
"""Largest recording accepted, bytes (30 s of 16 kHz 16-bit mono is 0.96 MB)."""
MAX_IN_FLIGHT = 2
"""Recordings accepted at once (one transcribing, one waiting); more get 429."""
WORKER_SLACK_S = 30.0
"""Time allowed beyond ``voice.timeout_s`` to start the worker and build its model, s."""


class VoiceFailure(Exception):
    """A recording that cannot be transcribed: ``status`` (HTTP) and a one-line ``error``."""

    def __init__(self, status: int, error: str) -> None:
        super().__init__(error)
        self.status, self.error = status, " ".join(error.split())


@dataclass
class Heard:
    """What the worker heard, plus how long the transcription took (wall, s)."""

    text: str
    confidence: float
    duration_s: float
    transcriber: str
    latency_s: float
    nearest: str | None = None
    """The nearest command the planner understands, for a doubtful transcript."""
    heard_otherwise: str = ""
    """Another command heard in the same audio (`skysim.voice.Transcript`)."""


class VoiceInput:
    """The ground station's transcriber: one lazily started worker process, reused."""

    def __init__(self) -> None:
        self.worker = WorkerProcess()
        self._slots = threading.BoundedSemaphore(MAX_IN_FLIGHT)

    def warm(self, config: Config) -> None:
        """Start the worker and build the transcriber there, without waiting."""
        self.worker.try_call(("build", config, None), _wait_s(config))

    def transcribe(self, data: bytes, config: Config) -> dict[str, Any]:
        """The reply of ``POST /api/voice`` for WAV ``data``; raises `VoiceFailure`."""
        if not self._slots.acquire(blocking=False):
            raise VoiceFailure(429, "the transcriber is busy with other recordings; "
                                    "try again in a moment")
        try:
            audio, rate = _decode(data, config.voice.max_seconds)
            try:
                kind, value = self.worker.call(("transcribe", config, (audio, rate)),
                                               _wait_s(config))
            except (OSError, WorkerGone) as error:
                status = 504 if isinstance(error, WorkerLate) else 503
                raise VoiceFailure(status, f"transcription failed: {error}") from None
        finally:
            self._slots.release()
        if kind != "ok":
            raise VoiceFailure(400 if kind == "invalid" else 503,
                               f"transcription failed: {value}")
        return reply(Heard(**value), config.voice.min_confidence)

    def close(self) -> None:
        """Stop the worker (idempotent); a later recording starts a new one."""
        self.worker.close()


def add_voice_routes(app: FastAPI, live: LiveSession, voice: VoiceInput) -> None:
    """``POST /api/voice`` and ``POST /api/voice/warm`` on ``app``."""
    failures = {code: {"model": ErrorOut} for code in (400, 413, 429, 503, 504)}

    @app.post("/api/voice", response_model=VoiceOut, responses=failures,
              response_model_exclude_none=True,
              openapi_extra={"requestBody": {"required": True, "content": {
                  "audio/wav": {"schema": {"type": "string", "format": "binary"}}}}})
    async def transcribe(request: Request) -> Any:
        """Transcribe a WAV recording (body: audio/wav, any rate and channel count, at most
        voice.max_seconds); nothing is flown: send the transcript as a command to fly it."""
        data = await request.body()
        try:
            return await asyncio.to_thread(voice.transcribe, data, live.config)
        except VoiceFailure as failure:
            return JSONResponse({"error": failure.error}, status_code=failure.status)

    @app.post("/api/voice/warm", status_code=202)
    def warm() -> dict[str, bool]:
        """Start the transcriber now (the page sends this when the button is pressed)."""
        voice.warm(live.config)
        return {"warming": True}


def reply(heard: Heard, min_confidence: float) -> dict[str, Any]:
    """``POST /api/voice``'s body: the transcript, and the command the planner is given for
    it (spoken forms joined: "three d" -> "3d"); understood when the transcript is sure
    enough (at least ``min_confidence``, 0..1) and not empty, else a did-you-mean."""
    from skysim.voice.spoken import for_planner

    understood = bool(heard.text) and heard.confidence >= min_confidence
    out: dict[str, Any] = {
        "transcript": heard.text, "command": for_planner(heard.text),
        "confidence": round(heard.confidence, 3),
        "duration_s": round(heard.duration_s, 3), "transcriber": heard.transcriber,
        "understood": understood, "min_confidence": min_confidence,
        "latency_s": round(heard.latency_s, 3),
    }
    if not understood:
        out["did_you_mean"] = heard.nearest
        out["reason"] = (f"heard nothing I can use (confidence {heard.confidence:.2f})"
                         if not heard.text else
                         f'also heard as "{heard.heard_otherwise}", another command; '
                         "not flown: speak again" if heard.heard_otherwise else
                         f"not sure enough: confidence {heard.confidence:.2f} < "
                         f"{min_confidence:.2f}; not flown")
    return out


def _decode(data: bytes, max_seconds: float) -> tuple[np.ndarray, int]:
    """(audio (S,) float32 mono, 16000) or `VoiceFailure` 400 with the one-line reason."""
    from skysim.voice import decode_wav

    try:
        return decode_wav(data, max_seconds)
    except InvalidInput as error:
        raise VoiceFailure(400, str(error)) from None


def _wait_s(config: Config) -> float:
    """Longest wait for the worker's answer, s."""
    return config.voice.timeout_s + WORKER_SLACK_S
