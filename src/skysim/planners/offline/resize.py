"""Resizing the current formation: by a factor ("twice as big", "shrink by 50%") or to a
measure of it ("increase the radius to 3 m", "make it 1 m wider", "set the spacing to 2 m")."""

from __future__ import annotations

from skysim.errors import CommandNotUnderstood
from skysim.planners.offline import lexicon as lx
from skysim.planners.offline.quantities import Quantity, Scan
from skysim.planners.offline.relative_spec import RelativeSpec, length_m

DEFAULT_GROW = 1.5


MEASURES = {"length": "width", "distance": "spacing", "radius": "radius", "radii": "radius",
            "diameter": "diameter", "wider": "width",
            "narrower": "width", "width": "width", "wide": "width", "across": "width",
            "spacing": "spacing", "apart": "spacing", "gap": "spacing", "gaps": "spacing",
            "distance between": "spacing", "separation": "spacing", "between drones": "spacing",
            "between them": "spacing", "between each": "spacing",
            "tighter": "spacing", "looser": "spacing"}
"""Words naming a size of the current formation, and the measure each names."""


def scaling(scan: Scan, notes: list[str]) -> RelativeSpec:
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
    if "spread" in scan.words():
        scan.use_phrase("out")
    if scan.words() & {"gaps", "gap", "distance", "spacing"}:
        scan.use_phrase("between")
    down, up = scan.use_phrase("down"), scan.use_phrase("up")  # "scale down", "tighten up"
    shrink = shrink or down or (up and "tighten" in scan.words())
    grow = grow or (up and "tighten" not in scan.words())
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
        by = scan.word(q.start - 1) == "by" or scan.matches(q.start - 2, "by a") or \
            scan.word(q.end) in _COMPARATIVES  # "a third smaller" is 2/3, not 1/3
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
    for phrase in ("a bit", "a little", "slightly", "a touch"):
        scan.use_phrase(phrase)
    lead = {scan.word(j) for j in range(max(q.start - 5, 0), q.start)}
    scan.use(*(j for j in range(max(q.start - 5, 0), q.start) if scan.word(j) == "up"))
    comparative = scan.word(q.end) in _COMPARATIVES  # "1 m wider"
    if not ("by" in lead or comparative):
        return RelativeSpec("scale", measure=measure, target=length_m(q, measure))
    delta = length_m(q, f"change of {measure}")
    if shrink:
        delta = -delta
    elif not grow:
        raise CommandNotUnderstood(f"say whether the {measure} should grow or shrink by "
                                   f"{q.value:g} m")
    return RelativeSpec("scale", measure=measure, change=delta)
