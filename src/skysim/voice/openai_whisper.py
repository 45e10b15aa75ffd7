"""``openai`` transcriber: any OpenAI-compatible ``/v1/audio/transcriptions`` server (OpenAI
Whisper, faster-whisper-server, whisper.cpp's server) through the official ``openai`` SDK.

Server: ``[voice] base_url``, else ``OPENAI_BASE_URL``, else OpenAI; the key comes from
``OPENAI_API_KEY`` only (local servers need none). The audio is sent as 16 kHz 16-bit
mono WAV (multipart upload) asking for ``verbose_json``; the confidence is the mean over
segments of exp(avg_logprob) x (1 - no_speech_prob). A server that answers plain ``json``
(text only) gives no scores: its transcript gets confidence 1.0 and is still shown before
it flies.
"""

from __future__ import annotations

import io
import math
import os
import re
from typing import Any

import numpy as np
from scipy.io import wavfile

from skysim.config import Config
from skysim.errors import BackendUnavailable, SkySimError
from skysim.voice.base import Transcript
from skysim.voice.wav import SAMPLE_RATE, resample

DEFAULT_MODEL = "whisper-1"
OPENAI_URL = "https://api.openai.com/v1"
_NOT_WORD = re.compile(r"(?<!\d)\.|\.(?!\d)|[^\w\s'.%-]")


class TranscriptionFailed(SkySimError):
    """The transcription server answered with an error or not at all."""


class OpenAITranscriber:
    """Sends audio to ``base_url``'s ``/audio/transcriptions``; no retries in the SDK."""

    name = "openai"

    def __init__(self, config: Config) -> None:
        try:
            import openai
        except ImportError:
            raise BackendUnavailable("transcriber 'openai' needs the openai package: "
                                     "pip install 'skysim[voice]'") from None
        params = config.voice
        base_url = params.base_url or os.environ.get("OPENAI_BASE_URL") or OPENAI_URL
        key = os.environ.get("OPENAI_API_KEY")
        if not key and base_url.rstrip("/") == OPENAI_URL:
            raise BackendUnavailable("transcriber 'openai' needs OPENAI_API_KEY in the "
                                     "environment (or [voice] base_url for a local server)")
        self._openai = openai
        self.base_url, self.model = base_url, params.model or DEFAULT_MODEL
        self.language, self.timeout_s = params.language, params.timeout_s
        self.client = openai.OpenAI(api_key=key or "not-needed", base_url=base_url,
                                    timeout=params.timeout_s, max_retries=0)

    def transcribe(self, audio: np.ndarray, rate: int) -> Transcript:
        """audio: (S,) float32 mono in [-1, 1] at ``rate`` Hz -> the server's transcript."""
        answer = self._request(wav_bytes(audio, rate))
        text = getattr(answer, "text", None)
        if not isinstance(text, str):
            raise TranscriptionFailed(f"openai: {self.base_url} answered without a text")
        return Transcript(text=clean_text(text), confidence=segment_confidence(answer),
                          duration_s=len(audio) / rate, transcriber=self.name)

    def _request(self, wav: bytes) -> Any:
        try:
            return self.client.audio.transcriptions.create(
                model=self.model, file=("command.wav", wav, "audio/wav"),
                response_format="verbose_json", language=self.language or None,
                temperature=0.0)
        except self._openai.APITimeoutError:
            raise TranscriptionFailed(f"openai: no transcript from {self.base_url} within "
                                 f"{self.timeout_s:g} s") from None
        except self._openai.APIConnectionError:
            raise TranscriptionFailed(f"openai: cannot connect to {self.base_url}") from None
        except self._openai.APIStatusError as error:
            raise TranscriptionFailed(f"openai: HTTP {error.status_code} from "
                                      f"{self.base_url}") from None


def wav_bytes(audio: np.ndarray, rate: int) -> bytes:
    """audio: (S,) float32 in [-1, 1] at ``rate`` Hz -> 16 kHz 16-bit mono WAV bytes."""
    out = io.BytesIO()
    wavfile.write(out, SAMPLE_RATE, (resample(audio, rate) * 32767.0).astype(np.int16))
    return out.getvalue()


def clean_text(text: str) -> str:
    """Whisper's "Form a circle, radius 2.5 m." -> "form a circle radius 2.5 m"."""
    return " ".join(_NOT_WORD.sub(" ", text.lower()).split())


def segment_confidence(answer: Any) -> float:
    """Mean over segments of exp(avg_logprob) x (1 - no_speech_prob), 0..1; 1.0 when the
    answer has no segment scores (plain json)."""
    segments = getattr(answer, "segments", None) or []
    scores = []
    for seg in segments:
        get = seg.get if isinstance(seg, dict) else lambda k, s=seg: getattr(s, k, None)
        logprob, no_speech = get("avg_logprob"), get("no_speech_prob") or 0.0
        if isinstance(logprob, int | float) and math.isfinite(logprob):
            scores.append(math.exp(min(logprob, 0.0)) * (1.0 - min(max(no_speech, 0.0), 1.0)))
    return float(sum(scores) / len(scores)) if scores else 1.0


def make_openai_transcriber(config: Config) -> OpenAITranscriber:
    """Registry factory for ``openai``."""
    return OpenAITranscriber(config)
