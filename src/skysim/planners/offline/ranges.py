"""Height ranges in a command: "from 1 m up to 4 m", "between 1.5 and 3.5 m", "base at 1 m
and top at 3.5 m"."""

from __future__ import annotations

from dataclasses import dataclass

from skysim.planners.offline.quantities import Quantity, Scan
from skysim.planners.offline.roles import coordinate


@dataclass(frozen=True)


class RangeMatch:
    """A height range written in the command: "from 1 m up to 4 m", "between 1.5 and 3.5 m".

    low, high: m; tokens: every token of the phrase (numbers, units, "from", "to", ...).
    """

    low: float
    high: float
    tokens: frozenset[int]


HEIGHT_WORDS = frozenset({"stagger", "vary", "varying", "stack", "spread", "slope", "ramp",
                          "heights", "vertically", "alts", "altitudes", "staggered"})
"""Words that spread heights over a range ("stagger the heights from 1 m to 3 m")."""
_RANGE_LEADS = {"from": ("to", "up to", "until"), "between": ("and",)}


_RANGE_WORDS = {"rising", "climbing", "going", "ranging", "running", "spanning", "stretching",
                "reaching", "heights", "height", "in height", "up", "high"}


def find_range(scan: Scan) -> RangeMatch | None:
    """The first "from A to B" / "between A and B" of two lengths (or bare numbers);
    "from z = 1 m to z = 4 m" too."""
    for lead, joins in _RANGE_LEADS.items():
        for i in scan.find(lead):
            low = coordinate(scan.quantity_at(_skip_z(scan, i + 1)))
            if low is None:
                continue
            for join in joins:
                size = len(join.split())
                gap = _end_words(scan, low.end)  # "from 1 m at one end to 3 m at the other"
                high = coordinate(scan.quantity_at(_skip_z(scan, low.end + gap + size)))
                if scan.matches(low.end + gap, join) and high is not None:
                    unit_given = low.dim == "length" or high.dim == "length"
                    if unit_given and low.value != high.value:
                        return _range(scan, i, low, high)
    for low in scan.quantities:  # "helix 1 m to 4.5 m"
        for join in ("to", "up to"):
            high = coordinate(scan.quantity_at(low.end + len(join.split())))
            if low.dim in (None, "length") and scan.matches(low.end, join) and \
                    high is not None and high.dim == "length" and low.value < high.value:
                return _range(scan, low.start, low, high)
    return _ends(scan)


_LOW_ENDS = {"base", "bottom", "lowest", "foot"}


_HIGH_ENDS = {"top", "tip", "apex", "peak", "highest", "summit"}


def _ends(scan: Scan) -> RangeMatch | None:
    """"base at 1 m and top at 3.5 m", "tip is at 4 m and base is at 1 m"."""
    found: dict[str, tuple[Quantity, set[int]]] = {}
    for q in scan.quantities:
        if q.dim != "length" or scan.word(q.start - 1) != "at":
            continue
        j = q.start - 2
        while scan.word(j) in ("is", "its", "the", "whose", "sits", "lies"):
            j -= 1
        end = "low" if scan.word(j) in _LOW_ENDS else "high" if scan.word(j) in _HIGH_ENDS \
            else None
        if end is not None and end not in found:
            found[end] = (q, set(range(j, q.end)))
    if "high" in found and "low" not in found:  # "tip at 4 m, base radius 2 m at 1 m"
        base = next((q for q in scan.quantities if q.dim == "length" and q.start not in
                     found["high"][1] and scan.word(q.start - 1) == "at"), None)
        if base is not None:
            found["low"] = (base, {q for q in range(base.start - 1, base.end)})
    if len(found) < 2 or not found["low"][0].value < found["high"][0].value:
        return None
    (low, low_words), (high, high_words) = found["low"], found["high"]
    return RangeMatch(low.value, high.value, frozenset(low_words | high_words))


_END_PHRASES = ("at # end", "at the bottom", "at the base", "at the back", "at the start",
                "on one side", "at the low end")


def _end_words(scan: Scan, j: int) -> int:
    """How many tokens of "at one end" (and the like) start at ``j``."""
    return next((len(p.split()) for p in _END_PHRASES if scan.matches(j, p)), 0)


def _skip_z(scan: Scan, j: int) -> int:
    """Past "z =" or "z:" at token ``j``."""
    if scan.word(j) == "z" and scan.word(j + 1) in ("=", ":"):
        return j + 2
    return j


def _range(scan: Scan, i: int, low: Quantity, high: Quantity) -> RangeMatch:
    tokens = set(range(i, high.end))
    for phrase in ("at the other end", "at the other", "on the other side", "at the top",
                   "at the far end",
                   "at the front", "at the tip", "at the end"):
        if scan.matches(high.end, phrase):
            tokens.update(range(high.end, high.end + len(phrase.split())))
    for j in (i - 1, i - 2, high.end, high.end + 1):
        if scan.word(j) in _RANGE_WORDS or scan.word(j) in ("in", "of"):
            tokens.add(j)
    if scan.word(i + 1 + (low.end - low.start)) == "up":
        tokens.add(low.end)
    a, b = sorted((low.value, high.value))
    return RangeMatch(a, b, frozenset(tokens))
