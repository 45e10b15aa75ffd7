"""Shared fixtures of the voice tests: synthesised speech (espeak-ng + sox)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))  # voice_support, whisper_wire


@pytest.fixture(scope="session")
def speech() -> bytes:
    """A paper command spoken by espeak-ng (en-us, 160 wpm), 16 kHz mono WAV."""
    from skysim.voice.synth import speak

    return speak("form a sphere of radius two meters", "en-us", 160)
