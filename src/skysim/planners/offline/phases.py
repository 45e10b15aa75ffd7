"""Flight phases and mirror images: land, take off, return home, mirror."""

from __future__ import annotations

from skysim.errors import CommandNotUnderstood
from skysim.planners.offline.action_words import use_action_words
from skysim.planners.offline.quantities import Scan
from skysim.planners.offline.relative_spec import RelativeSpec, length_m

DEFAULT_TAKEOFF_M = 1.0
"""Take-off height when none is said, m (the paper's hover height)."""


def _landing(scan: Scan, notes: list[str]) -> RelativeSpec:
    for phrase in ("straight down", "down", "ground", "on the ground", "where you are",
                   "in place", "right here", "here", "vertically"):
        scan.use_phrase(phrase)
    return RelativeSpec("land")


def _takeoff(scan: Scan, notes: list[str]) -> RelativeSpec:
    use_action_words(scan, "hold")  # "take off and hover at 1.5 m"
    target = next((q for q in scan.quantities if q.dim in (None, "length")), None)
    for phrase in ("up", "straight up", "height", "altitude", "to", "of", "high", "alt", "z",
                   "=", "vertically", "above the ground", "off the ground"):
        scan.use_phrase(phrase)
    if target is None:
        notes.append(f"no height given: taking off to {DEFAULT_TAKEOFF_M:g} m")
        return RelativeSpec("takeoff", altitude=DEFAULT_TAKEOFF_M)
    scan.use_quantity(target)
    return RelativeSpec("takeoff", altitude=length_m(target, "take-off height"))


def _homing(scan: Scan, notes: list[str]) -> RelativeSpec:
    for phrase in ("home", "back", "start", "base", "launch", "starting", "original",
                   "where you started", "where you took off", "point", "points", "to"):
        scan.use_phrase(phrase)
    notes.append("returning every drone to where it started")
    return RelativeSpec("home")


def _mirroring(scan: Scan, notes: list[str]) -> RelativeSpec:
    front = [scan.use_phrase(p) for p in ("front to back", "back to front", "forward and back",
                                          "front and back", "back and forth")]
    side = [scan.use_phrase(p) for p in ("left side to right side", "left to right",
                                         "right to left", "left and right",
                                         "left right", "sideways")]
    if any(front) and any(side):
        raise CommandNotUnderstood("asked to mirror both left-right and front-back")
    for phrase in ("image", "over", "across", "horizontally", "sides", "side"):
        scan.use_phrase(phrase)
    axis = "x" if any(front) else "y"
    point = [scan.use_phrase(p) for p in ("point opposite", "far side", "through the middle",
                                          "through the centre", "through the center",
                                          "to the opposite side", "to the other side",
                                          "opposite side", "other side")]
    for phrase in ("of the centre", "of the center", "ends up", "end up", "centre", "center"):
        scan.use_phrase(phrase)
    if any(point):
        axis = "xy"  # every drone to the point opposite it through the centre
    notes.append("mirroring " + {"x": "front to back", "y": "left to right",
                                 "xy": "through the centre, to the point opposite"}[axis]
                 + " through the formation's centre")
    return RelativeSpec("mirror", axis=axis)


PHASES = {"land": _landing, "takeoff": _takeoff, "home": _homing, "mirror": _mirroring}
