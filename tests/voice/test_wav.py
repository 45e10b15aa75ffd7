"""decode_wav: every common WAV format to 16 kHz mono float32; bad audio is one line."""

from __future__ import annotations

import struct

import numpy as np
import pytest
from voice_support import wav_of

from skysim.errors import InvalidInput
from skysim.voice import SAMPLE_RATE, decode_wav

TONE_HZ = 440.0


def _tone(rate: int, seconds: float = 0.5, amplitude: float = 0.5) -> np.ndarray:
    t = np.arange(int(rate * seconds)) / rate
    return amplitude * np.sin(2 * np.pi * TONE_HZ * t)


@pytest.mark.parametrize("rate", [8000, 16000, 22050, 44100, 48000])
@pytest.mark.parametrize("kind", ["uint8", "int16", "int32", "float32", "float64"])
def test_formats_and_rates_become_16k_mono(rate, kind):
    x = _tone(rate)
    samples = {"uint8": lambda v: np.round(v * 127 + 128).astype(np.uint8),
               "int16": lambda v: np.round(v * 32767).astype(np.int16),
               "int32": lambda v: np.round(v * 2**31 * 0.999).astype(np.int32),
               "float32": lambda v: v.astype(np.float32),
               "float64": lambda v: v}[kind](x)
    audio, out_rate = decode_wav(wav_of(samples, rate))
    assert out_rate == SAMPLE_RATE and audio.dtype == np.float32 and audio.ndim == 1
    assert abs(len(audio) - 0.5 * SAMPLE_RATE) <= 1
    assert np.max(np.abs(audio)) == pytest.approx(0.5, abs=0.02)
    spectrum = np.abs(np.fft.rfft(audio))
    assert np.argmax(spectrum) * SAMPLE_RATE / len(audio) == pytest.approx(TONE_HZ, abs=3)


def test_24_bit_pcm():
    x = np.round(_tone(16000) * (2**23 - 1)).astype(np.int32)
    raw = b"".join(struct.pack("<i", int(v))[:3] for v in x)
    header = (b"RIFF" + struct.pack("<I", 36 + len(raw)) + b"WAVEfmt "
              + struct.pack("<IHHIIHH", 16, 1, 1, 16000, 48000, 3, 24)
              + b"data" + struct.pack("<I", len(raw)))
    audio, _ = decode_wav(header + raw)
    assert np.max(np.abs(audio)) == pytest.approx(0.5, abs=0.01)


def test_channels_are_averaged():
    left = _tone(16000)
    stereo = np.stack([left, np.zeros_like(left), left, left], axis=1).astype(np.float32)
    audio, _ = decode_wav(wav_of(stereo, 16000))
    assert np.allclose(audio, 0.75 * left, atol=1e-5)


@pytest.mark.parametrize(("data", "message"), [
    (b"", "audio is empty (0 bytes)"),
    (b"hello, this is text", "audio is not a WAV file"),
    (b"ID3\x04" + bytes(100), "audio is not a WAV file"),
    (b"RIFF\x10\x00\x00\x00WAVEjunk\x04\x00\x00\x00abcd", "audio is not a readable WAV file"),
])
def test_not_audio_is_one_line(data, message):
    with pytest.raises(InvalidInput, match="^" + message.replace("(", r"\(").replace(")", r"\)")
                       ) as error:
        decode_wav(data)
    assert "\n" not in str(error.value)


def test_no_samples_is_empty():
    with pytest.raises(InvalidInput, match="^audio is empty: the WAV file has no samples$"):
        decode_wav(wav_of(np.zeros(0, np.int16), 16000))


def test_ten_minutes_is_refused_from_the_header():
    ten_minutes = wav_of(np.full(600 * 8000, 1000, np.int16), 8000)
    with pytest.raises(InvalidInput, match=r"^audio is too long: 600\.0 s > 30 s$"):
        decode_wav(ten_minutes)
    assert decode_wav(ten_minutes, max_seconds=700)[0].size == 600 * SAMPLE_RATE


def test_silence_is_refused():
    with pytest.raises(InvalidInput, match=r"^audio is silent \(loudest sample -inf dBFS\)"):
        decode_wav(wav_of(np.zeros(16000, np.int16), 16000))
    with pytest.raises(InvalidInput, match=r"^audio is silent \(loudest sample -70 dBFS\)"):
        decode_wav(wav_of(np.full(16000, 10, np.int16), 16000))


def test_non_finite_float_is_refused():
    x = _tone(16000).astype(np.float32)
    x[100] = np.nan
    with pytest.raises(InvalidInput, match="non-finite"):
        decode_wav(wav_of(x, 16000))
