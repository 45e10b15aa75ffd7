"""Repair by sound: what it proposes, and the words it may never touch."""

from __future__ import annotations

import re

from hypothesis import given, settings
from hypothesis import strategies as st

from skysim.voice.repair import PROTECTED, planner_repairer
from skysim.voice.whisper_text import normalise

REPAIRER = planner_repairer()


def _texts(text: str) -> list[str]:
    return REPAIRER.candidates(text)


def test_a_misheard_word_is_repaired_to_the_planner_word_it_sounds_like():
    assert "Land." in _texts("Blend.")
    assert "Form a hexagon of the radius 3 meters." in _texts(
        "Form a hex under the radius 3 meters.") or "Form a hexagon under the radius 3 meters." \
        in _texts("Form a hex under the radius 3 meters.")
    assert any(t.startswith("All drones swap positions") for t in _texts(
        "All drones warp positions with the drone directly opposite to you."))


def test_words_the_planner_knows_are_left_alone():
    assert _texts("Form a circle of radius 3 meters at a height of 2 meters.") == []


def test_written_form_is_kept_around_a_repair():
    texts = _texts("Blend now.")
    assert all(t.endswith(".") for t in texts) and texts
    assert all(t[0].isupper() for t in _texts("Blend."))


def _numbers(text: str) -> list[str]:
    words = normalise(text).split()
    return [w for w in words if w in PROTECTED] + re.findall(r"\d+(?:\.\d+)?", text)


def test_numbers_negations_and_questions_are_never_touched():
    for text in ("Do not blend.", "Can you blend?", "Blend in 5 minutes.",
                 "Form a 5x6 great at 2 meters height.", "Wait then blend.",
                 "Don't blend.", "Never remain into a grid.", "Stop the blend."):
        for candidate in _texts(text):
            assert sorted(_numbers(candidate)) == sorted(_numbers(text)), (text, candidate)
            assert candidate.endswith("?") == text.endswith("?")


_WORDS = st.sampled_from(["blend", "not", "do", "five", "3", "2.5", "meters", "can", "you",
                          "remain", "into", "hex", "under", "the", "radius", "no", "wait",
                          "never", "stop", "form", "a", "warp", "if", "twelve", "hold",
                          "muscular", "plane", "or", "?", "don't", "half", "point"])


@settings(max_examples=200, deadline=None)
@given(st.lists(_WORDS, min_size=1, max_size=9))
def test_no_repair_adds_or_drops_a_protected_word_or_a_number(words):
    text = " ".join(words)
    for candidate in _texts(text):
        assert sorted(_numbers(candidate)) == sorted(_numbers(text)), (text, candidate)
        assert candidate.count("?") == text.count("?")
