"""Whisper base as a judge of texts (`whisper_score`) and the repair by sound it decides
(``[voice] repair``): right repairs are taken, wrong ones are refused by the audio."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from skysim.config import Config
from skysim.voice import cached_transcriber, decode_wav
from skysim.voice.local_whisper import DECODE_OPTIONS, PAD_S, planner_understands
from skysim.voice.repair import planner_repairer
from skysim.voice.sphinx import condition, padded
from skysim.voice.synth import add_noise, speak
from skysim.voice.wav import resample
from skysim.voice.whisper_nbest import Decoded, Hypothesis, hypotheses, repaired

BASE = replace(Config(), voice=replace(Config().voice, transcriber="whisper",
                                       whisper_model="base", n_best=8))
UNDERSTANDS = planner_understands(Config())


def _decoded(spoken: str, voice: str = "en-gb", wpm: int = 175,
             snr: float | None = None) -> Decoded:
    """Whisper base's n best of ``spoken``, with its judge for that audio."""
    transcriber = cached_transcriber(BASE)
    audio, rate = decode_wav(add_noise(speak(spoken, voice, wpm), snr))
    pcm = np.clip(padded(condition(resample(audio, rate)), PAD_S), -1, 1).astype(np.float32)
    with transcriber._lock:
        return hypotheses(transcriber._model, pcm, "en", transcriber.prompt, 8, DECODE_OPTIONS)


def _judge(decoded: Decoded, texts: list[str]) -> dict[str, float]:
    with cached_transcriber(BASE)._lock:
        return {s.text: s.confidence(decoded.no_speech_prob) for s in decoded.judge(texts)}


def test_the_judge_prefers_what_was_said_to_another_shape_or_a_shorter_text():
    decoded = _decoded("form a circle of radius two meters")
    with cached_transcriber(BASE)._lock:
        said, other, short = decoded.judge(["Form a circle of radius 2 meters.",
                                            "Form a sphere of radius 2 meters.",
                                            "Form a circle."])
    assert said.logprob > other.logprob + 5 and said.logprob > short.logprob + 2
    assert said.confidence(decoded.no_speech_prob) >= 0.5
    assert other.confidence(decoded.no_speech_prob) == 0.0  # "sphere" is not what it heard
    assert said.text.endswith(".") and said.tokens > short.tokens


def _repair(decoded: Decoded, written: str) -> Hypothesis | None:
    forced = Decoded([Hypothesis("", 0.0, written)], decoded.no_speech_prob, decoded.judge)
    with cached_transcriber(BASE)._lock:
        return repaired(forced, planner_repairer().candidates,
                        UNDERSTANDS, 0.5)


def test_a_repair_the_audio_supports_is_taken():
    fixed = _repair(_decoded("arrange into a five by six grid at two meters height", "en-us+m3",
                             180), "Ranging to a 5 by 6 grid at 2 meters height.")
    assert fixed is not None and fixed.text.startswith("arrange into a five by six grid"), fixed
    assert fixed.confidence >= 0.5


@pytest.mark.parametrize("spoken", ["hold position", "take off", "form a star"])
def test_a_repair_the_audio_does_not_support_is_refused(spoken):
    # "Blend." repairs to "Land.", which the planner flies: only the audio can say no
    assert "Land." in planner_repairer().candidates("Blend.")
    assert _repair(_decoded(spoken), "Blend.") is None


def test_the_transcriber_repairs_what_the_planner_refused():
    audio, rate = decode_wav(speak("arrange into a five by six grid at two meters height",
                                   "en-us+m3", 180))
    unrepaired = replace(BASE, voice=replace(BASE.voice, repair=False))
    before = cached_transcriber(unrepaired).transcribe(audio, rate)
    after = cached_transcriber(BASE).transcribe(audio, rate)
    assert not UNDERSTANDS(before.text), before
    assert UNDERSTANDS(after.text) and after.confidence >= 0.5, after
    assert "five by six grid" in after.text


@pytest.mark.parametrize("spoken", ["do not land", "where did you land", "land in five minutes"])
def test_a_spoken_refusal_stays_refused_with_repair(spoken):
    heard = cached_transcriber(BASE).transcribe(*decode_wav(speak(spoken, "en-us+m3", 180)))
    assert not (heard.confidence >= 0.5 and UNDERSTANDS(heard.text)), heard


def test_contradiction_is_the_beams_share_on_other_flyable_plans():
    from skysim.voice.whisper_nbest import contradiction

    plans = {"form a sphere": "sphere", "form a square": "square", "form a sphere now": "sphere"}
    found = [Hypothesis("form a sphere", 0.9, logprob=np.log(0.5)),
             Hypothesis("form a square", 0.9, logprob=np.log(0.3)),
             Hypothesis("form a sphere now", 0.9, logprob=np.log(0.1)),
             Hypothesis("form a spear", 0.9, logprob=np.log(0.1))]  # refused: not counted
    share = contradiction(found, "form a sphere", plans.get, lambda a, b: a == b)
    assert share == pytest.approx(0.3)
    assert contradiction(found, "form a spear", plans.get, lambda a, b: a == b) == 0.0
    nan = [Hypothesis("form a sphere", 0.9, logprob=float("nan")), *found[1:]]
    assert contradiction(nan, "form a sphere", plans.get, lambda a, b: a == b) == 1.0


@pytest.mark.parametrize("weight", [-1.0, float("nan"), 11.0])
def test_a_bad_ambiguity_weight_is_a_config_error(weight):
    from skysim.errors import ConfigError

    with pytest.raises(ConfigError, match="voice.ambiguity_weight"):
        replace(Config().voice, ambiguity_weight=weight).validate()

