"""The Transcriber seam: mono audio -> `Transcript` (lower-case words and a confidence)."""

from __future__ import annotations

import threading
from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol

import numpy as np

from skysim.registry import Registry

if TYPE_CHECKING:
    from skysim.config import Config, VoiceParams


@dataclass(frozen=True)
class Transcript:
    """What a transcriber heard."""

    text: str
    """Lower-case words separated by single spaces ("" when nothing was recognised)."""
    confidence: float
    """How sure the transcriber is, 0..1."""
    duration_s: float
    """Length of the audio, s."""
    transcriber: str
    """Registry name of the transcriber that produced it."""
    heard_otherwise: str = ""
    """Another command heard in the same audio that would fly differently (a second
    model's), which made ``text`` doubtful; "" when none."""


class Transcriber(Protocol):
    """Turns speech into text; may be slow (seconds) and may raise `SkySimError`."""

    name: str

    def transcribe(self, audio: np.ndarray, rate: int) -> Transcript:
        """audio: (S,) float32 mono in [-1, 1]; rate: samples per second, Hz."""
        ...


TRANSCRIBERS: Registry[Transcriber] = Registry("transcriber")
"""Transcriber factories by name; each factory takes a `skysim.config.Config`."""

TRANSCRIBERS.register_lazy("pocketsphinx", "skysim.voice.sphinx:make_sphinx_transcriber")
TRANSCRIBERS.register_lazy("whisper", "skysim.voice.local_whisper:make_whisper_transcriber")
TRANSCRIBERS.register_lazy("openai", "skysim.voice.openai_whisper:make_openai_transcriber")


def make_transcriber(config: Config) -> Transcriber:
    """Build the transcriber named by ``config.voice.transcriber`` (unknown name: error
    listing the valid ones)."""
    return TRANSCRIBERS.create(config.voice.transcriber, config)


_BUILT: dict[VoiceParams, Transcriber] = {}
_LOCK = threading.Lock()


def cached_transcriber(config: Config) -> Transcriber:
    """The transcriber for ``config``, built once per ``[voice]`` settings (a decoder with
    its language model takes ~0.5 s to load); the last four are kept."""
    with _LOCK:
        if config.voice not in _BUILT:
            if len(_BUILT) >= 4:
                _BUILT.pop(next(iter(_BUILT)))
            _BUILT[config.voice] = make_transcriber(config)
        return _BUILT[config.voice]


def transcribe_wav(data: bytes, config: Config) -> Transcript:
    """Decode WAV bytes (any format, see `decode_wav`) and transcribe them."""
    from skysim.voice.wav import decode_wav

    audio, rate = decode_wav(data, config.voice.max_seconds)
    return cached_transcriber(config).transcribe(audio, rate)
