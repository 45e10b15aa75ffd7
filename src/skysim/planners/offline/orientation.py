"""Which way a shape stands: horizontal or vertical, the plane's normal, a line's heading.

"in the x-z plane", "standing up facing forward", "vertical, facing left", "along the x
axis", "a line pointing forward": each reader marks the words it used.
"""

from __future__ import annotations

from skysim.errors import CommandNotUnderstood
from skysim.planners.offline import lexicon as lx
from skysim.planners.offline.quantities import Scan

_PLANE_NAMES = {"xy": ("horizontal", None), "yx": ("horizontal", None),
                "xz": ("vertical", "y"), "zx": ("vertical", "y"),
                "yz": ("vertical", "x"), "zy": ("vertical", "x")}


_HEADING = {"pointing", "facing", "going", "extending", "running", "heading", "along"}


def orientation(scan: Scan, shape: str) -> tuple[str, str | None]:
    plane, axis = "horizontal", None
    said = {value for phrase, value in sorted(lx.PLANES.items(), key=lambda kv: -len(kv[0]))
            if scan.use_phrase(phrase)}
    if "stand" in scan.words() and "up" in scan.words():  # "stand a triangle up"
        scan.use_phrase("stand")
        scan.use_phrase("up")
        said.add("vertical")
    if len(said) > 1:
        raise CommandNotUnderstood("asked for a figure both vertical and flat")
    plane = said.pop() if said else plane
    for name, (named_plane, normal) in _PLANE_NAMES.items():
        for said in (f"{name} plane", f"{name[0]} {name[1]} plane"):
            if scan.use_phrase(said):
                if plane == "vertical" and named_plane == "horizontal":
                    raise CommandNotUnderstood("asked for a vertical figure in the "
                                               "horizontal x-y plane")
                plane, axis = named_plane, normal
    facing = _facing(scan)
    if facing is not None and shape != "line":
        plane, axis = "vertical", facing
    said = _axis_word(scan)
    if said is not None:
        named, words = said
        if shape in ("line", "helix", "cylinder"):  # the direction or axis itself
            axis = named
        elif plane == "vertical" and named in ("x", "y") and facing is None:
            axis = {"x": "y", "y": "x"}[named]  # "upright along the y axis": it spans y
        else:
            return plane, axis  # an axis word that would change nothing is left unused
        scan.use(*words)
    if shape == "line" and axis is None:
        axis = "z" if plane == "vertical" else _line_heading(scan)
    return plane, axis


_FACING = {"forward": "x", "forwards": "x", "front": "x", "ahead": "x", "back": "x",
           "backward": "x", "backwards": "x", "operator": "x", "me": "x", "left": "y",
           "right": "y", "sideways": "y", "side": "y", "x": "x", "y": "y"}


def _facing(scan: Scan) -> str | None:
    """"facing forward" (normal x), "facing left" (normal y), "perpendicular to the x axis"."""
    wall = scan.use_phrase("like a wall") or scan.use_phrase("wall")
    for lead in ("facing", "faces", "face", "perpendicular to", "normal to", "towards"):
        for i in scan.find(lead):
            j = i + len(lead.split())
            j += 1 if scan.word(j) in ("the", "to") else 0
            if scan.word(j) in _FACING:
                scan.use_span(i, j + 1)
                scan.use(*(k for k in (j + 1,) if scan.word(k) in ("axis", "direction")))
                return _FACING[scan.word(j)]
    return "x" if wall else None


def _axis_word(scan: Scan) -> tuple[str, list[int]] | None:
    """"along the x axis", "in the y direction": the axis and the tokens that named it."""
    for i, tok in enumerate(scan.tokens):
        if tok.text in lx.AXIS_WORDS and i not in scan.used and (
                scan.word(i + 1) in ("axis", "direction") or scan.word(i - 1) in ("along", "to")):
            words = [i, *(k for k in (i + 1,) if scan.word(k) in ("axis", "direction"))]
            lead = i - 2 if scan.word(i - 1) == "the" else i - 1
            words += [k for k in (lead,) if scan.word(k) in _HEADING]
            return lx.AXIS_WORDS[tok.text], words
    return None


_FILE_WORDS = {"astern": "x", "in file": "x", "single file": "x", "one behind the other": "x",
               "in trail": "x", "abreast": "y", "side by side": "y"}
"""A line "astern" (one behind the other) runs forward, X; "abreast" runs left-right, Y."""


def _line_heading(scan: Scan) -> str | None:
    for phrase, axis in _FILE_WORDS.items():
        if scan.use_phrase(phrase):
            return axis
    for i, tok in enumerate(scan.tokens):
        if tok.text in _HEADING or (tok.text == "to" and scan.word(i - 1) == "front"):
            k = i + 1 if scan.word(i + 1) != "the" else i + 2
            vector = lx.DIRECTIONS.get(scan.word(k))
            if vector is not None:
                scan.use(i, k, *(j for j in (i - 1,) if scan.word(j) == "front"))
                return "xyz"[[abs(c) for c in vector].index(1)]
    return None
