"""Typed text <-> spoken words: numbers and abbreviations spelled out the way people say them
(for the recogniser's training sentences and the speech tests), and a transcript turned back
into the few forms the offline planner reads only as written ("three d" -> "3d").
"""

from __future__ import annotations

import re

from skysim.planners.offline.lexicon import SMALL_NUMBERS, TENS
from skysim.voice.pronounce import WRITTEN_ONLY

_ONES = {v: k for k, v in reversed(SMALL_NUMBERS.items())}
"""0..19 -> the planner's number word (the first listed: "zero", not "nought")."""
_TENS = {v // 10: k for k, v in TENS.items()}
_UNITS = {"m": "meters", "cm": "centimeters", "mm": "millimeters", "ft": "feet",
          "deg": "degrees", "°": "degrees", "%": "percent", "s": "seconds", "x": "by",
          "d": "d", "rad": "radians", "in": "inches", "yd": "yards"}
_NUMBER = re.compile(r"(?<![\w.])(-?\d+(?:\.\d+)?)(m|cm|mm|ft|deg|°|%|x|d|rad)?(?!\w|\.\d)",
                     re.IGNORECASE)
_SPOKEN = re.compile(r"[a-z']+(?: [a-z']+)*")
_JOINS = {"three d": "3d", "two d": "2d", "three dimensional": "3d", "three dee": "3d"}


def say_integer(n: int) -> str:
    """0..999999 -> words ("one hundred twenty three"); larger numbers digit by digit."""
    if n < 0:
        return "minus " + say_integer(-n)
    if n < 20:
        return _ONES[n]
    if n < 100:
        return _TENS[n // 10] + ("" if n % 10 == 0 else " " + _ONES[n % 10])
    if n < 1000:
        rest = n % 100
        return _ONES[n // 100] + " hundred" + ("" if rest == 0 else " " + say_integer(rest))
    if n < 1_000_000:
        rest = n % 1000
        return say_integer(n // 1000) + " thousand" + ("" if rest == 0 else " "
                                                       + say_integer(rest))
    return " ".join(_ONES[int(d)] for d in str(n))


def say_number(text: str) -> str:
    """A decimal numeral ("2", "-1.25") -> words ("two", "minus one point two five")."""
    sign, text = ("minus ", text[1:]) if text.startswith("-") else ("", text)
    whole, _, frac = text.partition(".")
    words = say_integer(int(whole))
    if frac:
        words += " point " + " ".join(_ONES[int(d)] for d in frac)
    return sign + words


def spell_out(command: str) -> str | None:
    """A typed command -> the words one would say, lower case; None if it has symbols that
    have no plain spoken form (coordinates in brackets, equations)."""
    text = command.lower().replace("×", "x")
    text = re.sub(r"(\d)\s*x\s*(\d)", r"\1 by \2", text)

    def number(match: re.Match[str]) -> str:
        unit = match.group(2)
        spoken = say_number(match.group(1))
        return spoken + (" " + _UNITS[unit.lower()] if unit else "")

    text = _NUMBER.sub(number, text)
    text = re.sub(r"[.,!?;:\"]", " ", text)
    words = [WRITTEN_ONLY.get(w) or w for w in text.split()
             if not (w in WRITTEN_ONLY and WRITTEN_ONLY[w] == "")]
    words = [_UNITS["m"] if w == "m" and i and words[i - 1] not in ("", "a") else w
             for i, w in enumerate(words)]
    sentence = " ".join(" ".join(words).split())
    return sentence if sentence and _SPOKEN.fullmatch(sentence) else None


def for_planner(transcript: str) -> str:
    """A transcript (lower-case words) -> the command given to the planner: spoken forms the
    planner reads only as written are joined ("form a three d cube" -> "form a 3d cube")."""
    text = f" {transcript} "
    for spoken, written in _JOINS.items():
        text = text.replace(f" {spoken} ", f" {written} ")
    return " ".join(text.split())
