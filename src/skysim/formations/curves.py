"""More flat outlines in a local frame: rectangle, ellipse, rings, arc and heart.

The generators follow `skysim.formations.shapes` (whose ``SHAPES`` lists them all):
``shape(n, **params) -> (n, 3)`` float64 points in metres for any ``n >= 1``, in the XY
plane (z = 0), local +X forward (up when the layout stands the figure in a vertical plane).
Rectangle, ellipse and rings are centred on their centre, an arc on its circle's centre, a
heart on its bounding box.

``spacing`` (m), accepted instead of a size by every closed outline here, sizes the figure
so that the closest two drones are exactly ``spacing`` apart (for evenly spaced outlines:
every pair of neighbours). Two sizes at once is a ``ValueError``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from skysim.formations.primitives import (
    apportion_each,
    count,
    either,
    even_on_curve,
    flat,
    outline,
    positive,
    size_for_spacing,
    whole,
)


def _heart(t: np.ndarray) -> np.ndarray:
    """(M, 2) points of the classic heart at t (M,) rad, lobes to +X: (x, y) = (13 cos t −
    5 cos 2t − 2 cos 3t − cos 4t, 16 sin^3 t), 32 wide (y), from −17 (tip) to +11.92 in x."""
    return np.column_stack([
        13.0 * np.cos(t) - 5.0 * np.cos(2 * t) - 2.0 * np.cos(3 * t) - np.cos(4 * t),
        16.0 * np.sin(t) ** 3])


HEART_WIDTH = 32.0
"""Width of the unit heart curve (`_heart`), across the lobes."""
HEART_TOP = float(_heart(np.linspace(0.0, math.pi, 1 << 16))[:, 0].max())
"""Top of the lobes of the unit heart curve, 11.92 (its tip is at -17)."""


def rectangle(n: int, length: float | None = None, width: float | None = None,
              spacing: float | None = None) -> np.ndarray:
    """``n`` points on the outline of a ``length`` (X) × ``width`` (Y) m rectangle.

    Defaults 4.0 × 2.0 m; one of them given, the other is in that 2:1 ratio. The corners
    come first, counter-clockwise seen from above from the front-left one (+X, +Y); for
    n < 4 evenly chosen corners. The other drones go on the edges in proportion to their
    length (largest remainder), each edge cut into equal steps, so that neighbours are
    evenly spaced along the perimeter (exactly when n suits the sides, e.g. 12 on 4 × 2).
    """
    n = count(n)
    either(spacing, length=length, width=width)
    if spacing is not None:
        length = size_for_spacing(lambda m, a: rectangle(m, 2.0 * a, a), n, spacing) * 2.0
    length, width = _two_to_one(length, width, ("length", "width"))
    corners = np.array([[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]]) * [
        length / 2.0, width / 2.0]
    per = None if n <= 4 else apportion_each(n, np.array([length, width] * 2)) - 1
    return flat(outline(corners, np.arange(4), n, per=per))


def _two_to_one(long: float | None, short: float | None, names: tuple[str, str]
                ) -> tuple[float, float]:
    """The two sizes, m: 4.0 × 2.0 by default; one given, the other in that 2:1 ratio."""
    if long is None:
        short = positive(names[1], 2.0 if short is None else short)
        return 2.0 * short, short
    long = positive(names[0], long)
    return long, long / 2.0 if short is None else positive(names[1], short)


def ellipse(n: int, width: float | None = None, depth: float | None = None,
            spacing: float | None = None) -> np.ndarray:
    """``n`` points evenly spaced by arc length on an ellipse, the first at +X.

    width: full axis along Y, m; depth: full axis along X, m. Defaults 4.0 × 2.0 m; one of
    them given, the other is in that 2:1 ratio. Counter-clockwise seen from above.
    """
    n = count(n)
    either(spacing, width=width, depth=depth)
    if spacing is not None:
        width = size_for_spacing(lambda m, a: ellipse(m, 2.0 * a, a), n, spacing) * 2.0
    width, depth = _two_to_one(width, depth, ("width", "depth"))
    a, b = depth / 2.0, width / 2.0
    return flat(even_on_curve(lambda t: np.column_stack([a * np.cos(t), b * np.sin(t)]), n))


def rings(n: int, rings: int | None = None, radius: float | None = None,
          ring_spacing: float | None = None, spacing: float | None = None, *,
          radii: Sequence[float] | None = None) -> np.ndarray:
    """Concentric horizontal circles about the origin, the outer ring first.

    rings: number of rings (default: about sqrt(n / pi) so ring gaps match drone gaps, at
    least 2 when n >= 2); radius: the outer ring's, m (default 2.0, or rings × ring_spacing);
    ring_spacing: between neighbouring rings, m (default radius / rings, so the inner ring
    is that far from the centre; with radius and no count, as many rings as fit);
    radii: every ring's radius, m, instead of all three; spacing: instead of any size, m,
    the closest two drones exactly that far apart. Drones are shared out in proportion to
    circumference, at least one a ring (so n >= rings); each ring's first drone is at +X,
    every other ring turned half a step.
    """
    n = count(n)
    either(spacing, radius=radius, ring_spacing=ring_spacing, radii=radii)
    if spacing is not None:
        radius = size_for_spacing(lambda m, r: _rings(m, _ring_radii(m, rings, r, None)),
                                  n, spacing)
    if radii is not None:
        if rings is not None or radius is not None or ring_spacing is not None:
            raise ValueError("give either the rings' radii or their count, radius and "
                             "spacing, not both")
        return _rings(n, _given_radii(radii))
    return _rings(n, _ring_radii(n, rings, radius, ring_spacing))


def arc(n: int, radius: float | None = None, angle_deg: float = 180.0,
        spacing: float | None = None) -> np.ndarray:
    """``n`` points evenly spaced on a circular arc of ``angle_deg`` about +X.

    The arc is part of a circle of ``radius`` m (default 2.0) about the origin, its middle
    on +X, spanning ±angle_deg / 2 with both ends included (n = 1: the middle); the drones
    run from the left end (+Y) to the right (−Y). ``angle_deg`` in (0, 360); ``spacing``
    m instead of the radius: the closest two drones are exactly that far apart.
    """
    n = count(n)
    angle = float(angle_deg)
    if not 0.0 < angle < 360.0:
        raise ValueError(f"an arc's angle must be in (0, 360) degrees (360 is a circle), "
                         f"got {angle_deg!r}")
    either(spacing, radius=radius)
    if spacing is not None:
        radius = size_for_spacing(lambda m, r: arc(m, r, angle), n, spacing)
    radius = positive("radius", 2.0 if radius is None else radius)
    half = math.radians(angle) / 2.0
    theta = np.linspace(half, -half, n) if n > 1 else np.zeros(1)
    return flat(radius * np.column_stack([np.cos(theta), np.sin(theta)]))


def heart(n: int, size: float | None = None, spacing: float | None = None) -> np.ndarray:
    """``n`` points evenly spaced by arc length on the classic parametric heart.

    x = 16 sin^3 t, y = 13 cos t − 5 cos 2t − 2 cos 3t − cos 4t, scaled to an overall width
    of ``size`` m (default 4.0; its height is 0.904 × size). The lobes point to +X (up when
    stood in a vertical plane), the tip to −X; centred on its bounding box. The first drone
    is in the notch between the lobes, then counter-clockwise seen from above; with even n
    one is on the tip. ``spacing`` m instead of the size: the closest two drones are exactly
    that far apart (the two beside the notch, so gaps along the outline are larger).
    """
    n = count(n)
    either(spacing, size=size)
    if spacing is not None:
        size = size_for_spacing(lambda m, w: heart(m, w), n, spacing)
    scale = positive("size", 4.0 if size is None else size) / HEART_WIDTH
    points = even_on_curve(lambda t: scale * _heart(t), n)
    return flat(points - [scale * (HEART_TOP - 17.0) / 2.0, 0.0])


def _ring_radii(n: int, k: int | None, radius: float | None,
                gap: float | None) -> np.ndarray:
    """Radii (k,) m, outer first, from any of the count, outer radius and ring spacing."""
    k = None if k is None else whole("rings", k)
    radius = None if radius is None else positive("radius", radius)
    gap = None if gap is None else positive("ring_spacing", gap)
    if k is None and radius is not None and gap is not None:
        k = max(1, math.floor(radius / gap + 1e-9))
    if k is None:
        k = 1 if n == 1 else min(n, max(2, round((math.sqrt(1.0 + 4.0 * n / math.pi) - 1) / 2)))
    if radius is None:
        radius = 2.0 if gap is None else k * gap
    gap = radius / k if gap is None else gap
    if radius - (k - 1) * gap <= 1e-9:
        raise ValueError(f"{k} rings {gap:g} m apart do not fit inside a radius of "
                         f"{radius:g} m")
    return radius - gap * np.arange(k)


def _given_radii(radii: Sequence[float]) -> np.ndarray:
    if isinstance(radii, str | bytes) or not isinstance(radii, Sequence | np.ndarray):
        raise ValueError(f"the rings' radii must be a list of lengths in m, got {radii!r}")
    values = np.array([positive("each ring's radius", r) for r in radii], dtype=np.float64)
    values = np.sort(values)[::-1]
    if len(values) == 0 or np.any(np.diff(values) > -1e-9):
        raise ValueError(f"the rings' radii must be distinct and at least one, got {radii!r}")
    return values


def _rings(n: int, radii: np.ndarray) -> np.ndarray:
    """``n`` (n, 3) points on circles of ``radii`` (k,) m, outer first."""
    k = len(radii)
    if n < k:
        raise ValueError(f"{k} rings need at least {k} drones, the swarm has {n}")
    counts = apportion_each(n, radii)
    ring = np.repeat(np.arange(k), counts)
    i = np.arange(n) - np.repeat(np.cumsum(counts) - counts, counts)
    theta = 2.0 * math.pi * (i + 0.5 * (ring % 2)) / counts[ring]
    return flat(radii[ring, None] * np.column_stack([np.cos(theta), np.sin(theta)]))


__all__ = ["HEART_TOP", "HEART_WIDTH", "arc", "ellipse", "heart", "rectangle", "rings"]
