"""What each quantity in a command means: a centre point, rows x columns, or a labelled role.

Works on a `Scan`. Labels come from the tables in `lexicon`: a word before the number
("radius of 2 m"), a word after it ("3 m across"), or a count noun ("5 points").
"""

from __future__ import annotations

from dataclasses import dataclass

from skysim.planners.offline import lexicon as lx
from skysim.planners.offline.quantities import Quantity, Scan

Point = tuple[float | None, float | None, float | None]
_AXIS_INDEX = {"x": 0, "y": 1, "z": 2}
_POSTFIX = sorted(lx.POSTFIX_ROLES, key=lambda p: -len(p.split()))
_ARTICLES = {"a", "an", "the"}


@dataclass(frozen=True)
class Bound:
    """A quantity and the role its wording gives it.

    role: a key of the role tables ("radius", "spacing", "points", ...) or None when
        nothing labels it. after_at: the quantity or its label follows "at" ("at 2 m",
        "at a height of 2 m"), which makes heights altitudes.
    """

    quantity: Quantity
    role: str | None
    after_at: bool = False
    label: tuple[int, ...] = ()
    """Token indices of the words that gave the role (used along with the quantity)."""

    def use(self, scan: Scan) -> None:
        """Mark the quantity and its label words as used."""
        scan.use_quantity(self.quantity)
        scan.use(*self.label)


@dataclass(frozen=True)
class PointMatch:
    """A point written in the command, the quantities it used and how it was read."""

    point: Point
    used: frozenset[int]
    note: str | None = None
    tokens: frozenset[int] = frozenset()
    """Every token of the point as written: brackets, commas, lead words, numbers."""


def find_point(scan: Scan) -> PointMatch | None:
    """A centre or target point: "(1, 2, 3)", "x=1 y=2", "centered at 1, 2", "the origin"."""
    for finder in (_bracketed, _axis_values, _lead_list, _origin):
        match = finder(scan)
        if match is not None:
            return _with_z(scan, match) if finder is not _axis_values else match
    return None


def _with_z(scan: Scan, match: PointMatch) -> PointMatch:
    """"centred at (1, -0.5) with z = 1.75 m": a separate z joins a point given without one."""
    axes = _axis_values(scan)
    if match.point[2] is not None or axes is None or axes.point[2] is None or any(
            c is not None for c in axes.point[:2]):
        return match
    return PointMatch((match.point[0], match.point[1], axes.point[2]), match.used | axes.used,
                      match.note, match.tokens | axes.tokens)


def coordinate(q: Quantity | None) -> Quantity | None:
    """``q`` when it can be a coordinate (a length or a bare number), else None."""
    return q if q is not None and q.dim in (None, "length") else None


def _number_list(scan: Scan, i: int) -> tuple[list[Quantity], int]:
    """Quantities separated by commas starting at token ``i``; returns them and the end."""
    found: list[Quantity] = []
    while len(found) < 3:
        q = coordinate(scan.quantity_at(i))
        if q is None:
            break
        found.append(q)
        i = q.end
        nxt = coordinate(scan.quantity_at(i + 1))
        if scan.word(i) != "," or nxt is None or _labelled(scan, nxt):
            break
        i += 1
    return found, i


def _labelled(scan: Scan, q: Quantity) -> bool:
    """"at 1 m, 1 m spacing": the second number has a label of its own, so no list."""
    return scan.word(q.end) in lx.POSTFIX_ROLES or scan.word(q.end) in lx.COUNT_NOUNS


def _point_of(values: list[Quantity]) -> Point:
    z = values[2].value if len(values) > 2 else None
    return (values[0].value, values[1].value, z)


def _bracketed(scan: Scan) -> PointMatch | None:
    for i, tok in enumerate(scan.tokens):
        if tok.text in ("(", "["):
            found, end = _number_list(scan, i + 1)
            if len(found) >= 2 and scan.word(end) in (")", "]"):
                return PointMatch(_point_of(found), frozenset(q.start for q in found),
                                  tokens=frozenset(range(_lead_start(scan, i), end + 1)))
    return None


_LEAD_WORDS = {"centered", "centred", "center", "centre", "at", "around", "about", "on",
               "to", "the", "point", "location", "coordinates", "position", "over", "its",
               "with", "a", "an", "of", "centroid", "middle", "spot"}


def _lead_start(scan: Scan, i: int) -> int:
    """Where the words that introduce a point ending before token ``i`` start."""
    while i > 0 and scan.word(i - 1) in _LEAD_WORDS:
        i -= 1
    return i


def _axis_values(scan: Scan) -> PointMatch | None:
    point: list[float | None] = [None, None, None]
    used = set()
    tokens: set[int] = set()
    said: dict[int, set[float]] = {}
    for i, tok in enumerate(scan.tokens):
        if tok.text in _AXIS_INDEX:
            j = i + 1 if scan.word(i + 1) not in ("=", ":") else i + 2
            q = coordinate(scan.quantity_at(j))
            if q is not None:
                said.setdefault(_AXIS_INDEX[tok.text], set()).add(q.value)
    for i, tok in enumerate(scan.tokens):
        if tok.text not in _AXIS_INDEX or len(said.get(_AXIS_INDEX[tok.text], ())) != 1:
            continue  # "from z = 1 m to z = 4 m" is a range (``ranges``), not a point
        if tok.text == "z" and scan.word(i - 1) == "at" and "bottom" in (
                lx.PREFIX_ROLES.get(scan.word(i - 2)),
                lx.PREFIX_ROLES.get(f"{scan.word(i - 3)} {scan.word(i - 2)}")):
            continue  # "lowest row at z = 1 m": the bottom's height, not the centre's
        j = i + 1 if scan.word(i + 1) not in ("=", ":") else i + 2
        q = coordinate(scan.quantity_at(j))
        if q is not None:
            point[_AXIS_INDEX[tok.text]] = q.value
            used.add(q.start)
            tokens.update(range(i, q.end))
            tokens.update(k for k in (i - 1, q.end) if scan.word(k) in (",", "and"))
    if not used:
        return None
    first = min(tokens)
    tokens.update(range(_lead_start(scan, first), first))
    return PointMatch((point[0], point[1], point[2]), frozenset(used), tokens=frozenset(tokens))


def _lead_list(scan: Scan) -> PointMatch | None:
    for lead in lx.CENTRE_LEADS:
        for i in scan.find(lead):
            start = i + len(lead.split())
            start += 1 if scan.word(start) in _ARTICLES else 0
            found, end = _number_list(scan, start)
            if lead == "at" and any(q.dim == "length" for q in found):
                continue  # "at 2 m, 3 m out": heights and sizes, not x, y
            if len(found) >= 2:
                return PointMatch(_point_of(found), frozenset(q.start for q in found),
                                  tokens=frozenset(range(_lead_start(scan, i), end)))
    return None


def _origin(scan: Scan) -> PointMatch | None:
    for phrase in lx.ORIGIN_PHRASES:
        words = phrase.replace("zero", "#").split()
        for i in scan.find(words[0]):
            if not all(_token_matches(scan, i + k, w) for k, w in enumerate(words)):
                continue
            used = frozenset(i + k for k, w in enumerate(words) if w == "#")
            note = f"read '{phrase}' as centred on x = y = 0 (the workspace centre)"
            span = frozenset(range(_lead_start(scan, i), i + len(words)))
            return PointMatch((0.0, 0.0, None), used, note, span)
    return None


def _token_matches(scan: Scan, i: int, word: str) -> bool:
    if word == "#":
        return 0 <= i < len(scan.tokens) and scan.tokens[i].value == 0
    return scan.word(i) == word


def find_grid(scan: Scan) -> tuple[list[int], frozenset[int]]:
    """Counts written "5 by 6" (or "5x6", "3x3x3"): the counts and the quantities used."""
    for q in scan.quantities:
        counts = [q]
        while scan.word(counts[-1].end) == "by":
            nxt = scan.quantity_at(counts[-1].end + 1)
            if nxt is None or not nxt.is_count():
                break
            counts.append(nxt)
        if len(counts) >= 2 and q.is_count():
            return [int(c.value) for c in counts], frozenset(range(q.start, counts[-1].end))
    return [], frozenset()


def bind(scan: Scan, used: frozenset[int]) -> list[Bound]:
    """A `Bound` for every quantity not in ``used`` (token starts).

    A label word between two quantities goes to the one before it when that one has no
    label of its own: in "at 2 m altitude 3 m radius", "altitude" labels the 2 m.
    """
    inside = {i for q in scan.quantities for i in range(q.start, q.end)}
    pending = [q for q in scan.quantities if q.start not in used]
    before = {q.start: _prefix(scan, q, inside) for q in pending}
    after = {q.start: _postfix(scan, q, inside) for q in pending}
    counts = {q.start: _count(scan, q) for q in pending}
    # "at 3 m radius 2": "radius" labels the 2, which has no label after it; in "at 2 m
    # altitude 3 m radius" the 3 m has its own, so "altitude" goes to the 2 m
    prefixes = {before[q.start][2][-1] for q in pending
                if before[q.start][2] and after[q.start][0] is None}
    claimed = {after[q.start][1][-1] for q in pending if counts[q.start] is None
               and before[q.start][0] is None and after[q.start][0] is not None
               and not (before[q.start][1] and after[q.start][1][-1] in prefixes)}
    out = []
    for q in pending:
        role, after_at, label = before[q.start]
        if label and label[-1] in claimed:
            role, label = None, ()
        if counts[q.start] is not None:
            of_you = (q.end, q.end + 1, q.end + 2) if scan.word(q.end) == "of" else (q.end,)
            out.append(Bound(q, counts[q.start], after_at, of_you))
        elif role is not None:
            pair = {after[q.start][0], role}  # "spaced 1.2 m apart": both label it
            same = pair <= {"altitude", "height"} or pair <= {"base", "side"} or len(pair) == 1
            out.append(Bound(q, role, after_at, label + (after[q.start][1] if same else ())))
        elif after_at and after[q.start][1][-1] in prefixes:
            out.append(Bound(q, None, after_at))  # "at 3 m radius 2": the label is the 2's
        else:
            out.append(Bound(q, after[q.start][0], after_at, after[q.start][1]))
    return out


def _count(scan: Scan, q: Quantity) -> str | None:
    if q.dim == "turn":
        return "turns"
    if q.bare and scan.word(q.end) in lx.COUNT_NOUNS:
        return lx.COUNT_NOUNS[scan.word(q.end)]
    if q.bare and scan.word(q.end) == "concentric" and scan.word(q.end + 1) in lx.COUNT_NOUNS:
        return "rings"  # "two concentric rings"
    if q.bare and scan.word(q.end) == "of" and scan.word(q.end + 1) in ("you", "us", "them"):
        return "drones" if q.is_count() else "subset"  # "the eight of you", "half of you"
    j = q.end + (1 if scan.word(q.end) == "of" else 0)
    if q.bare and scan.word(j) in ("the", "your", "our") and scan.word(j + 1) in lx.COUNT_NOUNS \
            and lx.COUNT_NOUNS[scan.word(j + 1)] == "drones":
        return "subset"  # "half the drones", "3 of the drones"
    if q.is_count() and scan.word(q.start - 1) == "of" and scan.word(q.start - 2) in \
            lx.SHAPE_WORDS and scan.word(q.end) in ("", ",", ".", "drones", "at", "with"):
        return "drones"  # "a grid of 16"
    return None


def _prefix(scan: Scan, q: Quantity, inside: set[int]
            ) -> tuple[str | None, bool, tuple[int, ...]]:
    """The label before ``q`` (skipping fillers), whether "at" comes before it, its tokens."""
    j = q.start - 1
    while j >= 0 and j not in inside:
        word, pair = scan.word(j), f"{scan.word(j - 1)} {scan.word(j)}"
        if pair == "rows of":
            return "cols", False, (j - 1, j)
        if pair in lx.PREFIX_ROLES:
            return lx.PREFIX_ROLES[pair], _at_before(scan, j - 2), (j - 1, j)
        if word in lx.PREFIX_ROLES:
            centre = (j - 2, j - 1) if scan.word(j - 1) == "at" and scan.word(j - 2) in (
                "centre", "center", "centred", "centered", "middle") else ()
            return lx.PREFIX_ROLES[word], _at_before(scan, j - 1), (*centre, j)
        if word in ("=", ":") and scan.word(j - 1) == "z":  # "bottom at z = 1 m"
            j -= 2
            continue
        if word == "at":  # "middle at 3 m": the centre's altitude; "bottom row at 1 m"
            pair = f"{scan.word(j - 2)} {scan.word(j - 1)}"
            glue = tuple(range(j, q.start))  # "at", or "at z ="
            if lx.PREFIX_ROLES.get(pair) == "bottom":
                return "bottom", True, (j - 2, j - 1, *glue)
            if lx.PREFIX_ROLES.get(scan.word(j - 1)) == "bottom":
                return "bottom", True, (j - 1, *glue)
            lead = scan.word(j - 1) in ("middle", "centre", "center", "centred", "centered")
            return ("altitude" if lead else None), True, ((j - 1,) if lead else ())
        if word not in lx.FILLERS:
            break
        j -= 1
    return None, False, ()


def _at_before(scan: Scan, j: int) -> bool:
    while scan.word(j) in _ARTICLES:
        j -= 1
    return scan.word(j) == "at"


def _postfix(scan: Scan, q: Quantity, inside: set[int]) -> tuple[str | None, tuple[int, ...]]:
    """The label after ``q`` ("3 m across", "2 m in radius") and its tokens."""
    j = q.end
    for _ in range(3):
        if j in inside:
            break
        for phrase in _POSTFIX:
            if scan.matches(j, phrase):
                return lx.POSTFIX_ROLES[phrase], tuple(range(j, j + len(phrase.split())))
        if scan.word(j) not in ("in", "of", "the"):
            break
        j += 1
    return None, (-2,)
