"""Solid formation shapes in a local frame: sphere, cube, tree (cone), pyramid, helix.

The generators follow `skysim.formations.shapes` (whose ``SHAPES`` lists them all):
``shape(n, **params) -> (n, 3)`` float64 points in metres for any ``n >= 1``; sphere, cube
and helix are centred on the centre their radius or side refers to, tree and pyramid on
their axis with the bottom at ``z = -height / 2``.
"""

from __future__ import annotations

import math

import numpy as np

from skysim.formations.primitives import (
    apportion,
    count,
    cube_lattice,
    outline,
    positive,
    regular,
    whole,
)

GOLDEN_ANGLE = math.pi * (3.0 - math.sqrt(5.0))
"""Angle between consecutive Fibonacci-lattice points, rad."""


def sphere(n: int, radius: float = 2.0) -> np.ndarray:
    """``n`` points of a Fibonacci lattice, every one exactly ``radius`` m from the origin."""
    n, radius = count(n), positive("radius", radius)
    i = np.arange(n)
    z = 1.0 - (2.0 * i + 1.0) / n
    rho = np.sqrt(1.0 - z * z)
    phi = i * GOLDEN_ANGLE
    unit = np.column_stack([rho * np.cos(phi), rho * np.sin(phi), z])
    return radius * unit / np.linalg.norm(unit, axis=1, keepdims=True)


_CORNERS = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1],
                     [-1, -1, -1], [-1, 1, 1], [1, -1, 1], [1, 1, -1]], dtype=np.float64)
"""Cube corners, a regular tetrahedron first so that n = 4 is well spread."""


def cube(n: int, side: float = 2.0, mode: str | None = None) -> np.ndarray:
    """``n`` points on an axis-aligned cube of edge ``side`` m centred on the origin.

    mode "vertices": the 8 corners (tetrahedron first; n < 8 takes the first n).
    mode "surface": a k×k×k lattice's surface points for the smallest k that has room,
    taking n of them at an even stride (all on the faces, at least ``side/(k-1)`` apart).
    mode "lattice": a filled k×k×k lattice, the n points nearest the centre (ties in
    x, y, z order). Default: "vertices" for n <= 8, "surface" above.
    """
    n, half = count(n), positive("side", side) / 2.0
    mode = mode or ("vertices" if n <= 8 else "surface")
    if mode == "vertices":
        if n > 8:
            raise ValueError(f"a cube has 8 corners but the swarm has {n} drones; "
                             "use the 'surface' or 'lattice' mode")
        return half * _CORNERS[:n]
    if mode == "surface":
        k = 2
        while 6 * k * k - 12 * k + 8 < n:
            k += 1
        pts = cube_lattice(k, half)
        pts = pts[np.isclose(np.abs(pts).max(axis=1), half)]
        return pts[(np.arange(n) * len(pts)) // n]
    if mode == "lattice":
        k = math.ceil(round(n ** (1.0 / 3.0), 9))
        k += k**3 < n
        pts = cube_lattice(k, half)
        order = np.argsort(np.linalg.norm(pts, axis=1).round(9), kind="stable")
        return pts[order[:n]]
    raise ValueError(f"unknown cube mode {mode!r}; valid: vertices, surface, lattice")


def tree(n: int, height: float = 3.0, base_radius: float = 1.5,
         tiers: int | None = None) -> np.ndarray:
    """A Christmas tree (cone) of ``height`` m: a tip on top plus horizontal rings.

    Ring j of ``tiers`` sits at ``j * height / tiers`` above the base with radius
    ``base_radius * (1 - j / tiers)``; the n - 1 drones below the tip are shared out in
    proportion to ring circumference (largest remainder), evenly spaced on each ring, odd
    rings turned half a step. Default ``tiers`` makes ring gaps close to drone gaps.
    """
    n, height, radius = count(n), positive("height", height), positive("base_radius",
                                                                        base_radius)
    m = n - 1
    if tiers is None:
        tiers = max(1, min(m, round(math.sqrt(height * m / (math.pi * radius)))))
    tiers = whole("tiers", tiers)
    level = np.arange(tiers) / tiers
    counts = apportion(m, 1.0 - level)
    ring = np.repeat(np.arange(tiers), counts)
    k = np.arange(m) - np.repeat(np.cumsum(counts) - counts, counts)
    theta = 2.0 * math.pi * (k + 0.5 * (ring % 2)) / np.maximum(counts[ring], 1)
    rho = radius * (1.0 - level[ring])
    rings = np.column_stack([rho * np.cos(theta), rho * np.sin(theta),
                             height * (level[ring] - 0.5)])
    return np.vstack([[0.0, 0.0, height / 2.0], rings])


def pyramid(n: int, base: float = 3.0, height: float = 2.0,
            layers: int | None = None) -> np.ndarray:
    """A square pyramid: an apex plus axis-aligned square outlines shrinking to the top.

    Layer j of ``layers`` sits at ``j * height / layers`` above the base with edge
    ``base * (1 - j / layers)`` m; the n - 1 drones below the apex are shared out in
    proportion to layer perimeter, each layer's outline filled as ``square`` does.
    """
    n, base, height = count(n), positive("base", base), positive("height", height)
    m = n - 1
    if layers is None:
        layers = max(1, min(m, round(math.sqrt(height * m / (2.0 * base)))))
    layers = whole("layers", layers)
    level = np.arange(layers) / layers
    counts = apportion(m, 1.0 - level)
    parts = [np.array([[0.0, 0.0, height / 2.0]])]
    for j in np.flatnonzero(counts):
        corners = regular(4, base * (1.0 - level[j]) / math.sqrt(2.0), math.pi / 4.0)
        xy = outline(corners, np.arange(4), int(counts[j]))
        parts.append(np.column_stack([xy, np.full(len(xy), height * (level[j] - 0.5))]))
    return np.vstack(parts)


def helix(n: int, radius: float = 1.5, height: float = 3.0, turns: float = 2.0) -> np.ndarray:
    """``n`` points evenly in parameter along a helix about Z, rising ``height`` m.

    Starts at +X on the bottom (z = -height/2) and turns counter-clockwise seen from above;
    every point is exactly ``radius`` m from the Z axis.
    """
    n, radius, height = count(n), positive("radius", radius), positive("height", height)
    turns = positive("turns", turns, unit="")
    t = np.linspace(0.0, 1.0, n) if n > 1 else np.array([0.5])
    theta = 2.0 * math.pi * turns * t
    return np.column_stack([radius * np.cos(theta), radius * np.sin(theta),
                            height * (t - 0.5)])


cone = tree
