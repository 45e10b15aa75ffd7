"""Relative commands -> `RelativeSpec`: move, altitude, rotate, scale, swap, converge, hold.

Directions are world-frame (forward +X, back -X, left +Y, right -Y, up +Z, down -Z);
distances m, angles degrees (counter-clockwise seen from above is positive).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

from skysim.errors import CommandNotUnderstood
from skysim.planners.offline import lexicon as lx
from skysim.planners.offline.quantities import Quantity, Scan
from skysim.planners.offline.roles import Point, find_point

Vector = tuple[float, float, float]
ACTION_PRIORITY = ("mirror", "swap", "converge", "land", "takeoff", "home", "rotate", "scale",
                   "climb", "descend", "move", "hold")
DEFAULT_STEP_M = 1.0
DEFAULT_GROW = 1.5
DEFAULT_TAKEOFF_M = 1.0
"""Take-off height when none is said, m (the paper's hover height)."""
_DIR_FILLERS = {"by", "of", "the", "to", "a", "an", "about", "roughly", "exactly", "some",
                "another", "further", "more", "farther", "extra", "its", "your", "along",
                "in", "on", "swarm", "formation", "drones", "group", "everyone", "all", "them",
                "it", "fleet", "whole", "entire", "shape", "towards", "toward"}
MEASURES = {"length": "width", "distance": "spacing", "radius": "radius", "radii": "radius",
            "diameter": "diameter", "wider": "width",
            "narrower": "width", "width": "width", "wide": "width", "across": "width",
            "spacing": "spacing", "apart": "spacing", "gap": "spacing", "gaps": "spacing",
            "distance between": "spacing", "separation": "spacing",
            "tighter": "spacing", "looser": "spacing"}
"""Words naming a size of the current formation, and the measure each names."""
_SIZE_CUES = ("times", "the size", "as big", "as large", "size", "its size")
_TARGET_LEADS = {"to", "at"}
_TARGET_SKIP = {"a", "an", "the", "of", "height", "altitude", "elevation", "level", "new",
                "flight", "hover", "hovering"}
_TARGET_WORDS = ("above the ground", "off the ground", "above ground", "altitude", "height",
                 "high", "elevation")
_FACING_WORDS = {"facing", "face", "faces", "towards", "toward", "pointing", "the"}
_TARGET_MARKS = {"height", "altitude", "elevation", "level", "new", "flight", "hover",
                 "hovering", "up", "down", "upward", "upwards", "downward", "downwards",
                 "higher", "lower", "to", "at"}
_VERTICAL = {"up", "upward", "upwards", "down", "downward", "downwards", "higher", "lower"}
_AXIS_VECTORS = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}


@dataclass(frozen=True)
class RelativeSpec:
    """A command on the current formation.

    action: "move" (offset (3,) m), "move_to" (point: centroid goes there, m), "altitude"
        (mean altitude, m), "rotate" (angle_deg about the vertical through point or the
        centroid), "scale" (factor about the centroid), "swap" (with the opposite drone),
        "converge" (point m; None = current centroid; a None z = current mean altitude),
        "hold" (stay), "land" (each drone straight down to z = 0), "takeoff" (each drone
        straight up to ``altitude``), "home" (each drone back to its start), "mirror"
        (each drone reflected through the centroid's plane normal to ``axis``, "x" or "y").
        A "scale" may instead name a ``measure`` of the current formation ("radius",
        "diameter", "width", "spacing") and its new value ``target`` or its ``change``, m:
        the factor then comes from the formation as it is.
    """

    action: str
    offset: Vector | None = None
    altitude: float | None = None
    angle_deg: float | None = None
    factor: float | None = None
    point: Point | None = None
    axis: str | None = None
    measure: str | None = None
    target: float | None = None
    change: float | None = None

    def to_dict(self) -> dict[str, object]:
        """JSON-able form: {"kind": "relative", "action": ..., "offset_m": [...], ...}."""
        out: dict[str, object] = {"kind": "relative", "action": self.action}
        names = {"offset": "offset_m", "altitude": "altitude_m", "point": "point_m"}
        for key, value in asdict(self).items():
            if key != "action" and value is not None:
                out[names.get(key, key)] = list(value) if isinstance(value, tuple) else value
        return out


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
    if action == "swap" and {"left", "right"} <= scan.words():
        return "mirror"  # "swap sides, left to right"
    if action is None and scan.quantities and scan.words() & set(MEASURES):
        return "scale"  # "radius 3.5" said of the formation flying now
    if action is None and any(scan.quantities) and any(
            scan.word(i - 1) not in _FACING_WORDS for i, _ in _directions(scan)):
        return "move"  # "left 2 m", "up 1 m"
    if action == "move" and not _directions(scan) and any(w in MEASURES for w in scan.words()):
        return "scale"  # "set the spacing to 2 m"
    if action == "scale" and scan.words() & {"altitude", "height", "elevation"}:
        # "increase the altitude by 1 m" is a climb, not a resize
        return "descend" if any(scan.has(w) for w in lx.SHRINK_WORDS) else "climb"
    return action


_VERB_GROUPS = {"takeoff": {"takeoff", "climb"}, "land": {"land", "descend", "move"},
                "home": {"home", "move"}, "mirror": {"mirror", "swap", "move"},
                "move": {"move", "climb", "descend"}, "climb": {"move", "climb"},
                "descend": {"move", "descend"}, "hold": {"hold"}, "rotate": {"rotate"},
                "scale": {"scale", "move"}, "swap": {"swap", "move"}, "converge": {"converge",
                "move"}}
_ACTION_WORDS = {
    "swap": ("opposite number", "across the centre", "across the center", "across the middle",
             "opposite", "across", "directly", "partner", "counterpart", "whoever",
             "through the middle", "through the centre", "through the center", "middle",
             "other side", "far side", "opposite side"),
    "converge": ("point", "spot", "single", "one", "together", "centre", "center", "same",
                 "middle", "common"),
    "scale": ("times", "the size", "size", "as big", "as large", "factor", "by a factor"),
    "rotate": ("around", "round", "about face"),
}


def use_action_words(scan: Scan, action: str) -> None:
    """Mark the verbs and cue words that asked for ``action`` (and its kin) as used."""
    group = _VERB_GROUPS.get(action, {action})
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


def parse_relative(scan: Scan, action: str, notes: list[str]) -> RelativeSpec:
    """The `RelativeSpec` for ``action``; appends assumptions to ``notes``."""
    use_action_words(scan, action)
    if action in _PHASES:
        return _PHASES[action](scan, notes)
    if action in ("move", "climb", "descend", "hold"):
        return _movement(scan, action, notes)
    if action == "rotate":
        return _rotation(scan, notes)
    if action == "scale":
        return _scaling(scan, notes)
    if action == "swap":
        if not (scan.has("opposite") or scan.has("across")):
            notes.append("swapping each drone with the one directly opposite it")
        return RelativeSpec("swap")
    return _convergence(scan, notes)


def _landing(scan: Scan, notes: list[str]) -> RelativeSpec:
    for phrase in ("straight down", "down", "ground", "on the ground", "where you are",
                   "in place", "right here", "here"):
        scan.use_phrase(phrase)
    return RelativeSpec("land")


def _takeoff(scan: Scan, notes: list[str]) -> RelativeSpec:
    use_action_words(scan, "hold")  # "take off and hover at 1.5 m"
    target = next((q for q in scan.quantities if q.dim in (None, "length")), None)
    for phrase in ("up", "straight up", "height", "altitude", "to", "of", "high",
                   "above the ground", "off the ground"):
        scan.use_phrase(phrase)
    if target is None:
        notes.append(f"no height given: taking off to {DEFAULT_TAKEOFF_M:g} m")
        return RelativeSpec("takeoff", altitude=DEFAULT_TAKEOFF_M)
    scan.use_quantity(target)
    return RelativeSpec("takeoff", altitude=_length(target, "take-off height"))


def _homing(scan: Scan, notes: list[str]) -> RelativeSpec:
    for phrase in ("home", "back", "start", "base", "launch", "starting", "original",
                   "where you started", "where you took off", "point", "points", "to"):
        scan.use_phrase(phrase)
    notes.append("returning every drone to where it started")
    return RelativeSpec("home")


def _mirroring(scan: Scan, notes: list[str]) -> RelativeSpec:
    front = [scan.use_phrase(p) for p in ("front to back", "back to front", "forward and back",
                                          "front and back", "back and forth")]
    side = [scan.use_phrase(p) for p in ("left to right", "right to left", "left and right",
                                         "left right", "sideways")]
    if any(front) and any(side):
        raise CommandNotUnderstood("asked to mirror both left-right and front-back")
    for phrase in ("image", "over", "across", "horizontally", "sides", "side"):
        scan.use_phrase(phrase)
    axis = "x" if any(front) else "y"
    point = [scan.use_phrase(p) for p in ("point opposite", "far side", "through the middle",
                                          "through the centre", "through the center",
                                          "opposite side", "other side")]
    for phrase in ("of the centre", "of the center", "ends up", "end up", "centre", "center"):
        scan.use_phrase(phrase)
    if any(point):
        axis = "xy"  # every drone to the point opposite it through the centre
    notes.append("mirroring " + {"x": "front to back", "y": "left to right",
                                 "xy": "through the centre, to the point opposite"}[axis]
                 + " through the formation's centre")
    return RelativeSpec("mirror", axis=axis)


_PHASES = {"land": _landing, "takeoff": _takeoff, "home": _homing, "mirror": _mirroring}


def _movement(scan: Scan, action: str, notes: list[str]) -> RelativeSpec:
    match = find_point(scan)
    if match is not None and match.note is None and action != "hold":
        scan.use(*match.tokens, *match.used)
        for word in ("centre", "center", "centroid", "middle"):
            scan.use_phrase(word)
        return RelativeSpec("move_to", point=match.point)
    target = _altitude_target(scan)
    if target is not None:
        scan.use_quantity(target)
        scan.use(*(i for i, t in enumerate(scan.tokens) if t.text in _TARGET_MARKS))
        for phrase in _TARGET_WORDS:
            scan.use_phrase(phrase)
        return RelativeSpec("altitude", altitude=_length(target, "altitude", allow_zero=True))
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
        if seen & {"height", "altitude", "elevation"} and "by" not in seen:
            return q
        if any(scan.matches(q.end, phrase) for phrase in _TARGET_WORDS):
            return q
    return None


def _offset(scan: Scan, action: str, notes: list[str]) -> Vector | None:
    used: set[int] = set()
    total = [0.0, 0.0, 0.0]
    directions = _directions(scan)
    for i, vector in directions:
        q = _near_quantity(scan, i, used)
        scan.use(i, *(k for k in (i + 1,) if scan.word(k) in ("axis", "direction")))
        if q is not None:
            scan.use_quantity(q)
        distance = DEFAULT_STEP_M if q is None else _length(q, "distance", signed=True)
        if q is None:
            notes.append(f"no distance given for '{scan.word(i)}': moving {DEFAULT_STEP_M:g} m")
        for k in range(3):
            total[k] += distance * vector[k]
    if not directions:
        implied = {"climb": (0.0, 0.0, 1.0), "descend": (0.0, 0.0, -1.0)}.get(action)
        if implied is None:
            return None
        q = next((q for q in scan.quantities if q.dim in (None, "length")), None)
        distance = DEFAULT_STEP_M if q is None else _length(q, "distance", signed=True)
        if q is None:
            notes.append(f"no distance given: moving {DEFAULT_STEP_M:g} m")
        else:
            scan.use_quantity(q)
        total = [distance * c for c in implied]
    return (total[0], total[1], total[2])


def _directions(scan: Scan) -> list[tuple[int, tuple[float, ...]]]:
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


def _rotation(scan: Scan, notes: list[str]) -> RelativeSpec:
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


def _scaling(scan: Scan, notes: list[str]) -> RelativeSpec:
    grow = any(scan.has(w) for w in lx.GROW_WORDS)
    shrink = any(scan.has(w) for w in lx.SHRINK_WORDS)
    if grow and shrink:
        raise CommandNotUnderstood("asked to both grow and shrink the formation")
    length = next((q for q in scan.quantities if q.dim == "length"
                   or (q.bare and _after_measure(scan, q) and not _multiplier(scan))), None)
    if length is not None:
        return _resize_to(scan, length, grow, shrink)
    for word in MEASURES:  # "halve the radius": every size scales alike
        scan.use_phrase(word)
    if "scale" in scan.words() or "tighten" in scan.words():  # "scale ... down by half"
        shrink = shrink or scan.use_phrase("down") or scan.words() >= {"tighten", "up"}
        grow = grow or (scan.use_phrase("up") and "tighten" not in scan.words())
        scan.use_phrase("up")
    for phrase in ("a bit", "a little", "slightly", "a touch"):
        if scan.use_phrase(phrase) and (grow or shrink):
            notes.append(f"read '{phrase}' as {'growing' if grow else 'shrinking'} by 25 %")
            return RelativeSpec("scale", factor=1.25 if grow else 0.8)
    factor = _factor(scan, grow, shrink, notes)
    if not factor > 0:
        raise CommandNotUnderstood(f"the scale factor must be positive, got {factor:g}")
    return RelativeSpec("scale", factor=factor)


def _factor(scan: Scan, grow: bool, shrink: bool, notes: list[str]) -> float:
    for word, value in lx.MULTIPLIER_WORDS.items():
        if word in scan.words():
            return 1.0 / value if shrink and value > 1 else value
    for q in scan.quantities:
        to = scan.word(q.start - 1) == "to"
        if q.dim not in (None, "percent"):
            continue
        scan.use_quantity(q)
        if q.dim == "percent":
            if to or not (grow or shrink):
                return q.value
            return 1.0 + q.value if grow else 1.0 - q.value
        by = scan.word(q.start - 1) == "by" or scan.matches(q.start - 2, "by a")
        if q.bare and (grow or (shrink and by)) and 0 < q.value < 1:
            notes.append(f"read 'by {q.value:.3g}' as {'growing' if grow else 'shrinking'} "
                         f"by {q.value:.0%}")
            return 1.0 + q.value if grow else 1.0 - q.value
        if q.bare:
            return 1.0 / q.value if shrink and q.value > 1 and not to else q.value
    if grow or shrink:
        factor = DEFAULT_GROW if grow else 1.0 / DEFAULT_GROW
        notes.append(f"no amount given: scaling by {factor:.3g}")
        return factor
    raise CommandNotUnderstood("understood a resize but not by how much; say e.g. "
                               "'scale by 2', 'twice as big' or 'shrink by 50%'")


def _after_measure(scan: Scan, q: Quantity) -> bool:
    """"radius 2", "to a radius of 2": a bare number right after a measure is metres."""
    j = q.start - 1
    while scan.word(j) in ("of", "to", "a", "the"):
        j -= 1
    return scan.word(j) in MEASURES


def _multiplier(scan: Scan) -> bool:
    return bool(scan.words() & {*lx.MULTIPLIER_WORDS, "factor"}) or any(
        scan.matches(q.end, "times") for q in scan.quantities)


_COMPARATIVES = {"wider", "bigger", "larger", "smaller", "narrower", "tighter", "more", "less",
                 "longer", "shorter", "further", "looser"}


def _resize_to(scan: Scan, q: Quantity, grow: bool, shrink: bool) -> RelativeSpec:
    """"increase the radius to 3 m", "make the circle 1 m wider", "set the spacing to 2 m"."""
    measure = next((m for word, m in MEASURES.items() if scan.has(word)), None)
    for word, named in MEASURES.items():
        if named == measure:
            scan.use_phrase(word)
    for word in ("between", "out", "up", "down"):
        scan.use_phrase(word)
    if measure is None:
        raise CommandNotUnderstood(f"understood a resize by {q.value:g} m but not of what; say "
                                   "the radius, the width or the spacing (e.g. 'increase the "
                                   "radius to 3 m', 'make it 1 m wider')")
    scan.use_quantity(q)
    scan.use_phrase("to")
    lead = {scan.word(j) for j in range(max(q.start - 5, 0), q.start)}
    scan.use(*(j for j in range(max(q.start - 5, 0), q.start) if scan.word(j) == "up"))
    comparative = scan.word(q.end) in _COMPARATIVES  # "1 m wider"
    if not ("by" in lead or comparative):
        return RelativeSpec("scale", measure=measure, target=_length(q, measure))
    delta = _length(q, f"change of {measure}")
    if shrink:
        delta = -delta
    elif not grow:
        raise CommandNotUnderstood(f"say whether the {measure} should grow or shrink by "
                                   f"{q.value:g} m")
    return RelativeSpec("scale", measure=measure, change=delta)


def _convergence(scan: Scan, notes: list[str]) -> RelativeSpec:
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


def _length(q: Quantity, name: str, allow_zero: bool = False, signed: bool = False) -> float:
    if q.dim not in (None, "length"):
        raise CommandNotUnderstood(f"the {name} must be a length, got {q.value:g} {q.unit}")
    if not signed and (q.value < 0 or (q.value == 0 and not allow_zero)):
        raise CommandNotUnderstood(f"the {name} must be positive, got {q.value:g} m")
    return q.value
