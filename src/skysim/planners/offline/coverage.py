"""Every word accounted for: a plan is returned only when no meaningful word was left over.

Each reader marks the tokens it used on the `Scan` (``scan.use...``). What is left must be
known filler: politeness, articles, glue words, names for the swarm ("please", "all
drones", "the", "guys", "now"). Anything else (a number, unit, direction, plane, shape,
adjective, adverb, unknown word) carries meaning the plan does not reflect, so the planner
refuses and names it: ``understood a circle of radius 2 m, but not "y z plane"``.
"""

from __future__ import annotations

from skysim.errors import CommandNotUnderstood
from skysim.planners.offline.quantities import Scan

FILLER_WORDS = frozenset({
    # politeness and address
    "please", "pls", "plz", "kindly", "thanks", "thank", "cheers", "ok", "okay", "hey", "hi",
    "hello", "alright", "so", "now", "just", "go", "ahead", "guys", "folks",
    "team", "everyone", "everybody", "people", "lads", "yall",
    # the swarm itself
    "all", "drones", "drone", "uavs", "uav", "quadcopters", "quadrotors", "copters",
    "agents", "swarm", "fleet", "group", "squad", "crazyflies", "units", "robots", "of",
    "you", "your", "yourselves", "yourself", "we", "us", "let", "i", "want", "would",
    "like", "need", "can", "could", "will", "shall", "must", "have", "has", "to",
    # glue
    "a", "an", "the", "and", "with", "in", "on", "at", "by", "for", "from", "into", "onto",
    "as", "is", "are", "am", "be", "been", "being", "it", "its", "their", "them", "they",
    "this", "that", "these", "those", "there", "here", "then", "which", "each", "every",
    "other", "some", "total", "overall", "command", "commanding", "order", "ordering",
    "instruct", "tell", "ask", "asking", "request", "requesting", "first", "ready",
    "neighbours", "neighbors", "neighbour", "neighbor", "another", "whoever",
    "give", "thing", "things", "lot", "immediately", "capital", "air", "whose", "much",
    "gently", "carefully", "smoothly", "safely", "neighbouring", "neighboring", "adjacent",
    "consecutive", "successive", "inter", "our", "class", "watch", "search", "everything",
    "survey", "field",
    "single", "about", "around",
    "roughly", "approximately",
    "approx", "exactly", "precisely", "nicely", "neatly", "also", "too", "again", "same",
    "formation", "formations", "shape", "pattern", "configuration", "arrangement", "layout",
    "figure", "positions", "position", "places", "place", "spots", "spot", "further", "more",
    "farther", "extra", "whole", "entire", "along", "toward", "towards",
    "do", "make", "get", "form", "create", "build", "arrange", "organize", "organise",
    "assume", "become",
    # punctuation
    ",", ".", "!", ";", ":", "'", '"', "(", ")", "[", "]", "-", "~", "=", "&", "/", "?",
})
"""Words that never change what is flown, wherever they stand."""


FILLER_PHRASES = ("give me", "show me", "for me", "let me see", "right now", "at once",
                  "right where", "right here", "right there", "straight up", "straight down",
                  "form up", "around its edge", "around the edge", "round the edge",
                  "at least", "out into", "at their current x , y", "at their current x and y",
                  "at their current positions", "at their current position",
                  "right away", "straight away", "in the air", "all right")
"""Phrases that say nothing about the flight, though a word of them may elsewhere."""


def unused_spans(scan: Scan) -> list[str]:
    """Runs of consecutive meaningful tokens the parse did not use, as text."""
    for phrase in FILLER_PHRASES:
        scan.use_phrase(phrase)
    spans: list[list[str]] = []
    last = -2
    for i, tok in enumerate(scan.tokens):
        if i in scan.used or (tok.text in FILLER_WORDS and tok.value is None):
            continue
        word = f"{tok.value:g}" if tok.value is not None else tok.text
        if i == last + 1 and spans:
            spans[-1].append(word)
        else:
            spans.append([word])
        last = i
    return [" ".join(span) for span in spans]


_DANGLING = {"by", "to", "at", "of", "from", "with", "and", "than", "into", "until", "about"}


def check_coverage(scan: Scan, understood: str) -> None:
    """Raise `CommandNotUnderstood` naming what was left over; ``understood`` reads back.

    A command that stops on a word waiting for more ("shrink by", "climb to") is cut off."""
    words = [i for i, t in enumerate(scan.tokens) if t.text not in ",.!;:?'\")]"]
    if words and scan.word(words[-1]) in _DANGLING and words[-1] not in scan.used:
        raise CommandNotUnderstood(f"understood {understood}, but the command stops at "
                                   f"'{scan.word(words[-1])}': it seems cut off")
    left = unused_spans(scan)
    if not left:
        return
    said = ", ".join(f'"{span}"' for span in left[:4])
    error = CommandNotUnderstood(f"understood {understood}, but not {said}: nothing is flown "
                                 "until every word is understood (rephrase or leave it out)")
    error.unused = tuple(left)
    raise error
