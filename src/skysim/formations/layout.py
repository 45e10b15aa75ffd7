"""From a formation spec to world-frame goal points, with sensible defaults said aloud.

``build_formation(spec, n, geofence, r_min)`` generates the shape (``shapes.SHAPES``),
orients it, sizes it when the user gave no size, places it and checks it. The rules:

Orientation
    Flat shapes with ``plane="vertical"`` are turned into a vertical plane whose normal is
    ``axis`` ("x", default: the YZ plane, facing the operator along +X; or "y"); the local
    +X direction becomes up, so a circle's first drone, a star's first tip and a
    triangle's apex point up and grid row 0 is the top row. A line's ``axis`` is its
    direction (default "y", left-right; ``plane`` is ignored for lines). A helix's or
    cylinder's ``axis`` is its axis (default "z"). Other combinations are ignored.
Size
    When ``params`` holds none of the shape's size keywords (``SIZE_PARAMS``), the shape's
    standard size (``DEFAULT_SIZES``) is scaled up, all size keywords together, until
    neighbouring drones are at least ``DEFAULT_SPACING_M`` apart, rounded up to 1 cm, then
    capped (rounded down to 1 cm) so that it still fits in the geofence; a note says what
    was assumed (`skysim.formations.sizing`). A size the user gave (``spacing`` included)
    is never changed. Grid rows/columns not given get a near-square layout (noted), and a
    grid with more places than drones is filled row by row (noted).
Placement
    The centre's x, y default to 0, 0 (noted). Shapes with no vertical extent (flat,
    horizontal) default to z = ``DEFAULT_ALTITUDE_M``. Anything with height (vertical flat
    shapes, solids, vertical lines) is centred at ``DEFAULT_ALTITUDE_M`` and then lifted
    just enough that its lowest point is at ``geofence.min_safe_altitude_m`` (a 2 m sphere
    ends up centred at 2.5 m); if it is too tall for the band up to ``z_max`` it stays so
    lifted and a warning says so.
    ``spec.altitude`` is the centre's z for centred shapes and the base's z for
    ``BASED_SHAPES``; ``spec.center[2]`` is the bounding-box centre's z (``altitude`` wins
    when both are given). A given placement is never moved: goals outside the geofence or
    below the minimum safe altitude only add a warning (the guard rejects such plans).
Checks
    ``min_spacing_m`` comes from a KD-tree; below ``r_min`` a warning says the safety
    filter will keep drones apart. Shape errors (a too small grid, a bad size) and an
    unknown shape or parameter become ``PlanRejected`` with a message for the user.
"""

from __future__ import annotations

import inspect
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from skysim.config import MAX_DRONES, Geofence
from skysim.errors import PlanRejected
from skysim.formations.primitives import min_spacing
from skysim.formations.shapes import (
    BASED_SHAPES,
    FLAT_SHAPES,
    SHAPE_ALIASES,
    SHAPES,
    grid_size,
)
from skysim.formations.sizing import (
    DEFAULT_ALTITUDE_M,
    DEFAULT_SIZES,
    DEFAULT_SPACING_M,
    FENCE_MARGIN_M,
    SIZE_PARAMS,
    default_size,
    generate,
)
from skysim.formations.sizing import metres as _m

__all__ = ["DEFAULT_ALTITUDE_M", "DEFAULT_SIZES", "DEFAULT_SPACING_M", "FENCE_MARGIN_M",
           "SIZE_PARAMS", "SPACING_TOLERANCE_M", "Formation", "FormationSpec",
           "build_formation", "min_spacing"]

_EYE = np.eye(3)
# Proper rotations (det +1) taking local points to world; rows are world x, y, z.
_VERTICAL = {"x": np.array([[0.0, 0, -1], [0, 1, 0], [1, 0, 0]]),   # local x -> up, y -> y
             "y": np.array([[0.0, 1, 0], [0, 0, 1], [1, 0, 0]])}    # local x -> up, y -> x
_LINE_AXIS = {"y": _EYE, "x": np.array([[0.0, 1, 0], [-1, 0, 0], [0, 0, 1]]),
              "z": np.array([[1.0, 0, 0], [0, 0, -1], [0, 1, 0]])}
_AXIS = {"z": _EYE, "x": np.array([[0.0, 0, 1], [0, 1, 0], [-1, 0, 0]]),  # helix, cylinder
         "y": np.array([[1.0, 0, 0], [0, 0, 1], [0, -1, 0]])}


@dataclass(frozen=True)
class FormationSpec:
    """What the user asked for, in SI units; None means "not said".

    shape: a key of ``SHAPES`` (or of ``SHAPE_ALIASES``).
    params: shape keywords (m, counts, degrees for ``angle_deg``), named as in ``shapes``.
    center: (x, y, z) m, world frame; each None when not given.
    altitude: "at height h", m: the centre's z, or the base's z for ``BASED_SHAPES``.
    plane: "horizontal" or "vertical" (flat shapes only).
    axis: "x" | "y" | "z": a line's direction, a vertical plane's normal, a helix's axis.
    size: "small" | "big" | "huge" when the user said so and gave no size (``SIZE_WORDS``);
        None: the default size.
    """

    shape: str
    params: dict[str, Any] = field(default_factory=dict)
    center: tuple[float | None, float | None, float | None] = (None, None, None)
    altitude: float | None = None
    plane: str = "horizontal"
    axis: str | None = None
    size: str | None = None

    def to_dict(self) -> dict[str, Any]:
        """JSON-able form (numpy scalars become Python numbers)."""
        out = {"shape": self.shape, "params": {k: _plain(v) for k, v in self.params.items()},
               "center": [_plain(c) for c in self.center], "altitude": _plain(self.altitude),
               "plane": self.plane, "axis": self.axis}
        return {**out, "size": self.size} if self.size else out


@dataclass(frozen=True, eq=False)
class Formation:
    """Goal points for a formation and what was assumed to get them.

    points: (n, 3) m, world frame; rows are formation slots (not yet assigned to drones).
    notes: assumptions, in words. warnings: what the user should know.
    min_spacing_m: smallest distance between two points, m (inf for n == 1).
    """

    points: np.ndarray
    notes: tuple[str, ...]
    warnings: tuple[str, ...]
    min_spacing_m: float


SPACING_TOLERANCE_M = 1e-6
"""Spacing equal to r_min up to rounding (e.g. 4 m sides / 5) is not below it, m."""


def build_formation(spec: FormationSpec, n: int, geofence: Geofence, r_min: float) -> Formation:
    """Turn ``spec`` into ``n`` world-frame goal points inside (or warned about) ``geofence``.

    r_min: safety radius, m; a smaller spacing adds a warning. Raises ``PlanRejected``.
    """
    name = SHAPE_ALIASES.get(spec.shape, spec.shape)
    _check(spec, name, n)
    notes: list[str] = []
    warnings: list[str] = []
    rotation = _rotation(name, spec)
    params = dict(spec.params)
    if not any(key in params for key in SIZE_PARAMS[name]):
        params.update(default_size(spec, name, n, rotation, geofence, notes))
    if name == "grid":
        notes.extend(_grid_notes(n, params))
    local = generate(name, n, params) @ rotation.T
    points = _place(spec, name, local, params, geofence, notes, warnings)
    warnings.extend(_fence_warnings(points, geofence))
    spacing = min_spacing(points)
    if spacing < r_min - SPACING_TOLERANCE_M:
        warnings.append(f"formation spacing {spacing:.2f} m is below the safety radius "
                        f"{r_min:.2f} m: the safety filter will keep drones apart and some "
                        "may stop short of their goals")
    return Formation(points, tuple(notes), tuple(warnings), spacing)


def _check(spec: FormationSpec, name: str, n: int) -> None:
    if name not in SHAPES:
        raise PlanRejected(f"unknown formation {spec.shape!r}; valid: {', '.join(SHAPES)}")
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or not 1 <= n <= MAX_DRONES:
        raise PlanRejected(f"the swarm must have 1 to {MAX_DRONES} drones, got {n!r}")
    signature = inspect.signature(SHAPES[name]).parameters
    valid = [key for key in signature if key != "n"]
    for key in spec.params:
        if key not in valid:
            raise PlanRejected(f"a {name} has no parameter {key!r}; valid: {', '.join(valid)}")
    for key in valid:
        if signature[key].default is inspect.Parameter.empty and key not in spec.params:
            raise PlanRejected(f"a {name} needs its {key!r}")
    if spec.plane not in ("horizontal", "vertical"):
        raise PlanRejected(f"plane must be 'horizontal' or 'vertical', got {spec.plane!r}")
    if spec.axis not in (None, "x", "y", "z"):
        raise PlanRejected(f"axis must be 'x', 'y' or 'z', got {spec.axis!r}")


def _rotation(name: str, spec: FormationSpec) -> np.ndarray:
    if name == "line":
        return _LINE_AXIS[spec.axis or "y"]
    if name in ("helix", "cylinder"):
        return _AXIS[spec.axis or "z"]
    if spec.plane == "vertical" and name in FLAT_SHAPES:
        if spec.axis == "z":
            raise PlanRejected("a vertical plane's normal must be horizontal: axis 'x' or 'y'")
        return _VERTICAL[spec.axis or "x"]
    return _EYE


def _grid_notes(n: int, params: dict[str, Any]) -> list[str]:
    try:
        rows, cols = grid_size(n, params.get("rows"), params.get("cols"))
    except ValueError as error:
        raise PlanRejected(str(error)) from None
    notes = []
    if params.get("rows") is None or params.get("cols") is None:
        notes.append(f"assumed a {rows}×{cols} grid (rows × columns)")
    if rows * cols > n:
        notes.append(f"the {rows}×{cols} grid has {rows * cols} places for {n} drones: "
                     f"the first {n} are filled row by row")
    return notes


def _place(spec: FormationSpec, name: str, local: np.ndarray, params: dict[str, Any],
           geofence: Geofence, notes: list[str], warnings: list[str]) -> np.ndarray:
    """Shift ``local`` to the world. A sphere's lowest point is its figure's (-radius), not
    its lattice's, so that a radius-2 sphere is lifted to exactly 2.5 m."""
    x, y, _ = spec.center
    if x is None or y is None:
        said = [f"{axis} = 0.0 m" for axis, value in (("x", x), ("y", y)) if value is None]
        notes.append(f"assumed centre {', '.join(said)}")
    low = -float(params["radius"]) if name == "sphere" else float(local[:, 2].min())
    z0 = _centre_z(spec, name, (low, float(local[:, 2].max())), geofence, notes, warnings)
    offset = np.array([0.0 if x is None else float(x), 0.0 if y is None else float(y), z0])
    return local + offset


def _centre_z(spec: FormationSpec, name: str, z_range: tuple[float, float],
              geofence: Geofence, notes: list[str], warnings: list[str]) -> float:
    """World z of the local origin, m, given the local figure's z range."""
    low, high = z_range
    if spec.altitude is not None:
        return float(spec.altitude) - (low if name in BASED_SHAPES else 0.0)
    if spec.center[2] is not None:
        return float(spec.center[2])
    if high - low <= 0.0:
        notes.append(f"assumed height {_m(DEFAULT_ALTITUDE_M)} m")
        return DEFAULT_ALTITUDE_M - low
    z0 = max(DEFAULT_ALTITUDE_M, geofence.min_safe_altitude_m - low)
    lifted = f" so the lowest drone is at {_m(z0 + low)} m" if z0 > DEFAULT_ALTITUDE_M else ""
    notes.append(f"assumed centre height {_m(z0)} m{lifted}")
    if z0 + high > geofence.z_max + 1e-9:
        warnings.append(f"the formation is {high - low:.2f} m tall and cannot fit between "
                        f"{_m(geofence.min_safe_altitude_m)} m and {_m(geofence.z_max)} m")
    return z0


def _fence_warnings(points: np.ndarray, geofence: Geofence) -> list[str]:
    tol = 1e-9
    outside = np.any((points < np.array(geofence.lower) - tol)
                     | (points > np.array(geofence.upper) + tol), axis=1)
    warnings = []
    if outside.any():
        warnings.append(
            f"{int(outside.sum())} of {len(points)} goals lie outside the geofence "
            f"(x {_m(geofence.x_min)}..{_m(geofence.x_max)} m, y {_m(geofence.y_min)}.."
            f"{_m(geofence.y_max)} m, z {_m(geofence.z_min)}..{_m(geofence.z_max)} m)")
    lowest = float(points[:, 2].min())
    if lowest < geofence.min_safe_altitude_m - tol:
        warnings.append(f"the lowest goal is at {lowest:.2f} m, below the minimum safe "
                        f"altitude {_m(geofence.min_safe_altitude_m)} m")
    return warnings


def _plain(value: Any) -> Any:
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, tuple | list | np.ndarray):
        return [_plain(v) for v in value]
    return value
