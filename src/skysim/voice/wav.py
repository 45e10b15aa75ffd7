"""WAV bytes of any common format -> (S,) float32 mono at 16 kHz, or one clear error.

Reads 8/16/24/32-bit PCM, 32/64-bit float, any channel count and sample rate (scipy's
reader, so WAVE_FORMAT_EXTENSIBLE too). The duration is checked from the header before the
samples are decoded, so a 10-minute upload is refused without converting it.
"""

from __future__ import annotations

import io
import math
import struct
import warnings

import numpy as np
from scipy.io import wavfile

from skysim.errors import InvalidInput

SAMPLE_RATE = 16_000
"""Rate every transcriber receives, Hz."""
SILENCE_DBFS = -50.0
"""Audio whose loudest sample is below this (dB full scale) is silence."""
MAX_RATE = 384_000


def decode_wav(data: bytes, max_seconds: float = 30.0) -> tuple[np.ndarray, int]:
    """Decode WAV ``data`` to ``(audio, 16000)``: audio (S,) float32 mono in [-1, 1].

    Raises `InvalidInput` (one line saying which) for empty, not-WAV, longer than
    ``max_seconds`` (s), or silent audio.
    """
    if not data:
        raise InvalidInput("audio is empty (0 bytes): record or upload a WAV file")
    if data[:4] not in (b"RIFF", b"RIFX") or data[8:12] != b"WAVE":
        raise InvalidInput(f"audio is not a WAV file (starts with {data[:4]!r}); "
                           "send RIFF/WAVE audio")
    header_s = _header_duration(data)
    if header_s is not None and header_s > max_seconds:
        raise InvalidInput(f"audio is too long: {header_s:.1f} s > {max_seconds:g} s")
    rate, samples = _read(data)
    if samples.size == 0:
        raise InvalidInput("audio is empty: the WAV file has no samples")
    duration_s = samples.shape[0] / rate
    if duration_s > max_seconds:
        raise InvalidInput(f"audio is too long: {duration_s:.1f} s > {max_seconds:g} s")
    mono = _to_float(samples)
    if mono.ndim == 2:
        mono = mono.mean(axis=1)
    peak = float(np.max(np.abs(mono)))
    if peak <= 10 ** (SILENCE_DBFS / 20):
        level = "-inf" if peak == 0 else f"{20 * math.log10(peak):.0f}"
        raise InvalidInput(f"audio is silent (loudest sample {level} dBFS): nothing to "
                           "transcribe")
    return resample(mono, rate), SAMPLE_RATE


def resample(audio: np.ndarray, rate: int, target: int = SAMPLE_RATE) -> np.ndarray:
    """audio: (S,) at ``rate`` Hz -> (S',) float32 at ``target`` Hz, clipped to [-1, 1]."""
    if rate != target:
        from scipy.signal import resample_poly  # ~0.5 s to import: only when needed

        g = math.gcd(rate, target)
        audio = resample_poly(audio, target // g, rate // g)
    return np.clip(audio, -1.0, 1.0).astype(np.float32)


def _read(data: bytes) -> tuple[int, np.ndarray]:
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", wavfile.WavFileWarning)
            rate, samples = wavfile.read(io.BytesIO(data), mmap=False)
    except Exception as error:  # scipy raises ValueError, EOFError, UnboundLocalError, ...
        reason = str(error).splitlines()[0] if str(error) else type(error).__name__
        raise InvalidInput(f"audio is not a readable WAV file: {reason[:120]}") from None
    if not 0 < rate <= MAX_RATE:
        raise InvalidInput(f"audio sample rate {rate} Hz is out of range (1..{MAX_RATE})")
    if samples.ndim == 2 and samples.shape[1] == 0:
        raise InvalidInput("audio is not a readable WAV file: it has no channels")
    return int(rate), samples


def _to_float(samples: np.ndarray) -> np.ndarray:
    """Integer PCM -> float64 in [-1, 1); float WAVs pass through (non-finite refused)."""
    kind = samples.dtype
    if kind == np.uint8:
        return (samples.astype(np.float64) - 128.0) / 128.0
    if np.issubdtype(kind, np.integer):
        return samples.astype(np.float64) / float(2 ** (8 * kind.itemsize - 1))
    out = samples.astype(np.float64)
    if not np.all(np.isfinite(out)):
        raise InvalidInput("audio has non-finite samples (NaN or infinity)")
    return out


def _header_duration(data: bytes) -> float | None:
    """Seconds of audio the RIFF header and the bytes present allow, or None if unknown."""
    order = "<" if data[:4] == b"RIFF" else ">"
    pos, byte_rate = 12, 0
    while pos + 8 <= len(data):
        chunk, size = data[pos:pos + 4], struct.unpack(order + "I", data[pos + 4:pos + 8])[0]
        if chunk == b"fmt " and size >= 12 and pos + 16 <= len(data):
            byte_rate = struct.unpack(order + "I", data[pos + 16:pos + 20])[0]
        elif chunk == b"data":  # a streamed WAV's size field may overstate: count bytes
            size = min(size, len(data) - pos - 8)
            return size / byte_rate if byte_rate > 0 else None
        pos += 8 + size + (size & 1)
    return None
