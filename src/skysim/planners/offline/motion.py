"""Moves, altitude changes, rotations and convergence of the current formation.

Directions are world-frame (forward +X, back -X, left +Y, right -Y, up +Z, down -Z);
distances m, angles degrees (counter-clockwise seen from above is positive).
"""

from __future__ import annotations

from skysim.errors import CommandNotUnderstood
from skysim.planners.offline import lexicon as lx
from skysim.planners.offline.quantities import Quantity, Scan
from skysim.planners.offline.relative_spec import RelativeSpec, Vector, length_m
from skysim.planners.offline.roles import find_point

DEFAULT_STEP_M = 1.0


_DIR_FILLERS = {"by", "of", "the", "to", "a", "an", "about", "roughly", "exactly", "some",
                "another", "further", "more", "farther", "extra", "its", "your", "along",
                "in", "on", "swarm", "formation", "drones", "group", "everyone", "all", "them",
                "it", "fleet", "whole", "entire", "shape", "towards", "toward"}


_TARGET_LEADS = {"to", "at", "maintain"}


_TARGET_SKIP = {"a", "an", "the", "of", "height", "altitude", "elevation", "level", "new", "alt",
                "maintain", "and",
                "z", "=",
                "flight", "hover", "hovering"}


_TARGET_WORDS = ("above the ground", "off the ground", "above ground", "altitude", "height",
                 "high", "elevation")


_TARGET_MARKS = {"height", "altitude", "elevation", "alt", "z", "=", "level", "new", "flight",
                 "maintain",
                 "hover",
                 "hovering", "up", "down", "upward", "upwards", "downward", "downwards",
                 "higher", "lower", "to", "at"}


_VERTICAL = {"up", "upward", "upwards", "down", "downward", "downwards", "higher", "lower"}


_AXIS_VECTORS = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}


def movement(scan: Scan, action: str, notes: list[str]) -> RelativeSpec:
    match = find_point(scan)
    if match is not None and match.note is None and scan.word(min(match.tokens or {0}) - 1) \
            == "by" and action != "hold":  # "translate by (1, -1, 0.5) m": an offset
        scan.use(min(match.tokens) - 1, *match.tokens, *match.used)
        scan.use(*(k for k in (max(match.tokens) + 1,) if scan.word(k) in lx.UNITS))
        offset = tuple(0.0 if c is None else float(c) for c in match.point)
        return RelativeSpec("move", offset=(offset[0], offset[1], offset[2]))
    to_origin = match is not None and match.note is not None and any(
        scan.has(f"to the {place}") for place in ("origin", "centre", "center", "middle"))
    if match is not None and (match.note is None or to_origin) and action != "hold":
        scan.use(*match.tokens, *match.used)
        for word in ("centre", "center", "centroid", "middle", "back to"):
            scan.use_phrase(word)
        return RelativeSpec("move_to", point=match.point)
    target = _altitude_target(scan)
    if target is not None:
        scan.use_quantity(target)
        scan.use(*(i for i, t in enumerate(scan.tokens) if t.text in _TARGET_MARKS))
        for phrase in _TARGET_WORDS:
            scan.use_phrase(phrase)
        each = any(scan.use_phrase(p) for p in ("every drone", "each drone", "all drones",
                                                 "every one of you", "each of you"))
        return RelativeSpec("altitude", altitude=length_m(target, "altitude", allow_zero=True),
                            axis="each" if each else None)
    if action == "hold":
        return RelativeSpec("hold")
    if action in ("climb", "descend"):  # "increase the altitude by 1 m"
        for word in ("increase", "decrease", "reduce", "altitude", "height", "elevation"):
            scan.use_phrase(word)
    offset = _offset(scan, action, notes)
    if offset is None:
        raise CommandNotUnderstood(
            f"understood a {action} but not which way; say e.g. 'move 2 m forward', "
            "'move 1 m left and 0.5 m up' or 'climb to 3 m'")
    return RelativeSpec("move", offset=offset)


def _altitude_target(scan: Scan) -> Quantity | None:
    """The quantity of "climb to 3 m", "hover at 2 m", "go to a height of 1.5 m"."""
    for q in scan.quantities:
        if q.dim not in (None, "length"):
            continue
        j, seen = q.start - 1, set()
        while scan.word(j) in _TARGET_SKIP | _TARGET_LEADS:
            seen.add(scan.word(j))
            j -= 1
        leads = seen & _TARGET_LEADS
        if leads and (scan.word(j) not in lx.DIRECTIONS or scan.word(j) in _VERTICAL):
            return q
        if seen & {"height", "altitude", "elevation", "alt", "z"} and "by" not in seen:
            return q
        if any(scan.matches(q.end, phrase) for phrase in _TARGET_WORDS):
            return q
    return None


def _offset(scan: Scan, action: str, notes: list[str]) -> Vector | None:
    used: set[int] = set()
    total = [0.0, 0.0, 0.0]
    found = directions(scan)
    for i, vector in found:
        q = _near_quantity(scan, i, used)
        scan.use(i, *(k for k in (i + 1,) if scan.word(k) in ("axis", "direction")))
        if q is not None:
            scan.use_quantity(q)
        distance = DEFAULT_STEP_M if q is None else length_m(q, "distance", signed=True)
        if q is None:
            notes.append(f"no distance given for '{scan.word(i)}': moving {DEFAULT_STEP_M:g} m")
        for k in range(3):
            total[k] += distance * vector[k]
    if not found:
        implied = {"climb": (0.0, 0.0, 1.0), "descend": (0.0, 0.0, -1.0)}.get(action)
        if implied is None:
            return None
        q = next((q for q in scan.quantities if q.dim in (None, "length")), None)
        distance = DEFAULT_STEP_M if q is None else length_m(q, "distance", signed=True)
        if q is None:
            notes.append(f"no distance given: moving {DEFAULT_STEP_M:g} m")
        else:
            scan.use_quantity(q)
        total = [distance * c for c in implied]
    return (total[0], total[1], total[2])


def directions(scan: Scan) -> list[tuple[int, tuple[float, ...]]]:
    out: list[tuple[int, tuple[float, ...]]] = []
    for i, tok in enumerate(scan.tokens):
        if tok.text == "back" and scan.word(i + 1) == "to":
            continue  # "go back to the start" names a place, not a direction
        if tok.text in ("up", "off", "away") and scan.word(i - 1) == "back":
            scan.use(i)  # "back up 2 m", "back off": a move back
            continue
        if tok.text in lx.DIRECTIONS:
            out.append((i, tuple(float(c) for c in lx.DIRECTIONS[tok.text])))
        elif tok.text in _AXIS_VECTORS and (scan.word(i - 1) in ("along", "in", "on")
                                           or scan.word(i + 1) in ("axis", "direction")):
            out.append((i, _AXIS_VECTORS[tok.text]))
    return out


def _near_quantity(scan: Scan, i: int, used: set[int]) -> Quantity | None:
    """The length right before direction word ``i`` ("2 m forward") or right after it."""
    j = i - 1
    while scan.word(j) in _DIR_FILLERS:
        j -= 1
    before = scan.quantity_ending(j + 1)
    j = i + 1
    while scan.word(j) in _DIR_FILLERS or scan.word(j) in ("axis", "direction") or (
            scan.word(j) in ("up", "off", "away") and scan.word(j - 1) == "back"):
        j += 1
    after = scan.quantity_at(j)
    for q in (before, after):
        if q is not None and q.start not in used and q.dim in (None, "length"):
            used.add(q.start)
            return q
    return None


def rotation(scan: Scan, notes: list[str]) -> RelativeSpec:
    angle = _angle(scan, notes)
    clockwise, counter = _turn_sense(scan)
    if clockwise and counter:
        raise CommandNotUnderstood("asked to turn both clockwise and counter-clockwise")
    if clockwise:
        angle = -abs(angle)
    elif counter:
        angle = abs(angle)
    elif angle > 0:
        notes.append("rotating counter-clockwise (seen from above)")
    match = find_point(scan)
    pivot = match.point if match is not None and "origin" in (match.note or "origin") else None
    if pivot is not None and match is not None:
        scan.use(*match.tokens, *match.used)
    notes.append("about the vertical axis through "
                 + ("the formation's centre" if pivot is None else "the given point"))
    return RelativeSpec("rotate", angle_deg=angle, point=pivot)


def _turn_sense(scan: Scan) -> tuple[bool, bool]:
    """(clockwise, counter-clockwise) as worded; "right" is clockwise seen from above."""
    words = scan.words()
    counter = any(scan.has(p) for p in lx.COUNTER_CLOCKWISE) or "left" in words
    clockwise = "cw" in words or "right" in words or any(
        scan.word(i - 1) not in ("counter", "anti") for i in scan.find("clockwise"))
    for phrase in (*lx.COUNTER_CLOCKWISE, *lx.CLOCKWISE, "left", "right", "to the left",
                   "to the right"):
        scan.use_phrase(phrase)
    return clockwise, counter


def _angle(scan: Scan, notes: list[str]) -> float:
    for q in scan.quantities:
        if q.dim in ("angle", "turn"):
            scan.use_quantity(q)
            return q.value * (360.0 if q.dim == "turn" else 1.0)
    if scan.has("turn around") or scan.has("turn round") or scan.has("about face") or (
            scan.words() & {"turn", "spin", "rotate"} and scan.words() & {"around", "round"}):
        scan.use_phrase("around")
        scan.use_phrase("round")
        return 180.0
    bare = next((q for q in scan.quantities if q.bare), None)
    if bare is not None:
        scan.use_quantity(bare)
        notes.append(f"read the bare {bare.value:g} as degrees")
        return bare.value
    if scan.has("turn left") or scan.has("turn right"):
        notes.append("read 'turn left/right' as a quarter turn (90 degrees)")
        return 90.0
    raise CommandNotUnderstood("understood a rotation but not by how much; say e.g. "
                               "'rotate 90 degrees', 'a quarter turn clockwise'")


def convergence(scan: Scan, notes: list[str]) -> RelativeSpec:
    match = find_point(scan)
    if match is None:
        notes.append("converging on the swarm's current centroid")
        return RelativeSpec("converge")
    scan.use(*match.tokens, *match.used)
    point = match.point
    if point[2] is None:  # "gather round the point (2, 1) at 2 m"
        height = next((q for q in scan.quantities if q.dim == "length" and q.start not in
                       scan.used and scan.word(q.start - 1) == "at"), None)
        if height is not None:
            scan.use_quantity(height)
            point = (point[0], point[1], height.value)
    if match.note:
        notes.append(match.note)
    return RelativeSpec("converge", point=point)
