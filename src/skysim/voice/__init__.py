"""Spoken commands: WAV bytes -> mono 16 kHz audio -> `Transcript` -> a planner's command.

Core (numpy/scipy only). The transcribers' SDKs (pocketsphinx, openai) are imported only
inside their adapter modules, when one is built.
"""

from skysim.voice.base import (
    TRANSCRIBERS,
    Transcriber,
    Transcript,
    cached_transcriber,
    make_transcriber,
    transcribe_wav,
)
from skysim.voice.wav import SAMPLE_RATE, decode_wav

__all__ = ["SAMPLE_RATE", "TRANSCRIBERS", "Transcriber", "Transcript", "cached_transcriber",
           "decode_wav", "make_transcriber", "transcribe_wav"]
