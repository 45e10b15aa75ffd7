"""Shape wording beyond one labelled number: "4 m by 2 m", "the letter H", two ring radii.

Each reader takes the `Scan` and the shape's draft (``shapes.ShapeDraft``), sets what it
read and marks the words it used.
"""

from __future__ import annotations

from typing import Any

from skysim.errors import CommandNotUnderstood
from skysim.planners.offline.quantities import Quantity, Scan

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
