"""Synthesised speech for tests and ``skysim bench voice``: Debian's ``espeak-ng`` speaks,
``sox`` resamples, numpy adds white noise at a chosen signal-to-noise ratio.

Both programs are run as subprocesses (no shell); a missing one is `BackendUnavailable`
naming the package to install.
"""

from __future__ import annotations

import io
import shutil
import subprocess

import numpy as np
from scipy.io import wavfile

from skysim.errors import BackendUnavailable, InvalidInput


def _tool(name: str) -> str:
    path = shutil.which(name)
    if path is None:
        raise BackendUnavailable(f"{name} is not installed: sudo apt-get install {name}")
    return path


def speak(text: str, voice: str = "en-us", wpm: int = 160, rate: int = 16000) -> bytes:
    """``text`` spoken by espeak-ng voice ``voice`` at ``wpm`` words a minute, resampled by
    sox to ``rate`` Hz: WAV bytes, 16-bit mono, the same bytes on every call."""
    if not text.strip() or text.lstrip().startswith("-"):
        raise InvalidInput(f"cannot speak {text!r}")
    spoken = subprocess.run([_tool("espeak-ng"), "-v", voice, "-s", str(wpm), "--stdout", text],
                            capture_output=True, check=True, timeout=60).stdout
    # -R: sox's dither is seeded, so the same text in the same voice is the same audio
    streamed = subprocess.run([_tool("sox"), "-R", "-t", "wav", "-", "-t", "raw", "-e", "signed",
                               "-r", str(rate), "-c", "1", "-b", "16", "-L", "-"],
                              input=spoken, capture_output=True, check=True, timeout=60).stdout
    out = io.BytesIO()
    wavfile.write(out, rate, np.frombuffer(streamed, dtype="<i2"))
    return out.getvalue()


def add_noise(wav: bytes, snr_db: float | None, seed: int = 0) -> bytes:
    """WAV bytes with white Gaussian noise added at ``snr_db`` dB below the speech power
    (the mean power of samples above 1 % of full scale); None returns ``wav`` unchanged."""
    if snr_db is None:
        return wav
    rate, samples = wavfile.read(io.BytesIO(wav))
    x = samples.astype(np.float64) / 32768.0
    active = x[np.abs(x) > 0.01]
    power = float(np.mean(active ** 2)) if active.size else float(np.mean(x ** 2))
    noise = np.random.default_rng(seed).normal(0.0, np.sqrt(power / 10 ** (snr_db / 10)),
                                               x.shape)
    y = np.clip(x + noise, -1.0, 32767 / 32768)
    out = io.BytesIO()
    wavfile.write(out, rate, np.round(y * 32768.0).astype(np.int16))
    return out.getvalue()
