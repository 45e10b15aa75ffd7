"""A second Whisper (tiny.en) asked when base is unsure or refused: `agree` on the plans, and
the two models on synthesized speech where base alone is wrong or refuses."""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest

from skysim.cli import main
from skysim.config import Config
from skysim.errors import ConfigError
from skysim.voice.judge import plan_goals, same_goals
from skysim.voice.local_whisper import planner_plans, second_transcriber
from skysim.voice.second_opinion import SURE_ENOUGH, Opinion, agree, needs_second
from skysim.voice.synth import add_noise, speak

PLANS = planner_plans(Config())


def _same(a, b) -> bool:
    return a[0] == b[0] and same_goals(a[1], b[1])


def _o(text: str, sure: float) -> Opinion:
    return Opinion(text, sure, PLANS(text))


def test_a_sure_flyable_first_opinion_needs_no_second():
    assert not needs_second(_o("form a star", SURE_ENOUGH))
    assert needs_second(_o("form a star", SURE_ENOUGH - 0.01))
    assert needs_second(_o("do not land", 1.0))  # refused by the planner


def test_two_flyable_opinions_on_other_plans_fly_neither():
    chosen = agree(_o("form a circle", 0.62), _o("form a star", 0.94), 0.5, _same)
    assert chosen.text == "form a circle" and chosen.confidence == pytest.approx(0.06)
    assert chosen.otherwise == "form a star"
    numbers = agree(_o("form a five by six grid at two meters height", 0.8),
                    _o("form a five by six grid at three meters height", 0.7), 0.5, _same)
    assert numbers.confidence < 0.5  # a number heard otherwise is a disagreement too


def test_an_agreeing_or_unsure_second_opinion_keeps_the_first():
    first = _o("form a sphere of radius two meters", 0.6)
    assert agree(first, _o("form a sphere at radius two meters", 0.9), 0.5, _same) == first
    assert agree(first, _o("form a square of radius two meters", 0.4), 0.5, _same) == first
    assert agree(first, _o("or must are", 0.9), 0.5, _same) == first


def test_a_refused_or_unsure_first_gives_way_to_a_flyable_second():
    second = _o("form a triangle around the center", 0.82)
    assert agree(_o("or match right under around the center", 0.93), second, 0.5,
                 _same) == second
    assert agree(_o("form a star", 0.48), _o("form a star", 0.92), 0.5, _same).confidence \
        == 0.92
    assert agree(_o("form a five", 0.49), _o("form a star", 0.7), 0.5, _same).text \
        == "form a star"  # a number the planner could not use may give way to a word


@pytest.mark.parametrize(("first", "second"), [
    ("do not land", "land"), ("can you land?", "land"), ("if it rains land", "land"),
    ("form a five by six grid at two meters", "form a five by six grid at three meters")])
def test_a_second_opinion_never_drops_the_first_ones_refusal_words(first, second):
    refused = Opinion(first, 0.9, None)  # as if the planner refused the first
    assert agree(refused, _o(second, 0.99), 0.5, _same) == refused


def test_the_second_model_is_built_only_where_it_can_differ():
    voice = replace(Config().voice, transcriber="whisper", whisper_model="base", n_best=8)
    assert second_transcriber(replace(Config(), voice=voice)).path.name != "base"
    for other in ({"second_opinion": ""}, {"second_opinion": "base"}, {"n_best": 1}):
        config = replace(Config(), voice=replace(voice, **other))
        assert second_transcriber(config) is None, other
    with pytest.raises(ConfigError, match="voice.second_opinion must be tiny.en, base or ''"):
        replace(voice, second_opinion="small").validate()


def _plan(tmp_path, capsys, spoken: str, voice: str, wpm: int, snr: float | None,
          *flags: str) -> tuple[int, dict | str]:
    wav = tmp_path / "command.wav"
    wav.write_bytes(add_noise(speak(spoken, voice, wpm), snr))
    code = main(["plan", "--audio", str(wav), "--transcriber", "whisper", "--whisper-model",
                 "base", "--n-best", "8", "--drones", "10", "--json", *flags])
    captured = capsys.readouterr()
    return code, json.loads(captured.out) if code == 0 else captured.err.strip()


def test_base_alone_flies_a_misheard_star_as_a_circle_and_the_second_opinion_stops_it(
        tmp_path, capsys):
    code, alone = _plan(tmp_path, capsys, "form a star", "en-us+f4", 150, 20.0,
                        "--second-opinion", "none")
    assert code == 0 and alone["transcript"] == "form a circle", alone  # flown wrong
    code, checked = _plan(tmp_path, capsys, "form a star", "en-us+f4", 150, 20.0)
    assert code == 3 and 'heard "form a circle" with confidence 0.0' in checked, checked
    assert checked.endswith('it was also heard as "form a star": speak again'), checked


def test_the_ground_station_offers_no_button_when_the_models_disagree():
    from skysim.voice import decode_wav
    from skysim.web.voice_worker import handle

    config = replace(Config(), voice=replace(Config().voice, transcriber="whisper",
                                             whisper_model="base", n_best=8))
    audio, rate = decode_wav(add_noise(speak("form a star", "en-us+f4", 150), 20.0))
    kind, heard = handle(("transcribe", config, (audio, rate)))
    assert kind == "ok" and heard["text"] == "form a circle", heard
    assert heard["confidence"] < 0.5 and heard["heard_otherwise"] == "form a star", heard
    assert heard["nearest"] is None  # no "did you mean: form a circle" button


def test_the_second_opinion_flies_a_sphere_base_refused(tmp_path, capsys):
    code, alone = _plan(tmp_path, capsys, "form a sphere of radius two meters", "en-us+m3",
                        180, 20.0, "--second-opinion", "none")
    assert code == 3, alone
    code, out = _plan(tmp_path, capsys, "form a sphere of radius two meters", "en-us+m3",
                      180, 20.0, "--second-opinion", "tiny.en")
    assert code == 0 and out["confidence"] >= 0.5, out
    typed = plan_goals("Form a sphere of radius 2 meters.", 10, Config())
    assert same_goals(np.asarray(out["goals"]), typed), out
