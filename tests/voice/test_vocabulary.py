"""The recogniser's vocabulary and language model stay in sync with the offline planner."""

from __future__ import annotations

import math
from pathlib import Path

import pocketsphinx
import pytest

from skysim.planners.offline import lexicon
from skysim.voice import vocabulary
from skysim.voice.corpus import PAPER_COMMANDS, training_sentences
from skysim.voice.language_model import BOS, build_arpa
from skysim.voice.pronounce import PHONES, WRITTEN_ONLY
from skysim.voice.sphinx import model_files
from skysim.voice.spoken import for_planner, say_number, spell_out

CMUDICT = str(Path(pocketsphinx.get_model_path()) / "en-us" / "cmudict-en-us.dict")
MISSING_FROM_CMUDICT = {
    "anticlockwise", "astern", "centred", "centroid", "circumradius", "copters", "crazyflies",
    "cubical", "decagon", "dodecagon", "dodecahedron", "eastwards", "enneagon", "equilateral",
    "formation's", "gon", "hendecagon", "heptagon", "icosahedron", "leftwards", "manoeuvre",
    "nonagon", "northwards", "nought", "organise", "parallelogram", "pentagram",
    "quadcopters", "quadrotors", "radian", "radians", "radii", "rearward", "resize",
    "rhombus", "rightwards", "semicircle", "septagon", "southwards", "torus", "trapezoid",
    "widdershins", "xmas",
}
"""Spoken planner words the wheel's dictionary lacks (pronounced by pronounce.PHONES)."""


def _heard_words(tmp_path: Path) -> set[str]:
    lm, dic, missing = model_files(tmp_path, CMUDICT)
    assert missing == []
    return {line.split()[0].split("(")[0] for line in dic.read_text().splitlines()}


def test_every_planner_word_is_heard_or_written_only(tmp_path):
    heard = _heard_words(tmp_path)
    words = vocabulary.planner_words()
    assert {"circle", "sphere", "meters", "forward", "clockwise", "swap", "please"} <= words
    unheard = {w for w in words if w not in heard and w not in WRITTEN_ONLY}
    assert unheard == set(), f"planner words the recogniser cannot hear: {sorted(unheard)}"
    for word, cover in WRITTEN_ONLY.items():
        assert set(cover.split()) <= heard, f"{word!r} is covered by {cover!r}, not heard"


def test_missing_pronunciations_are_listed():
    base = vocabulary.base_dictionary(CMUDICT)
    spoken = {w for w in vocabulary.planner_words() if w not in WRITTEN_ONLY}
    missing = {w for w in spoken if w not in base}
    assert missing - set(PHONES) == set(), "planner words with no pronunciation"
    assert missing >= MISSING_FROM_CMUDICT
    assert not any(w in base for w in PHONES), "PHONES repeats a dictionary word"
    phones = {p for line in Path(CMUDICT).read_text().splitlines() for p in line.split()[1:]}
    for word, pron in PHONES.items():
        assert set(pron.split()) <= phones, f"{word}: unknown phone in {pron!r}"


def test_a_new_planner_word_is_heard_at_once(tmp_path, monkeypatch):
    monkeypatch.setitem(lexicon.SHAPE_WORDS, "lozenge", "polygon")
    vocabulary.planner_words.cache_clear()
    try:
        assert "lozenge" in _heard_words(tmp_path)
        monkeypatch.setitem(lexicon.SHAPE_WORDS, "zzyzxq", "polygon")
        vocabulary.planner_words.cache_clear()
        _, _, missing = model_files(tmp_path, CMUDICT)
        assert missing == ["zzyzxq"]  # no pronunciation: reported, and this test would fail
    finally:
        monkeypatch.undo()
        vocabulary.planner_words.cache_clear()


def test_language_model_is_normalised():
    sentences = ["form a circle", "form a sphere", "form a circle of radius two", "land"]
    arpa = build_arpa(sentences, {"cube", "circle", "sphere"})
    tables = _parse_arpa(arpa)
    vocab = [g[0] for g in tables[0] if g[0] != BOS]
    for history in [("form",), ("a",), (BOS, "form"), ("form", "a"), ("cube",)]:
        total = sum(10 ** _logprob(tables, (*history, w)) for w in vocab)
        assert total == pytest.approx(1.0, abs=1e-3), history


def test_training_sentences_are_spoken_words():
    sentences = training_sentences()
    assert len(sentences) > 3000
    assert spell_out(PAPER_COMMANDS[4]) in sentences  # the 5x6 grid, spelled out
    assert all(s == s.lower() and not any(c.isdigit() for c in s) for s in sentences)


def test_numbers_and_forms_the_planner_reads():
    assert spell_out("Form a 5x6 grid at a height of 2 meters.") == \
        "form a five by six grid at a height of two meters"
    assert spell_out("rotate 90° cw, climb 2.5 m") == \
        "rotate ninety degrees clockwise climb two point five meters"
    assert say_number("-0.25") == "minus zero point two five"
    assert spell_out("move to (1, 2, 3)") is None
    assert for_planner("form a three d cube") == "form a 3d cube"


def _parse_arpa(text: str) -> list[dict[tuple[str, ...], tuple[float, float]]]:
    tables: list[dict] = []
    for line in text.splitlines():
        if line.endswith("-grams:"):
            tables.append({})
        elif tables and line and not line.startswith("\\"):
            parts = line.split()
            k = len(tables)
            backoff = float(parts[k + 1]) if len(parts) > k + 1 else 0.0
            tables[-1][tuple(parts[1:k + 1])] = (float(parts[0]), backoff)
    return tables


def _logprob(tables, gram) -> float:
    k = len(gram) - 1
    if gram in tables[k]:
        return tables[k][gram][0]
    backoff = tables[k - 1].get(gram[:-1], (0.0, 0.0))[1]
    return backoff + _logprob(tables, gram[1:])


def test_confidence_is_a_probability():
    from skysim.voice.sphinx import confidence

    assert confidence([]) == 0.0
    assert confidence([1.0, 1.0]) == 1.0
    assert confidence([0.25, 1.0]) == pytest.approx(0.5)
    assert 0.0 < confidence([0.0]) < 1e-5 and not math.isnan(confidence([2.0]))
