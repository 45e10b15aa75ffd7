"""Commands of several steps: "take off to 1 m, then form a circle, then land".

``split_steps(text)`` cuts a command where a sequence word ("then", "after that",
"followed by", "next", "finally", ";") or an "and" before a new order verb ("... and land")
starts another step. Each piece is then planned on its own, from the goals of the one
before it. "move 1 m left and 2 m up" stays one step: "and" is followed by a number.
"""

from __future__ import annotations

import re

from skysim.errors import CommandNotUnderstood
from skysim.planners.offline import lexicon as lx
from skysim.planners.offline.coverage import FILLER_WORDS

MAX_STEPS = 12
"""Longer sequences are refused (use a scenario file)."""

_ORDER_VERBS = (
    "form", "make", "arrange", "create", "build", "land", "take off", "line up", "return",
    "come back", "go back", "go home", "move", "fly", "go", "shift", "climb", "ascend",
    "descend", "rise", "drop", "rotate", "turn", "spin", "scale", "expand", "grow", "shrink",
    "swap", "converge", "gather", "hover", "hold", "stay", "mirror", "flip", "spread",
    "back up", "lift off", "touch down", "rise", "increase", "decrease", "set", "switch",
    "change", "trade", "exchange", "get into", "assemble", "regroup", "shift",
    "orbit", "breathe", "pulse", "wave",
)
_VERBS = "|".join(sorted({re.escape(v).replace(r"\ ", r"\s+")
                          for v in (*_ORDER_VERBS, *lx.ACTION_VERBS) if v != "keep"},
                         key=len, reverse=True))
"""Verbs that start a new step after "and" or a comma ("keep 2 m between" qualifies one)."""
_STRONG = re.compile(
    r"\s*(?:[,;]\s*)?(?:\band\s+)?\b(?:then|afterwards|after\s+that|followed\s+by|"
    r"next|finally|and\s+finally|lastly)\b\s*,?\s*|\s*;\s*", re.IGNORECASE)
"""Separators that always start a step: "then", "after that", ";"."""
_SENTENCE = re.compile(r"(?<=[.!])\s+(?=[a-z])", re.IGNORECASE)
_WEAK = re.compile(rf"(?<!grow)(?<!expand)(?<!shrink)(?<!contract)"
                   rf"\s*,?\s+and\s+(?=(?:{_VERBS})\b)|\s*,\s*(?=(?:{_VERBS})\b)",
                   re.IGNORECASE)
"""Separators that start a step only when both sides are orders: "..., and land" (not
"grow and shrink": one breathing motion)."""
_POLITE = re.compile(r"^\W*(?:(?:hi|hey|hello|ok|okay|so|guys)\W+)*(?:can|could|would|will)\s+"
                     r"(?:you|we|everyone|everybody|all)\b", re.IGNORECASE)
_LEADING = re.compile(r"^\s*(?:first(?:ly)?|to\s+start|start\s+by)\b[\s,]*", re.IGNORECASE)
_KNOWN = re.compile(rf"\b(?:{_VERBS}|{'|'.join(sorted(lx.SHAPE_WORDS, key=len, reverse=True))}|"
                    rf"{'|'.join(lx.DIRECTIONS)}|{'|'.join(lx.ACTION_VERBS)})\b", re.IGNORECASE)


def _orders(piece: str) -> bool:
    """True when ``piece`` names an action, a shape or a direction (it can be a step)."""
    return bool(_KNOWN.search(piece))


def split_steps(text: str) -> list[str]:
    """The steps of ``text`` in order (one element for a single command)."""
    steps = []
    for part in _STRONG.split(_join_sentences(text)):
        part = _LEADING.sub("", part).strip(" ,.")
        if part:
            steps += _split_weak(part)
    if len(steps) > 1 and _POLITE.match(text):  # "could you ..., and then ..., please?"
        steps = [step.rstrip(" ?") for step in steps]
    if len(steps) > MAX_STEPS:
        raise CommandNotUnderstood(f"{len(steps)} steps in one command; the limit is "
                                   f"{MAX_STEPS} (use a scenario file for longer sequences)")
    return steps or [text]


def _join_sentences(text: str) -> str:
    """Sentences joined with "; " when each is an order, else with ", " to the one before:
    "Make a circle. The radius is 1.5 m." is one step."""
    out = ""
    for sentence in _SENTENCE.split(text):
        sentence = sentence.strip().rstrip(".!")
        if out and sentence:
            out += "; " if _orders(sentence) else ", "
        out += sentence
    return out


def _split_weak(part: str) -> list[str]:
    """``part`` cut at "and <verb>" / ", <verb>" where the piece before is an order too;
    "okay guys, line up" and "at 2 m, form a circle" stay whole."""
    steps: list[str] = []
    carry = ""
    for piece in (p.strip(" ,.") for p in _WEAK.split(part)):
        if not piece:
            continue
        words = re.findall(r"[a-z']+", piece.lower())
        if all(w in FILLER_WORDS for w in words) or not _orders(piece):
            carry += piece + ", "
            continue
        steps.append(carry + piece)
        carry = ""
    if carry and steps:
        steps[-1] += ", " + carry.rstrip(", ")
    elif carry:
        steps.append(carry.rstrip(", "))
    return steps
