"""Default sizes: each shape's size keywords, its standard size, and the search for a size
that spaces the drones at least ``DEFAULT_SPACING_M`` apart and still fits in the geofence.

Used by `skysim.formations.layout.build_formation` when the user gave none of a shape's
``SIZE_PARAMS``: the standard size (``DEFAULT_SIZES``) is scaled up, all size keywords
together, until neighbouring drones are at least ``DEFAULT_SPACING_M`` apart, rounded up to
1 cm, then capped (rounded down to 1 cm) so that it still fits in the geofence with
``FENCE_MARGIN_M`` to spare; a note says what was assumed.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from skysim.config import Geofence
from skysim.errors import PlanRejected
from skysim.formations.primitives import min_spacing
from skysim.formations.shapes import BASED_SHAPES, SHAPES

if TYPE_CHECKING:
    from skysim.formations.layout import FormationSpec

DEFAULT_SPACING_M = 1.0
"""Neighbour distance that default sizes aim for, m."""
DEFAULT_ALTITUDE_M = 2.0
"""Height of a formation's centre when the user gave none, m."""
FENCE_MARGIN_M = 0.25
"""Default sizes keep this far inside the geofence's sides and ceiling, m."""

SIZE_PARAMS: dict[str, tuple[str, ...]] = {
    "circle": ("radius", "spacing"), "line": ("length", "spacing"), "grid": ("spacing",),
    "polygon": ("radius", "side", "spacing"), "triangle": ("radius", "side", "spacing"),
    "square": ("radius", "side", "spacing"),
    "star": ("outer_radius", "inner_radius", "spacing"),
    "sphere": ("radius",), "cube": ("side",), "tree": ("height", "base_radius"),
    "pyramid": ("base", "height"), "helix": ("radius", "height"), "v": ("spacing",),
    "rectangle": ("length", "width", "spacing"), "ellipse": ("width", "depth", "spacing"),
    "rings": ("radius", "ring_spacing", "radii", "spacing"), "arc": ("radius", "spacing"),
    "heart": ("size", "spacing"), "letter": ("height",), "cylinder": ("radius", "height"),
    "torus": ("major_radius", "minor_radius"), "tetrahedron": ("side",),
    "octahedron": ("side",),
}
"""Keywords that set a shape's size; if the user gave any of them, the size is theirs."""
DEFAULT_SIZES: dict[str, dict[str, float]] = {
    "circle": {"radius": 2.0}, "line": {"spacing": 1.0}, "grid": {"spacing": 1.0},
    "polygon": {"radius": 2.0}, "triangle": {"radius": 2.0}, "square": {"side": 2.0},
    "star": {"outer_radius": 2.0}, "sphere": {"radius": 2.0}, "cube": {"side": 2.0},
    "tree": {"height": 3.0, "base_radius": 1.5}, "pyramid": {"base": 3.0, "height": 2.0},
    "helix": {"radius": 1.5, "height": 3.0}, "v": {"spacing": 1.0},
    "rectangle": {"length": 4.0, "width": 2.0}, "ellipse": {"width": 4.0, "depth": 2.0},
    "rings": {"radius": 2.0}, "arc": {"radius": 2.0}, "heart": {"size": 4.0},
    "letter": {"height": 2.0}, "cylinder": {"radius": 1.5, "height": 3.0},
    "torus": {"major_radius": 2.0, "minor_radius": 0.5}, "tetrahedron": {"side": 2.0},
    "octahedron": {"side": 2.0},
}
"""The standard size of each shape, scaled up with n when the user gave none, m."""


def generate(name: str, n: int, params: dict[str, Any]) -> np.ndarray:
    """``SHAPES[name](n, **params)``, (n, 3) m local; a shape error becomes `PlanRejected`."""
    try:
        return SHAPES[name](n, **params)
    except (ValueError, TypeError) as error:
        raise PlanRejected(str(error)) from None


SIZE_WORDS = {"small": 0.85, "big": 2.0, "huge": math.inf}
"""Neighbour spacing, m, that "a small / big / huge ..." asks for: small is just outside the
0.8 m safety radius, big twice the default, huge the largest that fits in the fence."""


def default_size(spec: FormationSpec, name: str, n: int, rotation: np.ndarray,
                 geofence: Geofence, notes: list[str]) -> dict[str, float]:
    """The standard size of ``name`` scaled for ``DEFAULT_SPACING_M`` (or the spacing of
    ``SIZE_WORDS[spec.size]``) and capped by the fence.

    rotation: (3, 3) local -> world; notes: gets what was assumed. Returns size keywords, m.
    """
    standard = DEFAULT_SIZES[name]
    local = generate(name, n, {**spec.params, **standard}) @ rotation.T
    spacing = min_spacing(local)
    grow = DEFAULT_SPACING_M / spacing if 0.0 < spacing < DEFAULT_SPACING_M else 1.0
    if spec.size in SIZE_WORDS and 0.0 < spacing < math.inf:
        grow = SIZE_WORDS[spec.size] / spacing
        if spec.size == "big":
            grow = max(grow, 1.5)
    elif spec.size in SIZE_WORDS:
        grow = {"small": 1.0, "big": 1.5, "huge": math.inf}[spec.size]
    cap = _fence_cap(spec, name, local, geofence)
    factor = min(grow, cap)
    sizes = {key: _round_cm(value * factor, up=factor >= grow)
             for key, value in standard.items()}
    said = " and ".join(f"{key.replace('_', ' ')} {metres(value)} m"
                        for key, value in sizes.items())
    if spec.size:
        notes.append(f"read '{spec.size}' as {said}"
                     + (", the largest that fits in the geofence" if factor < grow else ""))
    elif factor < grow:
        notes.append(f"assumed {said}, the largest that fits in the geofence")
    elif grow > 1.0:
        notes.append(f"assumed {said} so neighbours are at least "
                     f"{metres(DEFAULT_SPACING_M)} m apart")
    else:
        notes.append(f"assumed {said}")
    return sizes


def _fence_cap(spec: FormationSpec, name: str, local: np.ndarray, geofence: Geofence) -> float:
    """Largest scale factor of ``local`` (at the standard size) that fits in the fence."""
    lo, hi = local.min(axis=0), local.max(axis=0)
    centre = [0.0 if c is None else float(c) for c in spec.center[:2]]
    m = FENCE_MARGIN_M
    sides = ((geofence.x_min + m, geofence.x_max - m), (geofence.y_min + m, geofence.y_max - m))
    caps = [_axis_cap(lo[i], hi[i], centre[i], bounds) for i, bounds in enumerate(sides)]
    height, band = hi[2] - lo[2], (geofence.min_safe_altitude_m, geofence.z_max - m)
    z = spec.altitude if spec.altitude is not None else spec.center[2]
    if height <= 0.0:
        pass
    elif z is None:  # the layout puts the origin at the default altitude, lifted to the band
        caps.append((band[1] - band[0]) / height)
        if hi[2] > 0.0:
            caps.append((band[1] - DEFAULT_ALTITUDE_M) / hi[2])
    elif spec.altitude is not None and name in BASED_SHAPES:
        caps.append((band[1] - float(z)) / height)
    else:
        caps.append(_axis_cap(lo[2], hi[2], float(z), band))
    positive = [cap for cap in caps if cap > 0.0]  # a centre outside the fence is warned later
    return min(positive, default=math.inf)


def _axis_cap(lo: float, hi: float, centre: float, bounds: tuple[float, float]) -> float:
    caps = [math.inf]
    if hi > 0.0:
        caps.append((bounds[1] - centre) / hi)
    if lo < 0.0:
        caps.append((bounds[0] - centre) / lo)
    return min(caps)


def metres(length: float) -> str:
    """A length for a note: at most two decimals, always one ("2.0", "4.79")."""
    return str(round(float(length), 2))


def _round_cm(length: float, up: bool) -> float:
    """``length`` m rounded to whole centimetres, up or down (ignoring float noise)."""
    cm = length * 100.0
    return (math.ceil(cm - 1e-6) if up else math.floor(cm + 1e-6)) / 100.0
