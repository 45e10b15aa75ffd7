"""Synthesised speech end to end: espeak-ng speaks the paper's commands in a voice and at a
speed pocketsphinx was not tuned on (``skysim.bench.voice.SEEN``), sox resamples, numpy adds
white noise at 20 dB SNR; pocketsphinx transcribes and the offline planner must fly the
typed command's goals (matched within 5 cm), with no wrong plan flown.
"""

from __future__ import annotations

import pytest

from skysim.bench.voice import COMMANDS, SEEN, TUNED, run_one
from skysim.config import Config
from skysim.voice import decode_wav, transcribe_wav
from skysim.voice.judge import plan_goals
from skysim.voice.spoken import for_planner
from skysim.voice.synth import add_noise, speak

PAPER = [(typed, n) for category, typed, n in COMMANDS if category == "paper"]
VOICE, WPM = "en-us+m3", 180


def test_the_voice_is_held_out():
    assert f"{VOICE}@{WPM}" in SEEN and f"{VOICE}@{WPM}" not in TUNED


@pytest.mark.parametrize("snr", [None, 20.0], ids=["clean", "20dB"])
def test_held_out_voice_flies_the_paper_commands(snr):
    rows = [run_one(typed, n, VOICE, WPM, snr, Config()) for typed, n in PAPER]
    correct = sum(r["correct"] for r in rows)
    wer = sum(r["wer"] for r in rows) / len(rows)
    failures = [(r["spoken"], r["transcript"], r["confidence"]) for r in rows
                if not r["correct"]]
    assert correct / len(rows) >= 0.9, failures
    assert wer <= 0.05, failures
    assert not any(r["wrong_flown"] for r in rows), failures
    # CPU seconds, not wall clock: the same on a busy machine (the benchmark reports both)
    scaled = sorted(r["cpu_s"] * 4.0 / r["duration_s"] for r in rows if r["duration_s"] >= 2.0)
    assert scaled[len(scaled) // 2] < 1.0, "median decoding CPU time for a 4 s utterance"


def test_a_spoken_negation_is_not_flown():
    heard = transcribe_wav(speak("do not land", VOICE, WPM), Config())
    assert heard.text == "do not land"
    assert plan_goals(for_planner(heard.text), 10, Config()) is None


def test_noise_is_at_the_asked_ratio():
    import numpy as np

    clean = decode_wav(speak("form a star", "en-us", 160))[0].astype(np.float64)
    noisy = decode_wav(add_noise(speak("form a star", "en-us", 160), 20.0))[0]
    noise = noisy - clean
    active = clean[np.abs(clean) > 0.01]
    snr = 10 * np.log10(np.mean(active ** 2) / np.mean(noise ** 2))
    assert snr == pytest.approx(20.0, abs=0.5)
