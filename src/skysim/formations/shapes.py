"""Formation shapes in a local frame: exact geometry for any number of drones.

Every generator ``shape(n, **params) -> np.ndarray`` returns ``(n, 3)`` float64 points in
metres, in a local frame with the world's axes (X forward, Y left, Z up), for any ``n >= 1``.
Flat shapes lie in the XY plane (z = 0). Sizes are in metres, angles in degrees. This
module holds the first flat figures and the registry ``SHAPES``; more outlines are in
``curves`` (rectangle, ellipse, rings, arc, heart), text in ``letters``, solids in ``solids``.

Centring: the figure's centre is at the origin. For radial figures (circle, polygon,
triangle, square, star, rectangle, ellipse, rings, arc, sphere, cube, helix, cylinder,
torus, octahedron) that is the centre their radius or side refers to, so e.g. every circle
point is exactly ``radius`` from the origin even for odd ``n``; tree, pyramid and
tetrahedron are centred on their axis with the bottom at ``z = -height / 2`` and the top
at ``+height / 2``; grid, line, v, heart and letter are centred on their bounding box.

Spacing: the closed outlines (circle, polygon, triangle, square, star, rectangle, ellipse,
rings, heart) and the arc take ``spacing`` (m) instead of a size: the figure is sized so
that its closest two drones are exactly ``spacing`` apart (every pair of neighbours where
the outline is evenly divided, e.g. a circle: radius = spacing / (2 sin(pi / n))). Giving a
size as well is a ``ValueError``.

Impossible parameters (non-positive sizes, too small a grid, ...) raise ``ValueError`` with
a message meant for the user. Generators are vectorised; n = 10,000 takes milliseconds.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from skysim.formations.curves import arc, ellipse, heart, rectangle, rings
from skysim.formations.letters import letter
from skysim.formations.primitives import (
    centre_box,
    count,
    either,
    flat,
    outline,
    positive,
    regular,
    size_for_spacing,
    whole,
)
from skysim.formations.solids import (
    cone,
    cube,
    cylinder,
    helix,
    octahedron,
    pyramid,
    sphere,
    tetrahedron,
    torus,
    tree,
)

__all__ = ["BASED_SHAPES", "FLAT_SHAPES", "SHAPES", "SHAPE_ALIASES", "arc", "circle", "cone",
           "cube", "cylinder", "ellipse", "grid", "grid_size", "heart", "helix", "letter",
           "line", "octahedron", "polygon", "pyramid", "rectangle", "rings", "sphere", "square",
           "star", "tetrahedron", "torus", "tree", "triangle", "v_formation"]

STAR_INNER_RATIO = 0.382
"""Inner/outer radius of a regular pentagram (1/phi^2)."""


def circle(n: int, radius: float | None = None, spacing: float | None = None) -> np.ndarray:
    """``n`` points evenly spaced on a horizontal circle of ``radius`` m, the first at +X.

    Default radius 2.0 m; or ``spacing`` (m, instead of the radius) sets the radius so that
    neighbours are exactly that far apart, ``spacing / (2 sin(pi / n))`` (n = 1: as for 2).
    """
    n = count(n)
    either(spacing, radius=radius)
    if spacing is not None:
        radius = positive("spacing", spacing) / (2.0 * math.sin(math.pi / max(n, 2)))
    radius = positive("radius", 2.0 if radius is None else radius)
    theta = 2.0 * math.pi * np.arange(n) / n
    return flat(radius * np.column_stack([np.cos(theta), np.sin(theta)]))


def line(n: int, length: float | None = None, spacing: float = 1.0) -> np.ndarray:
    """``n`` points along the Y axis (left to right, +Y first), ``spacing`` m apart.

    ``length`` (m, first to last drone) overrides ``spacing`` with ``length / (n - 1)``.
    """
    n = count(n)
    if length is not None:
        length = positive("length", length)
        spacing = length / (n - 1) if n > 1 else 0.0
    else:
        spacing = positive("spacing", spacing)
    y = ((n - 1) / 2.0 - np.arange(n)) * spacing
    return flat(np.column_stack([np.zeros(n), y]))


def grid_size(n: int, rows: int | None = None, cols: int | None = None) -> tuple[int, int]:
    """``(rows, cols)`` for ``n`` drones; missing values give a near-square layout."""
    n = count(n)
    rows = None if rows is None else whole("rows", rows)
    cols = None if cols is None else whole("cols", cols)
    if rows is None and cols is None:
        cols = math.ceil(math.sqrt(n))
    if rows is None:
        rows = math.ceil(n / cols)
    if cols is None:
        cols = math.ceil(n / rows)
    if rows * cols < n:
        raise ValueError(f"a {rows}×{cols} grid has {rows * cols} places "
                         f"but the swarm has {n} drones")
    return rows, cols


def grid(n: int, rows: int | None = None, cols: int | None = None,
         spacing: float = 1.0) -> np.ndarray:
    """A horizontal ``rows`` × ``cols`` grid, ``spacing`` m between neighbours.

    Rows are stacked along X (row 0 in front, at +X) and each row runs along Y (column 0 on
    the left, at +Y). Missing rows/cols give a near-square layout (``grid_size``). When
    ``rows * cols > n`` the first ``n`` places are filled in row-major order (the last row is
    partial); fewer places than drones is a ``ValueError``.
    """
    rows, cols = grid_size(n, rows, cols)
    spacing = positive("spacing", spacing)
    k = np.arange(n)
    xy = np.column_stack([-(k // cols), -(k % cols)]) * spacing
    return centre_box(flat(xy.astype(np.float64)))


def polygon(n: int, sides: int, radius: float | None = None, side: float | None = None,
            spacing: float | None = None) -> np.ndarray:
    """``n`` points on the perimeter of a regular polygon, a vertex at +X.

    Size by circumradius ``radius`` or edge length ``side`` m (default radius 2.0), or by
    ``spacing`` m: the closest two drones are exactly that far apart (every neighbour when n
    is a multiple of ``sides``). The vertices come first (for ``n < sides``, evenly chosen
    vertices), then the remaining drones are shared out evenly over the edges, each edge
    subdivided into equal steps.
    """
    sides, n = whole("sides", sides, minimum=3), count(n)
    either(spacing, radius=radius, side=side)
    if spacing is not None:
        radius = size_for_spacing(lambda m, r: polygon(m, sides, radius=r), n, spacing)
    radius = _circumradius(sides, radius, side, default=2.0)
    return flat(outline(regular(sides, radius, 0.0), np.arange(sides), n))


def triangle(n: int, radius: float | None = None, side: float | None = None,
             spacing: float | None = None) -> np.ndarray:
    """Equilateral triangle outline (``polygon`` with 3 sides), a vertex at +X."""
    return polygon(n, 3, radius=radius, side=side, spacing=spacing)


def square(n: int, radius: float | None = None, side: float | None = None,
           spacing: float | None = None) -> np.ndarray:
    """Square outline with edges parallel to X and Y; default ``side`` 2.0 m.

    ``spacing`` m instead of a size: the closest two drones are exactly that far apart.
    """
    n = count(n)
    either(spacing, radius=radius, side=side)
    if spacing is not None:
        side = size_for_spacing(lambda m, a: square(m, side=a), n, spacing)
    if radius is None and side is None:
        side = 2.0
    radius = _circumradius(4, radius, side, default=2.0)
    return flat(outline(regular(4, radius, math.pi / 4.0), np.arange(4), n))


def star(n: int, points: int = 5, outer_radius: float | None = None,
         inner_radius: float | None = None, spacing: float | None = None) -> np.ndarray:
    """``n`` points on a star outline with ``points`` tips, a tip at +X.

    The outline alternates ``outer_radius`` tips (default 2.0 m) and ``inner_radius``
    notches (default ``0.382 * outer_radius``, a regular pentagram for 5 points); or
    ``spacing`` m instead of both radii: the closest two drones (two notches, or the two
    beside a tip, rather than neighbours along the outline) are exactly that far apart.
    Tips come first, then the remaining drones are spread evenly by arc length along each
    tip-to-tip stretch.
    """
    points, n = whole("points", points, minimum=3), count(n)
    either(spacing, outer_radius=outer_radius, inner_radius=inner_radius)
    if spacing is not None:
        outer_radius = size_for_spacing(lambda m, r: star(m, points, r), n, spacing)
    outer = positive("outer_radius", 2.0 if outer_radius is None else outer_radius)
    inner = STAR_INNER_RATIO * outer if inner_radius is None else positive(
        "inner_radius", inner_radius)
    if inner >= outer:
        raise ValueError(f"a star's inner radius ({inner:g} m) must be below its outer "
                         f"radius ({outer:g} m)")
    corners = regular(2 * points, 1.0, 0.0) * np.where(np.arange(2 * points) % 2, inner,
                                                         outer)[:, None]
    return flat(outline(corners, np.arange(0, 2 * points, 2), n))


def v_formation(n: int, spacing: float = 1.0, angle_deg: float = 90.0) -> np.ndarray:
    """A V: the leader in front (+X), two arms trailing back at ±angle/2 from −X.

    Drones alternate arms (1 left/+Y, 2 right, 3 left, ...), ``spacing`` m apart along
    each arm; ``angle_deg`` is the opening between the arms, in (0, 180].
    """
    n, spacing = count(n), positive("spacing", spacing)
    angle = float(angle_deg)
    if not 0.0 < angle <= 180.0:
        raise ValueError(f"the V's opening angle must be in (0, 180] degrees, got {angle_deg!r}")
    k = np.arange(n)
    step = (k + 1) // 2 * spacing
    arm = np.where(k % 2 == 1, 1.0, -1.0)
    half = math.radians(angle) / 2.0
    xy = np.column_stack([-step * math.cos(half), arm * step * math.sin(half)])
    return centre_box(flat(xy))



SHAPES: dict[str, Callable[..., np.ndarray]] = {
    "circle": circle, "line": line, "grid": grid, "polygon": polygon,
    "triangle": triangle, "square": square, "star": star, "sphere": sphere, "cube": cube,
    "tree": tree, "pyramid": pyramid, "helix": helix, "v": v_formation,
    "rectangle": rectangle, "ellipse": ellipse, "rings": rings, "arc": arc, "heart": heart,
    "letter": letter, "cylinder": cylinder, "torus": torus, "tetrahedron": tetrahedron,
    "octahedron": octahedron,
}
"""Canonical shape name -> generator."""
SHAPE_ALIASES: dict[str, str] = {"cone": "tree", "v_formation": "v"}
"""Other accepted names -> canonical name."""
FLAT_SHAPES = frozenset({"circle", "line", "grid", "polygon", "triangle", "square", "star", "v",
                         "rectangle", "ellipse", "rings", "arc", "heart", "letter"})
"""Planar shapes (XY plane in the local frame)."""
BASED_SHAPES = frozenset({"tree", "pyramid", "helix", "cylinder", "tetrahedron"})
"""Shapes whose "at height h" means the base is at h."""


def _circumradius(sides: int, radius: float | None, side: float | None,
                  default: float) -> float:
    if radius is not None and side is not None:
        raise ValueError("give either the radius or the side length, not both")
    if side is not None:
        return positive("side", side) / (2.0 * math.sin(math.pi / sides))
    return positive("radius", default if radius is None else radius)
