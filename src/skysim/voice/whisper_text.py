"""Whisper's written text -> the planner's spoken words, and its scores -> a confidence.

Whisper writes what it hears as prose: "Form a circle of radius 3m at a height of 2.5
meters." `normalise` turns that into the same lower-case spoken words pocketsphinx gives
("form a circle of radius three meters at a height of two point five meters"), through
`skysim.voice.spoken.spell_out`, so one word error rate, one "did you mean" and one planner
path serve both. A trailing question mark is kept: the planner refuses questions, and
Whisper hears a question's rising tone.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence

from skysim.voice.spoken import spell_out

PROMPT = ("Form a circle of radius 3 meters at a height of 2 meters, centered at zero. "
          "Form a 5 by 6 grid, a sphere, a triangle.")
"""``initial_prompt``: the planner's own phrasing, shapes and units, as text Whisper has
"heard before" the command (held-out accuracy 10-48 % without it, 43-62 % with it). No
short whole command in it: with "a 3D cube. Rotate 90 degrees." in the prompt, "form a
christmas tree" came out as "form a three d cube" and "rotate ninety degrees clockwise" as
"rotate ninety degrees", both flown. Measured in ``docs/voice.md``."""
BASE_PROMPT = ("All drones form a circle of radius 3 meters at a height of 2 meters, centered "
               "at zero. Form a 5 by 6 grid, a sphere with a radius of 2 meters, a hexagon, a "
               "triangle. Drones converge, move forward, rotate clockwise.")
"""The prompt for Whisper base: `PROMPT` with the planner words base mishears without them
("all drones" -> "all loans", "hexagon" -> "hex and a", "converge" -> "can merge"). Chosen on
the tuned voices, clean, with ``n_best = 5``: 78.6 % -> 90.5 % right, none flown wrong."""
PROMPTS = {"tiny.en": PROMPT, "base": BASE_PROMPT}
LOGPROB_SURE = -0.3
"""Mean token log-probability (nats) at and above which a segment counts fully sure."""
LOGPROB_LOST = -1.0
"""... and at and below which it counts not at all (Whisper's own "failed" threshold)."""
MAX_COMPRESSION = 2.4
"""A segment whose text gzips better than this is a loop ("a three by five a three by five
..."), Whisper's own threshold: confidence 0."""

_SYMBOLS = {"°": " degrees ", "%": " percent ", "×": "x", "&": " and ", "+": " plus "}
_HYPHEN = re.compile(r"(?<=[\w.])-(?=\w)")
_NOT_WORD = re.compile(r"(?<!\d)\.|\.(?!\d)|[^\w\s'.]")
_COMMA_NUMBER = re.compile(r"(?<=\d),(?=\d{3}\b)")


def normalise(text: str) -> str:
    """Whisper's "Climb 1.5 meters." -> "climb one point five meters"; "Form a 3-D cube"
    -> "form a three d cube" (`for_planner` joins it to "3d"); "" for no words."""
    question = text.strip().endswith("?")
    text = _COMMA_NUMBER.sub("", text.lower())
    for symbol, words in _SYMBOLS.items():
        text = text.replace(symbol, words)
    text = _HYPHEN.sub(" ", text)
    text = " ".join(_NOT_WORD.sub(" ", text).split())
    words = spell_out(text) or text
    return words + "?" if question and words else words


def confidence(segments: Sequence[tuple[float, float, float]]) -> float:
    """Segments' (avg_logprob, no_speech_prob, compression_ratio) -> 0..1; 0 for none.

    Each segment: its mean token log-probability mapped linearly from `LOGPROB_LOST` (0) to
    `LOGPROB_SURE` (1), times the probability that it is speech (1 - no_speech_prob). The
    utterance: its least sure segment (a command is one sentence; one lost part spoils it).
    A repeating segment (compression ratio above `MAX_COMPRESSION`) makes it 0.
    """
    scores = []
    for logprob, no_speech, ratio in segments:
        if not all(math.isfinite(v) for v in (logprob, no_speech, ratio)):
            return 0.0
        if ratio > MAX_COMPRESSION:
            return 0.0
        sure = (logprob - LOGPROB_LOST) / (LOGPROB_SURE - LOGPROB_LOST)
        scores.append(min(max(sure, 0.0), 1.0) * (1.0 - min(max(no_speech, 0.0), 1.0)))
    return float(min(scores)) if scores else 0.0
