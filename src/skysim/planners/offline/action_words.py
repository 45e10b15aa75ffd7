"""The words that ask for each relative action, marked used once the action is chosen."""

from __future__ import annotations

from skysim.planners.offline import lexicon as lx
from skysim.planners.offline.quantities import Scan

VERB_GROUPS = {"takeoff": {"takeoff", "climb"}, "land": {"land", "descend", "move"},
                "home": {"home", "move"}, "mirror": {"mirror", "swap", "move"},
                "move": {"move", "climb", "descend"}, "climb": {"move", "climb"},
                "descend": {"move", "descend"}, "hold": {"hold"}, "rotate": {"rotate"},
                "scale": {"scale", "move"}, "swap": {"swap", "move"}, "converge": {"converge",
                "move"}}


_ABOUT_CENTRE = ("about its centroid", "around its centroid", "about its centre",
                 "about its center", "around its centre", "around its center",
                 "about the centroid", "around the centroid", "about the centre of the formation",
                 "about the formation's centre", "about the centre", "about the center",
                 "around the centre", "around the center", "about the middle",
                 "around the middle")
_ACTION_WORDS = {
    "swap": ("opposite number", "across the centre", "across the center", "across the middle",
             "opposite", "across", "directly", "partner", "counterpart", "whoever",
             "through the middle", "through the centre", "through the center", "middle",
             "other side", "far side", "opposite side"),
    "converge": ("point", "spot", "single", "one", "together", "centre", "center", "same",
                 "middle", "common"),
    "rotate": ("around", "round", "about face", *_ABOUT_CENTRE),
    "scale": ("times", "the size", "size", "as big", "as large", "factor", "by a factor",
              *_ABOUT_CENTRE),
    "mirror": _ABOUT_CENTRE,
}


def use_action_words(scan: Scan, action: str) -> None:
    """Mark the verbs and cue words that asked for ``action`` (and its kin) as used."""
    group = VERB_GROUPS.get(action, {action})
    scan.use(*(i for i, t in enumerate(scan.tokens)
               if t.value is None and lx.ACTION_VERBS.get(t.text) in group))
    for phrase, named in lx.ACTION_PHRASES.items():
        if named in group:
            scan.use_phrase(phrase)
    for phrase in _ACTION_WORDS.get(action, ()):
        scan.use_phrase(phrase)
    if action == "scale":
        for phrase in (*lx.GROW_WORDS, *lx.SHRINK_WORDS, *lx.MULTIPLIER_WORDS):
            scan.use_phrase(phrase)
    if action in ("swap", "converge"):  # "the one opposite", "one point"
        scan.use(*(i for i, t in enumerate(scan.tokens) if t.value == 1 and (
            scan.word(i - 1) == "the" or scan.word(i + 1) in ("point", "spot", "place"))))
