"""Relative commands -> `RelativeSpec`: which action a command asks of the formation flying
now, and its reading (``motion``, ``resize``, ``phases``).

Directions are world-frame (forward +X, back -X, left +Y, right -Y, up +Z, down -Z);
distances m, angles degrees (counter-clockwise seen from above is positive).
"""

from __future__ import annotations

from skysim.planners.offline import lexicon as lx
from skysim.planners.offline.action_words import use_action_words
from skysim.planners.offline.motion import convergence, directions, movement, rotation
from skysim.planners.offline.phases import PHASES
from skysim.planners.offline.quantities import Scan
from skysim.planners.offline.ranges import HEIGHT_WORDS, find_range
from skysim.planners.offline.relative_spec import RelativeSpec
from skysim.planners.offline.resize import MEASURES, scaling

__all__ = ["ACTION_PRIORITY", "RelativeSpec", "find_action", "parse_relative",
           "use_action_words"]

ACTION_PRIORITY = ("mirror", "swap", "converge", "land", "takeoff", "home", "rotate", "scale",
                   "climb", "descend", "move", "hold")
_SIZE_CUES = ("times", "the size", "as big", "as large", "size", "its size")
_FACING_WORDS = {"facing", "face", "faces", "towards", "toward", "pointing", "the"}


def find_action(scan: Scan) -> str | None:
    """The relative action a command asks for (highest in ``ACTION_PRIORITY``), or None."""
    inside = {i for q in scan.quantities for i in range(q.start, q.end)}
    found = {lx.ACTION_VERBS[t.text] for i, t in enumerate(scan.tokens)
             if t.text in lx.ACTION_VERBS and i not in inside}
    found |= {action for phrase, action in lx.ACTION_PHRASES.items() if scan.has(phrase)}
    if any(t.value == 1 and scan.word(i + 1) in ("point", "spot")
           for i, t in enumerate(scan.tokens)):
        found.add("converge")
    if any(q.dim == "turn" for q in scan.quantities):
        found.add("rotate")
    if any(q.bare and any(scan.matches(q.end, c) for c in _SIZE_CUES) for q in scan.quantities):
        found.add("scale")
    action = next((a for a in ACTION_PRIORITY if a in found), None)
    if action in (None, "scale", "move", "hold", "climb") and scan.words() & HEIGHT_WORDS and \
            find_range(scan) is not None:
        return "heights"  # "stagger the heights from 1 m to 3 m"
    if action == "swap" and {"left", "right"} <= scan.words():
        return "mirror"  # "swap sides, left to right"
    if action is None and scan.quantities and scan.words() & set(MEASURES) and not (
            scan.words() & set(lx.COUNT_NOUNS)):
        return "scale"  # "radius 3.5" said of the formation flying now
    if action is None and scan.words() & {"alt", "altitude", "height", "elevation"} and any(
            q.dim == "length" for q in scan.quantities) and not scan.words() & set(
            lx.SHAPE_WORDS):
        return "move"  # "alt 6 ft": a new altitude
    if action is None and any(scan.quantities) and any(
            scan.word(i - 1) not in _FACING_WORDS for i, _ in directions(scan)):
        return "move"  # "left 2 m", "up 1 m"
    if action == "move" and not directions(scan) and any(w in MEASURES for w in scan.words()):
        return "scale"  # "set the spacing to 2 m"
    for phrase in ("same height", "same altitude", "keep the height", "keep the altitude"):
        scan.use_phrase(phrase)  # a resize keeps the height anyway
    heights = {"altitude", "height", "elevation"}
    if action == "scale" and scan.words() & heights and not (
            scan.words() & (set(MEASURES) - heights)) and not scan.has("same height"):
        # "increase the altitude by 1 m" is a climb, not a resize
        return "descend" if any(scan.has(w) for w in lx.SHRINK_WORDS) else "climb"
    return action


def parse_relative(scan: Scan, action: str, notes: list[str]) -> RelativeSpec:
    """The `RelativeSpec` for ``action``; appends assumptions to ``notes``."""
    use_action_words(scan, action)
    if action == "heights":
        found = find_range(scan)
        assert found is not None
        scan.use(*found.tokens)
        for word in (*HEIGHT_WORDS, "out", "different", "evenly", "drones", "them", "keep",
                     "xy", "x and y", "where they are", "your spots", "spots", "but"):
            scan.use_phrase(word)
        return RelativeSpec("heights", altitude=found.low, target=found.high)
    if action in PHASES:
        return PHASES[action](scan, notes)
    if action in ("move", "climb", "descend", "hold"):
        return movement(scan, action, notes)
    if action == "rotate":
        return rotation(scan, notes)
    if action == "scale":
        return scaling(scan, notes)
    if action == "swap":
        if not (scan.has("opposite") or scan.has("across")):
            notes.append("swapping each drone with the one directly opposite it")
        return RelativeSpec("swap")
    return convergence(scan, notes)
