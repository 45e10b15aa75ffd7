"""Helpers the voice tests import (not a conftest: ``from conftest import`` finds whichever
conftest another test directory put on the path first)."""

from __future__ import annotations

import io

import numpy as np
from scipy.io import wavfile


def wav_of(samples: np.ndarray, rate: int) -> bytes:
    """WAV bytes of ``samples`` ((S,) or (S, C); dtype picks the sample format)."""
    out = io.BytesIO()
    wavfile.write(out, rate, samples)
    return out.getvalue()
