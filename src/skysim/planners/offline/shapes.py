"""Shape commands -> `FormationSpec`: which shape, its parameters (SI), centre, altitude, plane.

Parameters are named as ``skysim.formations.shapes`` keywords: "diameter 4 m" becomes
``radius=2.0``, "3 m across" a sphere's ``radius=1.5``, "3 m tall" a tree's ``height=3.0``;
"at height 2 m" is ``altitude=2.0``, never ``params["height"]``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from skysim.errors import CommandNotUnderstood
from skysim.formations.layout import FormationSpec
from skysim.planners.offline import lexicon as lx
from skysim.planners.offline.orientation import orientation
from skysim.planners.offline.quantities import Quantity, Scan
from skysim.planners.offline.roles import Bound, bind, find_grid, find_point
from skysim.planners.offline.shape_extras import (
    add_ring_radius,
    read_axis_sizes,
    read_dimensions,
    read_range,
    read_size_word,
    read_text,
)
from skysim.planners.offline.shape_tables import COUNT_PARAMS, PARAM_MAP


@dataclass
class ShapeDraft:
    """What has been read so far; becomes a `FormationSpec`."""

    shape: str
    params: dict[str, Any] = field(default_factory=dict)
    center: tuple[float | None, float | None, float | None] = (None, None, None)
    altitude: float | None = None
    drones: int | None = None
    heights: tuple[float, float] | None = None
    """Lowest and highest drone, m, for a flat figure whose heights rise around it."""
    bottom: float | None = None
    """Height of the lowest drone, m ("bottom row at 1 m"); the planner lifts the shape."""
    vertical: bool = False
    """A line that stands up (its heights were given as a range)."""
    notes: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)

    def set(self, key: str, value: Any) -> None:
        """Set parameter ``key`` once; a second, different value is a contradiction."""
        old = self.params.get(key)
        if old is not None and abs(old - value) > 1e-9:
            raise CommandNotUnderstood(
                f"two different values for the {key.replace('_', ' ')} ({old:g} and "
                f"{value:g}); give it once")
        self.params[key] = value


def parse_shape(scan: Scan, shape: str, word: str) -> tuple[FormationSpec, ShapeDraft]:
    """The `FormationSpec` for ``shape`` (canonical name), named in the text by ``word``."""
    draft = ShapeDraft(shape)
    if word in lx.POLYGON_SIDES:
        draft.params["points" if shape == "star" else "sides"] = lx.POLYGON_SIDES[word]
    used = _read_centre(scan, draft)
    used |= _read_grid(scan, draft)
    used |= read_range(scan, draft)
    if shape == "letter":
        used |= read_text(scan, draft)
    if shape in ("rectangle", "square", "triangle", "polygon", "star"):
        for phrase in ("on the corners of", "on the corners", "corners", "vertices"):
            scan.use_phrase(phrase)
    if shape in ("tetrahedron", "octahedron"):
        only = [scan.use_phrase(p) for p in ("vertices only", "only the vertices",
                                             "corners only", "only the corners")]
        if any(only):  # a drone on each vertex and nowhere else
            draft.drones = draft.drones or (4 if shape == "tetrahedron" else 6)
        for phrase in ("vertices", "corners"):
            scan.use_phrase(phrase)
    for bound in _ordered(bind(scan, used)):
        if _apply(draft, bound):
            bound.use(scan)
    _check_required(draft)
    plane, axis = orientation(scan, shape)
    if draft.vertical:
        axis = "z"
    if shape == "cube":
        _cube_mode(scan, draft)
    size = read_size_word(scan, draft)
    spec = FormationSpec(shape, dict(draft.params), draft.center, draft.altitude, plane, axis,
                         size)
    return spec, draft


def _read_centre(scan: Scan, draft: ShapeDraft) -> frozenset[int]:
    match = find_point(scan)
    if match is None:
        return frozenset()
    draft.center = match.point
    if match.note:
        draft.notes.append(match.note)
    scan.use(*match.tokens, *match.used)
    return match.used


def _read_grid(scan: Scan, draft: ShapeDraft) -> frozenset[int]:
    sizes = read_dimensions(scan, draft) | read_axis_sizes(scan, draft)
    if sizes:
        return sizes
    counts, used = find_grid(scan)
    if not counts:
        return frozenset()
    scan.use(*used)
    if draft.shape == "grid" and len(counts) == 2:
        draft.set("rows", counts[0])
        draft.set("cols", counts[1])
        draft.notes.append(f"read '{counts[0]}x{counts[1]}' as {counts[0]} rows × "
                           f"{counts[1]} columns")
    elif draft.shape == "cube" and len(counts) == 3 and len(set(counts)) == 1:
        draft.params["mode"] = "lattice"
        draft.drones = counts[0] ** 3
        draft.notes.append(f"read '{'x'.join(map(str, counts))}' as a filled cube lattice")
    else:
        said = " by ".join(map(str, counts))
        raise CommandNotUnderstood(f"understood a {draft.shape} but not what '{said}' means "
                                   "for it; 'R by C' is for grids (e.g. 'a 5x6 grid')")
    return used


def _ordered(bounds: list[Bound]) -> list[Bound]:
    """Labelled quantities first, so an unlabelled one only fills what is left."""
    return sorted(bounds, key=lambda b: b.role is None)


def _apply(draft: ShapeDraft, bound: Bound) -> bool:
    """Use ``bound`` in the draft; False when nothing tells what it measures."""
    q, role = bound.quantity, _resolve(draft, bound)
    if role == "subset":
        raise CommandNotUnderstood(f"understood a {draft.shape} for part of the swarm ("
                                   f"{_said(q)} of the drones): every command is for the whole "
                                   "swarm")
    if role == "bottom":
        draft.bottom = _length(q, "height of the bottom", allow_zero=False)
    elif role == "drones":
        draft.drones = _whole(q, "number of drones")
    elif role == "altitude":
        if draft.altitude is not None and abs(draft.altitude - q.value) > 1e-9:
            raise CommandNotUnderstood(f"two different altitudes ({draft.altitude:g} m and "
                                       f"{_said(q)}); give it once")
        draft.altitude = _length(q, "altitude", allow_zero=True)
    elif role is None:
        return _unlabelled(draft, q)
    else:
        _parameter(draft, role, q)
    return True


def _resolve(draft: ShapeDraft, bound: Bound) -> str | None:
    """Heights: "at a height of 2 m" is an altitude; "3 m tall" sizes tall shapes."""
    role, tall = bound.role, draft.shape in lx.TALL_SHAPES
    if role == "height":
        return "height" if tall and not bound.after_at else "altitude"
    if role == "tall":
        return "height" if tall else "extent"
    if role is None and bound.after_at and bound.quantity.dim in (None, "length"):
        return "altitude"
    return role


def _unlabelled(draft: ShapeDraft, q: Quantity) -> bool:
    """An unlabelled length is the shape's main size, once; False when it cannot be."""
    role = lx.DEFAULT_ROLE[draft.shape]
    key = PARAM_MAP[draft.shape][role][0]
    if draft.shape == "rings" and key in draft.params and q.dim in (None, "length"):
        return add_ring_radius(draft, q.value)
    if q.dim not in (None, "length") or key in draft.params:
        return False
    _parameter(draft, role, q)
    draft.notes.append(f"read the unlabelled {_said(q)} as the {key.replace('_', ' ')}")
    return True


def _parameter(draft: ShapeDraft, role: str, q: Quantity) -> None:
    table = PARAM_MAP[draft.shape]
    if role not in table:
        valid = sorted({p.replace("_", " ") for p, _ in table.values()})
        raise CommandNotUnderstood(
            f"a {draft.shape} has no {role.replace('_', ' ')} (read from {_said(q)}); "
            f"it takes: {', '.join(valid)}")
    key, factor = table[role]
    if key in COUNT_PARAMS:
        draft.set(key, _whole(q, key))
    elif key == "angle_deg":
        draft.set(key, _angle(q))
    elif key == "turns":
        draft.set(key, _positive(q.value, "number of turns", _said(q)))
    else:
        draft.set(key, _length(q, key.replace("_", " ")) * factor)
        if role != key and factor != 1.0:
            draft.notes.append(f"read {role} {_said(q)} as {key.replace('_', ' ')} "
                               f"{draft.params[key]:g} m")


def _check_required(draft: ShapeDraft) -> None:
    radii, count = draft.params.get("radii"), draft.params.get("rings")
    if radii is not None and count is not None:
        if count != len(radii):
            raise CommandNotUnderstood(f"{count} rings but {len(radii)} radii given")
        del draft.params["rings"]
    if draft.shape == "polygon" and "sides" not in draft.params:
        raise CommandNotUnderstood("understood a polygon but not how many sides; say e.g. "
                                   "'an 8-sided polygon' or 'a hexagon'")
    if draft.drones == 0:
        raise CommandNotUnderstood("a formation of zero drones is not possible")


def _cube_mode(scan: Scan, draft: ShapeDraft) -> None:
    for word, mode in lx.CUBE_MODES.items():
        if scan.use_phrase(word):
            draft.params.setdefault("mode", mode)
            return


def _length(q: Quantity, name: str, allow_zero: bool = False) -> float:
    if q.dim not in (None, "length"):
        raise CommandNotUnderstood(f"the {name} must be a length, got {_said(q)}")
    if q.value < 0 or (q.value == 0 and not allow_zero):
        raise CommandNotUnderstood(f"the {name} must be positive, got {_said(q)}")
    return q.value


def _whole(q: Quantity, name: str) -> int:
    if not q.is_count():
        raise CommandNotUnderstood(f"the {name.replace('_', ' ')} must be a whole number, "
                                   f"got {_said(q)}")
    if name != "number of drones" and q.value < 1:
        raise CommandNotUnderstood(f"the {name.replace('_', ' ')} must be at least 1, "
                                   f"got {_said(q)}")
    return int(q.value)


def _angle(q: Quantity) -> float:
    degrees = q.value * 360.0 if q.dim == "turn" else q.value
    if q.dim not in (None, "angle", "turn") or not 0 < degrees <= 180:
        raise CommandNotUnderstood(f"the V's opening angle must be 0 to 180 degrees, "
                                   f"got {_said(q)}")
    return degrees


def _positive(value: float, name: str, said: str) -> float:
    if value <= 0:
        raise CommandNotUnderstood(f"the {name} must be positive, got {said}")
    return value


def _said(q: Quantity) -> str:
    """How a quantity reads back to the user: "3 m", "90 degrees", "5"."""
    unit = {"length": " m", "angle": " degrees", "turn": " turns", "percent": ""}.get(
        q.dim or "", "")
    value = q.value * 100 if q.dim == "percent" else q.value
    return f"{value:g}{unit}{'%' if q.dim == 'percent' else ''}"
