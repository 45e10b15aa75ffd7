"""Solid formation shapes in a local frame: sphere, cube, tree (cone), pyramid, helix,
cylinder, torus, tetrahedron and octahedron.

The generators follow `skysim.formations.shapes` (whose ``SHAPES`` lists them all):
``shape(n, **params) -> (n, 3)`` float64 points in metres for any ``n >= 1``; sphere, cube,
helix, cylinder, torus and octahedron are centred on the centre their radius or side refers
to, tree, pyramid and tetrahedron on their axis with the bottom at ``z = -height / 2``.
"""

from __future__ import annotations

import math

import numpy as np

from skysim.formations.primitives import (
    apportion,
    count,
    cube_lattice,
    edges,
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


def cylinder(n: int, radius: float = 1.5, height: float = 3.0,
             rings: int | None = None) -> np.ndarray:
    """Stacked horizontal rings of ``radius`` m about Z, from ``z = -height/2`` to ``+height/2``.

    rings: how many (default: ring gaps close to drone gaps, at least 2 when n >= 2, so the
    bottom and top are both drawn); evenly spaced in height, bottom ring first. The drones
    are shared out equally (the lower rings get the spare ones), evenly spaced on each
    ring from +X, every other ring turned half a step; every point is exactly ``radius`` m
    from the Z axis.
    """
    n, radius, height = count(n), positive("radius", radius), positive("height", height)
    if rings is None:
        k = round((1.0 + math.sqrt(1.0 + 4.0 * n * height / (2.0 * math.pi * radius))) / 2.0)
        rings = 1 if n == 1 else min(n, max(2, k))
    rings = whole("rings", rings)
    if rings > n:
        raise ValueError(f"a cylinder of {rings} rings needs at least {rings} drones, "
                         f"the swarm has {n}")
    counts = n // rings + (np.arange(rings) < n % rings)
    ring = np.repeat(np.arange(rings), counts)
    k = np.arange(n) - np.repeat(np.cumsum(counts) - counts, counts)
    theta = 2.0 * math.pi * (k + 0.5 * (ring % 2)) / counts[ring]
    z = height * (ring / (rings - 1) - 0.5) if rings > 1 else np.zeros(n)
    return np.column_stack([radius * np.cos(theta), radius * np.sin(theta), z])


def torus(n: int, major_radius: float = 2.0, minor_radius: float = 0.5) -> np.ndarray:
    """``n`` points spread evenly over a torus about Z (lying flat, a ring doughnut).

    major_radius: from the Z axis to the tube's centre-line, m; minor_radius: the tube's, m
    (below the major radius). The tube is cut into about ``sqrt(n * minor / major)`` circles
    of constant tube angle (the first the outer equator), drones shared out in proportion
    to their circumference, so the density is even; every point is exactly
    ``minor_radius`` from the tube's centre-line.
    """
    n, big, small = count(n), positive("major_radius", major_radius), positive(
        "minor_radius", minor_radius)
    if small >= big:
        raise ValueError(f"a torus's minor radius ({small:g} m) must be below its major "
                         f"radius ({big:g} m)")
    k = min(n, max(1, round(math.sqrt(n * small / big))))
    v = 2.0 * math.pi * np.arange(k) / k
    counts = apportion(n, big + small * np.cos(v))
    ring = np.repeat(np.arange(k), counts)
    i = np.arange(n) - np.repeat(np.cumsum(counts) - counts, counts)
    u = 2.0 * math.pi * (i + 0.5 * (ring % 2)) / np.maximum(counts[ring], 1)
    rho = big + small * np.cos(v[ring])
    return np.column_stack([rho * np.cos(u), rho * np.sin(u), small * np.sin(v[ring])])


def tetrahedron(n: int, side: float = 2.0) -> np.ndarray:
    """A regular tetrahedron of edge ``side`` m, a face flat at the bottom.

    Centred like the pyramid: on its vertical axis, bottom at ``z = -h/2`` and apex at
    ``+h/2``, h = side × sqrt(2/3) its height. The 4 vertices first (the base's,
    counter-clockwise from +X, then the apex on +Z; n < 4: the first n), the other drones
    shared out evenly over the 6 edges, each edge cut into equal steps (`edges`).
    """
    n, side = count(n), positive("side", side)
    half = side * math.sqrt(2.0 / 3.0) / 2.0
    base = np.column_stack([regular(3, side / math.sqrt(3.0), 0.0), np.full(3, -half)])
    vertices = np.vstack([base, [0.0, 0.0, half]])
    return edges(vertices, np.array([(0, 1), (1, 2), (2, 0), (0, 3), (1, 3), (2, 3)]), n)


_OCTAHEDRON_EDGES = np.array([(a, b) for a in range(6) for b in range(a + 1, 6)
                              if b != a + 1 or a % 2])
"""Vertex pairs of the octahedron's 12 edges (all but the opposite pairs 0-1, 2-3, 4-5)."""


def octahedron(n: int, side: float = 2.0) -> np.ndarray:
    """A regular octahedron of edge ``side`` m, its vertices on the axes, centred on 0.

    The 6 vertices first (+X, −X, +Y, −Y, +Z, −Z; n < 6: the first n, so 4 is the middle
    square), the other drones shared out evenly over the 12 edges, each cut into equal steps.
    """
    n, half = count(n), positive("side", side) / math.sqrt(2.0)
    vertices = half * np.vstack([np.eye(3), -np.eye(3)])[[0, 3, 1, 4, 2, 5]]
    return edges(vertices, _OCTAHEDRON_EDGES, n)


cone = tree
