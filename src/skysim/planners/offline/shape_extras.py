"""Shape wording beyond one labelled number: "4 m by 2 m", "the letter H", two ring radii,
"4 m along x", height ranges ("a helix from 1 m up to 4 m") and size words ("a big circle").

Each reader takes the `Scan` and the shape's draft (``shapes.ShapeDraft``), sets what it
read and marks the words it used.
"""

from __future__ import annotations

from typing import Any

from skysim.errors import CommandNotUnderstood
from skysim.planners.offline import lexicon as lx
from skysim.planners.offline.quantities import Quantity, Scan
from skysim.planners.offline.ranges import HEIGHT_WORDS, find_range

_BY_PARAMS = {"rectangle": ("length", "width"), "ellipse": ("width", "depth")}
_TEXT_LEADS = {"letter", "letters", "digit", "digits", "number", "word", "spell", "write",
               "text"}
_GLYPHS = set("abcdefghijklmnopqrstuvwxyz0123456789")


def read_dimensions(scan: Scan, draft: Any) -> frozenset[int]:
    """"a rectangle of 4 m by 2 m": two sizes; elsewhere an overall size is refused."""
    for q in scan.quantities:
        nxt = scan.quantity_at(q.end + 1)
        if scan.word(q.end) != "by" or nxt is None or "length" not in (q.dim, nxt.dim) or \
                q.dim not in (None, "length") or nxt.dim not in (None, "length"):
            continue  # "4 m by 2 m", "4 by 2 m"
        if draft.shape not in _BY_PARAMS:
            raise CommandNotUnderstood(
                f"understood a {draft.shape} of {q.value:g} m by ... but an overall size is "
                "not supported; give rows and columns and a spacing (e.g. 'a 5x6 grid 1 m "
                "apart')")
        first, second = _BY_PARAMS[draft.shape]
        draft.set(first, _positive(q))
        draft.set(second, _positive(nxt))
        draft.notes.append(f"read '{q.value:g} m by {nxt.value:g} m' as {first} × {second}")
        scan.use_span(q.start, nxt.end)
        return frozenset({q.start, nxt.start})
    return frozenset()


_AXIS_SIZES = {"rectangle": {"x": "length", "y": "width"}, "ellipse": {"x": "depth", "y": "width"}}
_SIZE_LABELS = ("long", "wide", "deep", "across", "in length", "in width")


def read_axis_sizes(scan: Scan, draft: Any) -> frozenset[int]:
    """"4 m along x and 2 m along y", "6 m long in x": each size goes to its axis."""
    table = _AXIS_SIZES.get(draft.shape)
    if table is None:
        return frozenset()
    used = set()
    for q in scan.quantities:
        j = q.end
        label = next((p for p in _SIZE_LABELS if scan.matches(j, p)), None)
        j += len(label.split()) if label else 0
        if scan.word(j) not in ("along", "in", "on") or scan.word(j + 1) not in table:
            continue
        k = j + 2 if scan.word(j + 2) not in ("axis", "direction") else j + 3
        draft.set(table[scan.word(j + 1)], _positive(q))
        scan.use_span(q.start, k)
        used.add(q.start)
    return frozenset(used)


def _positive(q: Quantity) -> float:
    if q.dim not in (None, "length") or not q.value > 0:
        raise CommandNotUnderstood(f"a size must be a positive length, got {q.value:g}")
    return q.value


def read_text(scan: Scan, draft: Any) -> frozenset[int]:
    """The characters of "the letter H", "the digit 8", "spell HI" (A–Z, 0–9)."""
    for i, tok in enumerate(scan.tokens):
        if tok.text not in _TEXT_LEADS:
            continue
        j, single = i + 1, None
        while scan.word(j) in ("the", "a", "an", "out", "capital") or scan.word(j) in _TEXT_LEADS:
            single = j if len(scan.word(j)) == 1 else single
            j += 1
        text, used = _glyphs(scan, j)
        if not text and single is not None:  # "spell out a capital A": the A is the last "a"
            text, used, j = scan.word(single), [single], single
        if text:
            draft.params["text"] = text.upper()
            draft.notes.append(f"drawing '{text.upper()}' as block outlines")
            scan.use(i, *range(i + 1, j), *used)
            return frozenset(used)
    raise CommandNotUnderstood("understood letters but not which; say e.g. 'the letter H' or "
                               "'spell HI' (A–Z and 0–9)")


def _glyphs(scan: Scan, j: int) -> tuple[str, list[int]]:
    tok = scan.tokens[j] if j < len(scan.tokens) else None
    if tok is None:
        return "", []
    if tok.value is not None and float(tok.value).is_integer() and 0 <= tok.value < 1e6:
        return str(int(tok.value)), [j]
    if tok.text.isalpha() and len(tok.text) <= 8 and set(tok.text) <= _GLYPHS:
        original = scan.text.lower()
        if len(tok.text) == 1 or f" {tok.text}" in f" {original}":
            return tok.text, [j]
    return "", []


def add_ring_radius(draft: Any, value: float) -> bool:
    """A second radius for concentric rings: "rings of radius 2 m and 4 m"."""
    radius = draft.params.pop("radius", None)
    radii = list(draft.params.pop("radii", ()) or ([] if radius is None else [radius]))
    if not radii or value in radii:
        if radius is not None:
            draft.params["radius"] = radius
        return False
    draft.params["radii"] = tuple(sorted([*radii, value]))
    return True


def read_size_word(scan: Scan, draft: Any) -> str | None:
    """"a big circle": a size relative to the swarm and the fence, when none was given."""
    said = set()
    for phrase, size in lx.SIZE_ADJECTIVES.items():  # longest phrases first
        length = len(phrase.split())
        for i in scan.find(phrase):
            if not scan.used & set(range(i, i + length)):
                scan.use_span(i, i + length)
                said.add(size)
    if len(said - {None}) > 1:
        raise CommandNotUnderstood(f"asked for sizes {' and '.join(sorted(said - {None}))} "
                                   "at once")
    size = next(iter(said - {None}), None)
    if size is not None and any(key in draft.params for key in _SIZES):
        draft.notes.append(f"'{size}' said along with a size: the size given is flown")
    return size


_SIZES = {"radius", "side", "length", "spacing", "outer_radius", "height", "base",
          "base_radius", "width", "depth", "size", "major_radius", "radii"}


def read_range(scan: Scan, draft: Any) -> frozenset[int]:
    """"a tree from 1 m up to 4 m": base and height; "a sphere between 1 and 4 m": its size."""
    found = find_range(scan)
    if found is None:
        return frozenset()
    before = scan.word(min(found.tokens) - 1)
    if scan.word(min(found.tokens)) in ("from", "between") and lx.PREFIX_ROLES.get(
            before, "altitude") not in ("altitude", "height"):
        raise CommandNotUnderstood(f"understood a {draft.shape} with a {before} from "
                                   f"{found.low:g} to {found.high:g} m: give one {before}")
    span = found.high - found.low
    if draft.shape in ("tree", "pyramid", "helix", "cylinder", "tetrahedron"):
        draft.altitude = found.low
        draft.set("height", span)
    elif draft.shape in ("sphere", "cube", "octahedron"):
        draft.center = (draft.center[0], draft.center[1], (found.low + found.high) / 2)
        draft.set("radius" if draft.shape == "sphere" else "side",
                  span / 2 if draft.shape == "sphere" else span)
    elif draft.shape == "line" and scan.words() & _SLOPES:
        draft.heights = (found.low, found.high)  # "a line climbing from 1 m to 3 m": a slope
    elif draft.shape == "line":
        draft.center = (draft.center[0], draft.center[1], (found.low + found.high) / 2)
        draft.set("length", span)
        draft.vertical = True
    elif draft.shape in _RAMPED:
        draft.heights = (found.low, found.high)  # the heights rise around the figure
        scan.use(*(i for i, t in enumerate(scan.tokens) if t.text in HEIGHT_WORDS))
    else:
        raise CommandNotUnderstood(f"understood a {draft.shape} spanning heights from "
                                   f"{found.low:g} m to {found.high:g} m, but not how a "
                                   f"{draft.shape} spans them")
    draft.notes.append(f"read 'from {found.low:g} m to {found.high:g} m' as the heights it "
                       "spans")
    scan.use(*found.tokens)
    return frozenset(i for i in found.tokens)


_SLOPES = {"climbs", "climbing", "rises", "rising", "slope", "slopes", "sloping", "staircase",
           "stairs", "ramp", "incline", "inclined", "diagonal"}


_RAMPED = {"circle", "polygon", "triangle", "square", "star", "rings", "arc", "ellipse",
           "rectangle", "heart"}
