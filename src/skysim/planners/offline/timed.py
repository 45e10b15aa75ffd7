"""Time-varying commands -> `MotionRequest`: spins, orbits, breaths, waves, timed holds.

"rotate the circle continuously at 12 degrees per second for 15 seconds", "spin the sphere
for 20 s", "orbit the point (2, 0) once every 30 s", "breathe: grow and shrink the circle
by 1 m every 8 s", "a wave along the line", "hold for 5 s".

A command is a motion when it names one (orbit, breathe, pulse, wave, ripple; "grow and
shrink") or when a turn or a hold comes with a time or a rate ("for 15 s", "12 deg/s",
"continuously"). Times read as: "for/over/during T" a duration, "every/each T" or "a
period of T" a period, "ANGLE per second" (or "/s", "a second", "per minute") a rate,
"once/twice/N times" turns (or cycles). Every word used is marked on the `Scan`; what is
left is refused by ``coverage`` as always.
"""

from __future__ import annotations

from skysim.errors import CommandNotUnderstood
from skysim.planners.offline.action_words import use_action_words
from skysim.planners.offline.motion import _turn_sense
from skysim.planners.offline.quantities import Quantity, Scan
from skysim.planners.offline.relative import find_action
from skysim.planners.offline.roles import find_point
from skysim.planners.timed import MotionRequest

MOTION_WORDS = {"orbit": "orbit", "orbiting": "orbit", "orbits": "orbit",
                "breathe": "breathe", "breathing": "breathe", "breath": "breathe",
                "pulse": "breathe", "pulsate": "breathe", "pulsing": "breathe",
                "wave": "wave", "waves": "wave", "waving": "wave", "ripple": "wave",
                "undulate": "wave"}
BREATH_PHRASES = ("grow and shrink", "shrink and grow", "expand and contract",
                  "contract and expand", "grow then shrink", "in and out", "out and in")
CONTINUOUS_WORDS = ("continuously", "continually", "constantly", "steadily",
                    "continuous", "nonstop", "keep")
TIME_UNITS = {"s": 1.0, "sec": 1.0, "secs": 1.0, "second": 1.0, "seconds": 1.0,
              "min": 60.0, "mins": 60.0, "minute": 60.0, "minutes": 60.0}
_PER = ("per", "every", "each", "/", "a", "an")
_DURATION_LEADS = {"for", "over", "during", "lasting", "in", "within"}
_PERIOD_LEADS = {"every", "each", "per"}
_TIMES = {"once": 1.0, "twice": 2.0, "thrice": 3.0}
_MOTION_CUES = ("the point", "point", "around", "about", "round", "along", "it", "cycle",
                "cycles", "period", "a period of", "period of", "with a period of",
                "up and down", "along its length", "through the formation", "do",
                "turning", "spinning", "rotating", "keep turning", "keep spinning",
                "keep rotating", "times", "time")
_TURN_KINDS = {"rotate": "spin", "hold": "hold"}


def find_motion(scan: Scan) -> str | None:
    """The motion ``scan`` asks for ("spin", "orbit", "breathe", "wave", "hold") or None."""
    named = {MOTION_WORDS[t.text] for t in scan.tokens if t.text in MOTION_WORDS}
    if any(scan.has(phrase) for phrase in BREATH_PHRASES):
        named.add("breathe")
    if len(named) > 1:
        raise CommandNotUnderstood(f"understood both a {' and a '.join(sorted(named))}: one "
                                   "motion at a time (say 'then' between them)")
    if named:
        return named.pop()
    timed = any(q.dim == "time" for q in scan.quantities) or _rate_quantity(scan) or any(
        scan.has(word) for word in CONTINUOUS_WORDS[:5])
    if not timed:
        return None
    return _TURN_KINDS.get(find_action(scan) or "")


def parse_motion(scan: Scan, kind: str, notes: list[str]) -> MotionRequest:
    """The request for motion ``kind``, marking its words used; appends to ``notes``."""
    use_action_words(scan, "rotate" if kind in ("spin", "orbit") else
                     "scale" if kind == "breathe" else "hold")
    for word in (*MOTION_WORDS, *BREATH_PHRASES, *CONTINUOUS_WORDS, *_MOTION_CUES):
        scan.use_phrase(word)
    rate = _rate(scan)
    duration, period = _times(scan)
    turns = _turns(scan)
    angle = None
    if kind in ("spin", "orbit"):
        angle = next((_use(scan, q) * (360.0 if q.dim == "turn" else 1.0)
                      for q in scan.quantities if q.dim in ("angle", "turn")
                      and q.start not in scan.used), None)
    clockwise, counter = _turn_sense(scan)
    if clockwise and counter:
        raise CommandNotUnderstood("asked to turn both clockwise and counter-clockwise")
    shrink_first = scan.has("shrink and grow") or scan.has("contract and expand") or \
        scan.has("in and out")
    amplitude = _amplitude(scan) if kind in ("breathe", "wave") else None
    pivot = None
    match = find_point(scan)
    if match is not None and kind != "hold":
        scan.use(*match.tokens, *match.used)
        pivot = (match.point[0] or 0.0, match.point[1] or 0.0)
        if match.note:
            notes.append(match.note)
    return MotionRequest(kind, rate, duration, period, turns, angle, amplitude, pivot,
                         clockwise or shrink_first,
                         continuous=any(scan.has(w) for w in CONTINUOUS_WORDS))


def _use(scan: Scan, q: Quantity) -> float:
    scan.use_quantity(q)
    return q.value


def _per_time(scan: Scan, j: int) -> tuple[float, int] | None:
    """"per second" / "/ s" / "a second" (a 1 s quantity) at token j: (seconds, tokens)."""
    time = scan.quantity_at(j)
    if time is not None and time.dim == "time" and time.value == 1:
        return 1.0, time.end - j
    if scan.word(j) in _PER and scan.word(j + 1) in TIME_UNITS:
        return TIME_UNITS[scan.word(j + 1)], 2
    return None


def _rate_quantity(scan: Scan) -> Quantity | None:
    return next((q for q in scan.quantities if q.dim in ("angle", "turn")
                 and _per_time(scan, q.end) is not None), None)


def _rate(scan: Scan) -> float | None:
    """Degrees per second from "12 degrees per second", "0.1 turns per minute", "5 deg/s"."""
    q = _rate_quantity(scan)
    if q is None:
        return None
    per = _per_time(scan, q.end)
    assert per is not None
    seconds, length = per
    scan.use_quantity(q)
    scan.use_span(q.end, q.end + length)
    return q.value * (360.0 if q.dim == "turn" else 1.0) / seconds


def _times(scan: Scan) -> tuple[float | None, float | None]:
    """(duration s, period s) from the time quantities not yet used."""
    duration = period = None
    for q in scan.quantities:
        if q.dim != "time" or q.start in scan.used:
            continue
        lead = scan.word(q.start - 1)
        if lead in ("of", "a") and scan.word(q.start - 2) in ("period", "cycle"):
            lead = "every"
        count = _times_before(scan, q.start - 1) if lead in _PERIOD_LEADS else None
        if lead in _PERIOD_LEADS:
            if period is not None:
                raise CommandNotUnderstood("two periods in one motion: give one")
            period = q.value / (count or 1.0)
        else:
            if duration is not None:
                raise CommandNotUnderstood("two durations in one motion: give one")
            duration = q.value
        scan.use_quantity(q)
        scan.use(*(q.start - 1,) if lead in _DURATION_LEADS | _PERIOD_LEADS else ())
    return duration, period


def _times_before(scan: Scan, i: int) -> float | None:
    """"once every 30 s", "twice each minute", "3 times per minute": how many per period."""
    word = scan.word(i - 1)
    if word in _TIMES:
        scan.use(i - 1)
        return _TIMES[word]
    if word == "times" and scan.tokens[i - 2].value is not None and i >= 2:
        scan.use(i - 2, i - 1)
        return float(scan.tokens[i - 2].value or 1.0)
    return None


def _turns(scan: Scan) -> float | None:
    """"once", "twice", "3 times" (not part of a period): whole turns or cycles."""
    for i, tok in enumerate(scan.tokens):
        if i in scan.used:
            continue
        if tok.text in _TIMES:
            scan.use(i)
            return _TIMES[tok.text]
        if tok.value is not None and scan.word(i + 1) == "times" and tok.value > 0:
            scan.use(i, i + 1)
            return tok.value
    return None


def _amplitude(scan: Scan) -> float | None:
    """The first length not yet used ("by 1 m", "0.5 m high"), m > 0."""
    q = next((q for q in scan.quantities if q.dim in (None, "length")
              and q.start not in scan.used), None)
    if q is None:
        return None
    if not q.value > 0:
        raise CommandNotUnderstood(f"the size of the motion must be positive, got {q.value:g}")
    scan.use_quantity(q)
    scan.use(*(k for k in (q.start - 1, q.end) if scan.word(k) in ("by", "high", "tall",
                                                                     "of", "amplitude")))
    scan.use_phrase("amplitude")
    return q.value
