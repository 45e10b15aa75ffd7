"""Shared fixtures of the voice tests: synthesised speech (espeak-ng + sox), WAV builders."""

from __future__ import annotations

import io
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.io import wavfile

sys.path.insert(0, str(Path(__file__).parent))


def wav_of(samples: np.ndarray, rate: int) -> bytes:
    """WAV bytes of ``samples`` ((S,) or (S, C); dtype picks the sample format)."""
    out = io.BytesIO()
    wavfile.write(out, rate, samples)
    return out.getvalue()


@pytest.fixture(scope="session")
def speech() -> bytes:
    """A paper command spoken by espeak-ng (en-us, 160 wpm), 16 kHz mono WAV."""
    from skysim.voice.synth import speak

    return speak("form a sphere of radius two meters", "en-us", 160)
