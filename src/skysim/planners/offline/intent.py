"""Is this an order to fly now? Negations, conditions and questions never move a drone.

Runs on a `Scan` before anything is read as geometry:

- a negation or prohibition ("don't", "never", "no", "must not") names a motion that must
  *not* happen, so flying what is left would do the opposite of what was said;
- a condition or deferral ("if", "unless", "when", "until", "wait", "after") asks for
  motion later, under a test SkySim cannot make;
- a question about state ("where are you?", "are you ready?") asks for an answer.

All three raise `NotFlown` (a `CommandNotUnderstood`): the swarm keeps its last goals.
"stop ...ing", "cancel ...", "abort" are orders to halt: `halt_span` gives the words of
such an order so the parser can read it as "hold position".
A polite request ("can you form a circle?", "could you please land") is an order, not a
question.
"""

from __future__ import annotations

import re

from skysim.errors import NotFlown
from skysim.planners.offline import lexicon as lx
from skysim.planners.offline.quantities import Scan

NEGATIONS = frozenset({
    "not", "never", "no", "none", "nothing", "nobody", "neither", "nor", "dont", "doesnt",
    "didnt", "cant", "cannot", "wont", "shouldnt", "mustnt", "neednt", "isnt", "arent",
    "wouldnt", "couldnt", "shant", "avoid", "refrain", "forbid", "forbidden", "prohibit",
    "prohibited", "without", "nope", "nah",
})
KEPT_PHRASES = ("without changing x or y", "without changing x and y",
                "without changing their x or y", "without changing their x and y",
                "without changing x y", "without moving sideways", "without moving left or right",
                "without changing the shape", "without changing the formation")
"""Phrases with "without" that say what stays the same, not what must not happen."""
_AS_WRITTEN = re.compile(r"\b(?:\w+n['’]t|dont|doesnt|cannot|not|never|no|none|nothing|"
                         r"without|avoid|refrain|forbid\w*|prohibit\w*)\b", re.IGNORECASE)
"""The negation as the user wrote it ("don't", not the parser's "not")."""
CONDITIONS = frozenset({
    "if", "unless", "when", "whenever", "until", "till", "til", "wait", "waiting", "after",
    "before", "while", "whilst", "provided", "providing", "assuming", "otherwise", "later",
    "tomorrow", "tonight", "eventually", "soon", "maybe", "perhaps", "might", "lest",
    "whether",
})
CONDITION_PHRASES = ("as soon as", "in case", "in a minute", "in a moment", "in a second",
                     "in a bit", "on my mark", "on my signal", "on my command", "once you")
QUESTION_WORDS = frozenset({"where", "what", "how", "why", "which", "who", "whose", "whom"})
AUXILIARIES = frozenset({"are", "is", "am", "was", "were", "do", "does", "did", "have",
                         "has", "had"})
MODALS = frozenset({"can", "could", "would", "will", "shall", "may"})
SUBJECTS = frozenset({"you", "we", "they", "it", "everyone", "everybody", "all", "any",
                      "anyone", "anybody", "there", "i", "u", "ya", "y'all", "your", "my",
                      "the", "drones", "swarm", "someone"})
HALT_VERBS = frozenset({"stop", "cancel", "abort", "quit", "cease", "halt"})
_HALT_OBJECTS = frozenset({"that", "it", "this", "everything", "all", "last", "previous",
                           "current", "command", "order", "mission", "manoeuvre",
                           "maneuver", "motion", "movement", "flight", "plan", "the"})
_ADDRESSEES = frozenset({"you", "we", "u", "ya", "everyone", "everybody", "all", "the"})
_GREETINGS = frozenset({"hi", "hey", "hello", "there", "ok", "okay", "so", "guys", "team",
                        "drones", "now", "right", "alright", ",", "!", ".", "please", "folks"})
_POLITE = frozenset({"please", "kindly", "now", "just", "lot", "all", "guys", "drones",
                     "folks", "two", "both", "everyone", "then"})
_ORDER_VERBS = frozenset({*lx.FORM_VERBS, *lx.ACTION_VERBS, "land", "take", "return",
                          "back", "spread", "mirror", "flip", "do", "give", "spell", "line",
                          "come", "lift", "put", "bring", "stand", "draw"})


def check_intent(scan: Scan) -> None:
    """Raise `NotFlown` unless ``scan`` is an order; marks a polite request's words used."""
    polite = _polite_request(scan)
    question = None if polite else _question_word(scan)
    if question is not None:
        said = " ".join(scan.text.split())
        said = said if len(said) <= 80 else said[:77] + "..."
        raise NotFlown(f"'{said}' is a question, not a command: nothing is flown",
                       "question", question)
    for phrase in KEPT_PHRASES:  # "without changing x or y" keeps something; it forbids nothing
        scan.use_phrase(phrase)
    negation = next((t.text for i, t in enumerate(scan.tokens)
                     if t.text in NEGATIONS and i not in scan.used), None)
    if negation is not None:
        said = _AS_WRITTEN.search(scan.text)
        word = said.group(0).lower() if said else negation
        raise NotFlown(f"not flown: '{word}' forbids or negates the motion, so nothing "
                       "changes (to stop the swarm, say 'hold position')", "negation", negation)
    condition = _condition(scan)
    if condition is not None:
        raise NotFlown(f"not flown: '{condition}' makes it conditional or for later, and "
                       "SkySim flies a command only when it is given; nothing changes",
                       "condition", condition)


def _polite_request(scan: Scan) -> bool:
    """"can you form ...", "could you please land ...": the modal and subject are used."""
    start = 0
    while scan.word(start) in _GREETINGS:
        start += 1
    if scan.word(start) not in MODALS or scan.word(start + 1) not in _ADDRESSEES:
        return False
    j = start + 2
    while scan.word(j) in _POLITE:
        j += 1
    if scan.word(j) not in _ORDER_VERBS:
        return False
    scan.use_span(start, j)
    scan.use(*(i for i, t in enumerate(scan.tokens) if t.text == "?"))
    return True


def _question_word(scan: Scan) -> str | None:
    first, second = scan.word(0), scan.word(1)
    if first in QUESTION_WORDS:
        return first
    if (first in AUXILIARIES or first in MODALS) and second in SUBJECTS:
        return first
    if any(t.text == "?" for t in scan.tokens):
        return "?"
    return None


def _condition(scan: Scan) -> str | None:
    for phrase in CONDITION_PHRASES:
        if scan.has(phrase):
            return phrase
    for i, tok in enumerate(scan.tokens):
        if tok.text in CONDITIONS and not (tok.text == "after" and scan.word(i + 1) == "that"):
            return tok.text
    if scan.word(0) == "once":
        return "once"
    return None


def halt_span(scan: Scan) -> list[int] | None:
    """Tokens of "stop climbing", "cancel that", "abort the landing"; None if no halt."""
    for i, tok in enumerate(scan.tokens):
        if tok.text not in HALT_VERBS:
            continue
        span = [i]
        j = i + 1
        while scan.word(j) in _HALT_OBJECTS or scan.word(j).endswith("ing"):
            span.append(j)
            j += 1
        return span
    return None
