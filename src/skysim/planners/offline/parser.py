"""English command -> `FormationSpec` (a new shape) or `RelativeSpec` (act on the swarm).

Deterministic and table driven (see ``lexicon``). First ``intent`` makes sure the text is
an order to fly now (no negation, condition or question); then the shape or action is
read, each reader marking the words it used; last ``coverage`` refuses the plan if any
meaningful word was left unused. A command that names no shape and no action, or whose
numbers contradict themselves, raises `CommandNotUnderstood` with what was understood and
examples that work. Nothing from the text is ever evaluated.
"""

from __future__ import annotations

from dataclasses import dataclass

from skysim.errors import CommandNotUnderstood
from skysim.formations.layout import FormationSpec
from skysim.planners.offline import lexicon as lx
from skysim.planners.offline.coverage import check_coverage
from skysim.planners.offline.intent import check_intent, halt_span
from skysim.planners.offline.quantities import Scan, scan
from skysim.planners.offline.relative import (
    RelativeSpec,
    find_action,
    parse_relative,
    use_action_words,
)
from skysim.planners.offline.roles import bind
from skysim.planners.offline.shapes import parse_shape
from skysim.planners.offline.timed import find_motion, parse_motion
from skysim.planners.readback import describe
from skysim.planners.timed import MotionRequest

_SHAPE_PHRASES = sorted(lx.SHAPE_WORDS, key=lambda p: -len(p.split()))
_SHAPE_VERBS = {*lx.FORM_VERBS, *lx.SHAPE_ADJECTIVES, "fly", "flying", "put", "hover",
                "hovering", "threedim", "on", "spread", "distribute", "lay", "space", "go",
                "outline", "perimeter", "keep", "spell", "write", "draw", "display", "show",
                "gather", "round", "assemble", "regroup", "edge", "plane", "generate",
                "produce", "floating", "sitting", "apex", "tip", "reshape", "hanging", "lying",
                "starting", "change", "turn", "transform", "straighten", "stack", "stand",
                "upright", "fill", "climbs", "rises", "rising", "slopes", "sloping", "huddle"}
"""Words a shape command may use around its shape: "fly in a ring", "a regular polygon"."""
_ROW_OF = {"bottom", "top", "lowest", "highest", "first", "last", "front", "back", "each",
           "every", "middle"}
_NEW_MARKERS = {"a", "an", "into", "in", "as", "of", *lx.FORM_VERBS}


@dataclass(frozen=True)
class ParseResult:
    """A parsed command: the spec, the parser's assumptions and warnings, drones said."""

    spec: FormationSpec | RelativeSpec | MotionRequest
    notes: tuple[str, ...] = ()
    warnings: tuple[str, ...] = ()
    drones: int | None = None
    bottom: float | None = None
    """Height of the formation's lowest drone, m, when the command said it."""
    heights: tuple[float, float] | None = None
    """(lowest, highest) m: a flat figure whose heights rise around it ("heights from ...")."""

    def spec_dict(self) -> dict[str, object]:
        """The spec's JSON form, with ``kind`` ("shape" or "relative")."""
        if isinstance(self.spec, FormationSpec):
            return {"kind": "shape", **self.spec.to_dict()}
        return self.spec.to_dict()


@dataclass(frozen=True)
class ShapeMention:
    """A shape word at token ``index``; ``reference`` when it names the current formation."""

    index: int
    word: str
    shape: str
    reference: bool

    @property
    def end(self) -> int:
        """The token index just after the shape's words."""
        return self.index + len(self.word.split())


def parse_command(text: str) -> FormationSpec | RelativeSpec | MotionRequest:
    """What ``text`` asks for; raises `CommandNotUnderstood` (see `parse`)."""
    return parse(text).spec


def parse(text: str) -> ParseResult:
    """Parse ``text`` (at most 1000 characters) into a spec plus notes and warnings."""
    if not isinstance(text, str) or not text.strip():
        raise CommandNotUnderstood("empty command; try e.g. " + ", ".join(lx.EXAMPLES[:3]))
    words = scan(text)
    check_intent(words)
    compass = sorted(words.words() & lx.COMPASS_WORDS)
    if compass:
        raise CommandNotUnderstood(
            f"'{compass[0]}' is a compass direction, but the world frame has no declared "
            "north (X is forward, Y left, Z up): say forward, back, left or right. Try "
            + ", ".join(lx.EXAMPLES))
    chained = next((w for w in lx.SEQUENCE_WORDS if words.has(w)), None)
    if chained is not None:
        raise CommandNotUnderstood(f"one command at a time, please ('{chained}' chains "
                                   "several); send each step as its own command")
    result = _interpret(words)
    check_coverage(words, describe(result.spec_dict()))
    return result


def _interpret(words: Scan) -> ParseResult:
    """The spec, marking on ``words`` every token it used."""
    halt = halt_span(words)
    if halt is not None and (len(halt) > 1 or words.word(halt[0]) in ("cancel", "abort")):
        words.use(*halt)
        use_action_words(words, "hold")
        said = " ".join(words.word(i) for i in halt)
        return ParseResult(RelativeSpec("hold"), (f"read '{said}' as: hold position",))
    mentions = find_shapes(words)
    new = [m for m in mentions if not m.reference]
    motion = find_motion(words)
    if motion is not None:
        return _motion_result(words, motion, mentions)
    action = find_action(words)
    if new or (mentions and action is None):
        if new:  # "turn the circle into a grid": the circle is the one flying now
            _use_current(words, [m for m in mentions if m.reference])
        return _shape_result(words, new or mentions)
    if action is not None:
        _use_current(words, mentions)  # "rotate the circle": the formation flying now
        notes: list[str] = []
        return ParseResult(parse_relative(words, action, notes), tuple(notes))
    implied = _implied_shape(words)
    if implied is not None:
        return _shape_result(words, [ShapeMention(-1, implied, implied, False)])
    raise CommandNotUnderstood(_refusal(words))


def _motion_result(words: Scan, motion: str, mentions: list[ShapeMention]) -> ParseResult:
    """A moving formation: the one flying now ("spin the circle"), never a new shape."""
    new = [m for m in mentions if not m.reference]
    if new:
        raise CommandNotUnderstood(f"a {motion} moves the formation flying now, but the "
                                   f"command also names a new {new[0].shape}: form it first, "
                                   f"then move it ('form a {new[0].word}, then spin it for "
                                   "10 s')")
    _use_current(words, mentions)
    notes: list[str] = []
    return ParseResult(parse_motion(words, motion, notes), tuple(notes))


def find_shapes(words: Scan) -> list[ShapeMention]:
    """Every shape word or phrase, longest phrases first, no token used twice."""
    taken: set[int] = set()
    found = []
    for phrase in _SHAPE_PHRASES:
        length = len(phrase.split())
        for i in words.find(phrase):
            span = set(range(i, i + length))
            if span & taken or _not_a_shape(words, i, phrase):
                continue
            taken |= span
            found.append(ShapeMention(i, phrase, lx.SHAPE_WORDS[phrase], _is_reference(words, i)))
    return sorted(found, key=lambda m: m.index)


def _not_a_shape(words: Scan, i: int, phrase: str) -> bool:
    """"5 row(s)" is a count, "cubic lattice" a cube."""
    if phrase in ("row", "column") and i > 0 and words.tokens[i - 1].value is not None:
        return True
    if phrase in ("row", "column", "line") and words.word(i - 1) in _ROW_OF:
        return True  # "the bottom row at 1 m" is part of a grid
    if phrase == "number":  # "the number 2" is a digit; "the number of drones" is not
        nxt = words.tokens[i + 1] if i + 1 < len(words.tokens) else None
        return nxt is None or nxt.value is None
    return phrase == "lattice" and words.word(i - 1) in ("cube", "cubic")


def _is_reference(words: Scan, i: int) -> bool:
    """"the circle", "this grid": the formation flying now, not a new one ("the letter H"
    is always new)."""
    if lx.SHAPE_WORDS.get(words.word(i)) == "letter":
        return False
    for j in range(i - 1, max(i - 5, -1), -1):
        word = words.word(j)
        if word in _NEW_MARKERS:
            return False
        if word in lx.REFERENCE_WORDS:
            return True
    return False


def _use_current(words: Scan, mentions: list[ShapeMention]) -> None:
    """Mark the mentions that name the formation flying now ("the circle") as used."""
    for mention in mentions:
        if _names_current(words, mention.index):
            words.use_span(mention.index, mention.end)


def _names_current(words: Scan, i: int) -> bool:
    """"the circle", "your current grid", "this whole formation": right before the shape."""
    j = i - 1
    while words.word(j) in ("current", "existing", "whole", "entire", "same", "present"):
        j -= 1
    return words.word(j) in lx.REFERENCE_WORDS


def _shape_result(words: Scan, mentions: list[ShapeMention]) -> ParseResult:
    if len({m.shape for m in mentions}) > 1:  # "a heart on a vertical wall": the wall is a plane
        mentions = [m for m in mentions if m.word != "wall"] or mentions
    ranked = sorted(mentions, key=lambda m: lx.SHAPE_PRIORITY.index(m.shape))
    chosen = ranked[0]
    _check_one_shape(words, mentions, chosen)
    for mention in mentions:
        words.use_span(mention.index, mention.end)
    words.use(*(i for i, t in enumerate(words.tokens) if t.text in _SHAPE_VERBS))
    for phrase in ("out of", "made of", "made up of", "consisting of", "lay out", "apex up",
                   "spread out into", "fan out into", "open up into", "open out into",
                   "in the sky", "in the air", "into a", "into an",
                   "tip up", "point up", "start as", "start in", "begin as"):
        words.use_phrase(phrase)
    spec, draft = parse_shape(words, chosen.shape, chosen.word)
    others = sorted({m.word for m in ranked if m.shape != chosen.shape})
    if others:
        draft.notes.insert(0, f"read the shape as a {chosen.shape} "
                              f"('{', '.join(others)}' taken as describing it)")
    if draft.bottom is not None and (spec.altitude is not None or spec.center[2] is not None):
        raise CommandNotUnderstood("both a height for the whole formation and one for its "
                                   "bottom: give one")
    if draft.heights is not None and (spec.altitude is not None or draft.bottom is not None):
        raise CommandNotUnderstood("both a height range and one height: give one")
    return ParseResult(spec, tuple(draft.notes), tuple(draft.warnings), draft.drones,
                       draft.bottom, draft.heights)


def _check_one_shape(words: Scan, mentions: list[ShapeMention], chosen: ShapeMention) -> None:
    """A second shape may only describe the chosen one ("square pyramid", "ring formation",
    "line up in a grid"); "a circle and a line" is two formations and is refused."""
    for other in mentions:
        end = other.end
        label = f"{other.word} {words.word(end)}" in lx.PREFIX_ROLES  # "ring radius"
        if other.shape == chosen.shape or other.word in ("line up", "wall") or label:
            continue  # "a heart on a vertical wall": the wall is the plane
        between = {words.word(j) for j in range(min(end, chosen.index), max(end, chosen.index))}
        if other.index < chosen.index and between <= {"", "-", "shaped", "based"}:
            continue  # an adjective right before the chosen shape
        raise CommandNotUnderstood(f"understood both a {chosen.shape} and a {other.shape}: one "
                                   "formation at a time (for one after the other, say 'then')")


def _implied_shape(words: Scan) -> str | None:
    """"5 rows and 6 columns" is a grid, "a 7-sided shape" a polygon, "5 points" a star."""
    roles = {b.role for b in bind(words, frozenset())}
    if roles & {"rows", "cols"}:
        return "grid"
    if "sides" in roles:
        return "polygon"
    if "points" in roles and ("shape" in words.words() or "pointed" in words.words()):
        return "star"
    return None


def _refusal(words: Scan) -> str:
    """One line: what was understood, why that is not enough, and what works."""
    got = _understood(words)
    unsupported = sorted(words.words() & lx.UNSUPPORTED_SHAPES)
    if unsupported:
        reason = (f"'{unsupported[0]}' is not a formation I can fly (shapes: circle, line, "
                  "grid, polygon, star, sphere, cube, tree, pyramid, helix, V)")
    elif got:
        reason = f"understood {' and '.join(got)} but no shape or action"
    else:
        reason = "found no shape or action in it"
    return f"could not understand the command: {reason}. Try {', '.join(lx.EXAMPLES)}"


def _understood(words: Scan) -> list[str]:
    said = []
    for q in words.quantities[:3]:
        if q.dim == "length":
            said.append(f"a size of {q.value:g} m")
        elif q.dim in ("angle", "turn"):
            said.append(f"an angle of {q.value * (360 if q.dim == 'turn' else 1):g} degrees")
        else:
            said.append(f"the number {q.value:g}")
    directions = sorted(words.words() & set(lx.DIRECTIONS))
    if directions:
        said.append(f"the direction '{directions[0]}'")
    return said
