"""Relative commands on the current swarm: pure functions from positions to goals.

Every function takes ``positions`` (N, 3) m, world frame (X forward, Y left, Z up), and
returns new goals (N, 3) m in the same drone order (row i is drone i's goal), except
``opposite_permutation`` which returns a permutation to index them with.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy.optimize import linear_sum_assignment
from scipy.sparse import csr_array
from scipy.sparse.csgraph import min_weight_full_bipartite_matching
from scipy.spatial import cKDTree
from scipy.spatial.distance import cdist

from skysim.formations.primitives import min_spacing
from skysim.types import as_points

DENSE_ASSIGNMENT_MAX = 2000
"""Above this many drones the opposite matching uses a sparse nearest-candidate graph."""


def translate(positions: Any, offset: Any) -> np.ndarray:
    """Move every drone by ``offset`` (3,) m, world frame."""
    return as_points(positions) + _vector(offset, 3, "offset")


def set_altitude(positions: Any, z: float) -> np.ndarray:
    """Shift vertically so the mean altitude is ``z`` m; the shape is kept."""
    points = as_points(positions).copy()
    points[:, 2] += _finite(z, "altitude") - points[:, 2].mean()
    return points


def at_height(positions: Any, z: float) -> np.ndarray:
    """Every drone straight up or down to ``z`` m (take-off, landing, "every drone to 3 m")."""
    points = as_points(positions).copy()
    points[:, 2] = _finite(z, "height")
    return points


def mirror(positions: Any, axes: str) -> np.ndarray:
    """Reflected through the centroid along ``axes``: "y" left-right, "x" front-back, "xy"
    each drone to the point opposite it (seen from above); heights kept."""
    points = as_points(positions).copy()
    index = {"x": [0], "y": [1], "xy": [0, 1]}[axes]
    points[:, index] = 2.0 * points[:, index].mean(axis=0) - points[:, index]
    return points


def rotate_about_vertical(positions: Any, angle_rad: float, centre: Any = None) -> np.ndarray:
    """Rotate by ``angle_rad`` about the vertical axis through ``centre``.

    Positive angles turn counter-clockwise seen from above (X towards Y). ``centre``:
    (2,) or (3,) m, world frame, only x and y used; default the centroid.
    """
    points = as_points(positions)
    pivot = _pivot(points, centre)[:2]
    c, s = math.cos(_finite(angle_rad, "angle")), math.sin(angle_rad)
    out = points.copy()
    rel = points[:, :2] - pivot
    out[:, :2] = pivot + rel @ np.array([[c, s], [-s, c]])
    return out


def scale_about_centre(positions: Any, factor: float, centre: Any = None) -> np.ndarray:
    """Scale distances from ``centre`` (3,) m (default the centroid) by ``factor`` > 0."""
    points = as_points(positions)
    factor = _finite(factor, "scale factor")
    if factor <= 0.0:
        raise ValueError(f"scale factor must be positive, got {factor!r}")
    pivot = _pivot(points, centre)
    return pivot + factor * (points - pivot)


def converge(positions: Any, point: Any) -> np.ndarray:
    """Every drone's goal is ``point`` (3,) m (the safety filter keeps them apart)."""
    points = as_points(positions)
    return np.tile(_vector(point, 3, "point"), (len(points), 1))


def opposite_permutation(positions: Any) -> np.ndarray:
    """(N,) int: ``perm[i]`` is the drone directly opposite drone i.

    The permutation minimises sum_i |positions[perm[i]] - (2c - positions[i])|^2, c the
    centroid: each drone is matched to the point reflection of itself through the centre.
    For a centrally symmetric formation (even-N circle, full grid) this is the exact
    involution. Swap goals are ``positions[perm]``. When every drone's nearest point to its
    reflection is a different drone, that is optimal and found with a KD-tree; otherwise a
    dense assignment is solved (N <= DENSE_ASSIGNMENT_MAX) or, above, a sparse one over
    nearest candidates (optimal within them; seconds for a 10,000-drone random cloud).
    """
    points = as_points(positions)
    n = len(points)
    if n == 0:
        return np.zeros(0, dtype=np.int64)
    mirrored = 2.0 * points.mean(axis=0) - points
    tree = cKDTree(points)
    _, nearest = tree.query(mirrored, k=1)
    # Each row's minimum is a lower bound on its share, so a bijection of minima is optimal.
    if len(np.unique(nearest)) == n:
        return nearest.astype(np.int64)
    if n <= DENSE_ASSIGNMENT_MAX:
        cost = cdist(mirrored, points, "sqeuclidean")  # 15x faster than broadcasting
        return linear_sum_assignment(cost)[1].astype(np.int64)
    return _sparse_opposite(points, mirrored, tree)


def _sparse_opposite(points: np.ndarray, mirrored: np.ndarray, tree: cKDTree) -> np.ndarray:
    """Optimal over the graph joining each drone to its k nearest reflections and each
    reflection to its k nearest drones (k grows until a full matching exists)."""
    n = len(points)
    mirror_tree = cKDTree(mirrored)
    k = 8
    while True:
        k = min(k, n)
        _, near_drones = tree.query(mirrored, k=k)
        _, near_mirrors = mirror_tree.query(points, k=k)
        own = np.repeat(np.arange(n), k)
        key = np.unique(np.concatenate([own * n + near_drones.ravel(),
                                        near_mirrors.ravel() * n + own]))
        rows, cols = key // n, key % n
        # +1 keeps zero-cost edges explicit; it adds n to every full matching alike.
        cost = ((mirrored[rows] - points[cols]) ** 2).sum(axis=1) + 1.0
        try:
            graph = csr_array((cost, (rows, cols)), shape=(n, n))
            return min_weight_full_bipartite_matching(graph)[1].astype(np.int64)
        except ValueError:
            if k == n:
                raise
            k *= 4


def _pivot(points: np.ndarray, centre: Any) -> np.ndarray:
    if centre is None:
        return points.mean(axis=0)
    vector = np.asarray(centre, dtype=np.float64).ravel()
    if vector.shape == (2,):
        vector = np.append(vector, points[:, 2].mean() if len(points) else 0.0)
    return _vector(vector, 3, "centre")


def _vector(value: Any, size: int, name: str) -> np.ndarray:
    vector = np.asarray(value, dtype=np.float64)
    if vector.shape != (size,) or not np.isfinite(vector).all():
        raise ValueError(f"{name} must be {size} finite numbers, got {value!r}")
    return vector


def _finite(value: float, name: str) -> float:
    number = float(value)
    if not math.isfinite(number):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return number


def measure_formation(positions: np.ndarray, measure: str) -> float:
    """A size of the formation at ``positions`` (N, 3) m, in m.

    "radius": mean distance of the drones from their centroid (a circle's radius);
    "diameter" and "width": twice the largest such distance (a circle's diameter);
    "spacing": the smallest distance between two drones.
    """
    points = np.asarray(positions, dtype=np.float64)
    offsets = np.linalg.norm(points - points.mean(axis=0), axis=1)
    if measure == "radius":
        return float(offsets.mean())
    if measure in ("diameter", "width"):
        return 2.0 * float(offsets.max())
    if measure == "spacing":
        return min_spacing(points) if len(points) > 1 else 0.0
    raise ValueError(f"unknown measure {measure!r}; valid: radius, diameter, width, spacing")


def ramp_heights(points: Any, low: float, high: float) -> np.ndarray:
    """``points`` (N, 3) m with heights spread evenly from ``low`` to ``high`` m, x, y kept.

    The order is around the centroid (seen from above) for a round formation, and along its
    long axis for an elongated one (a line becomes a slope): each drone keeps its place and
    the heights rise step by step in that order.
    """
    points = as_points(points).copy()
    n = len(points)
    if n == 0:
        return points
    xy = points[:, :2] - points[:, :2].mean(axis=0)
    _, spread, axes = np.linalg.svd(xy, full_matrices=False)
    if n > 1 and spread[0] > 3.0 * max(spread[-1], 1e-9):
        axis = axes[0]
        order = np.argsort(xy @ axis, kind="stable")
    else:
        order = np.argsort(np.arctan2(xy[:, 1], xy[:, 0]), kind="stable")
    heights = np.linspace(low, high, n) if n > 1 else np.array([(low + high) / 2.0])
    points[order, 2] = heights
    return points
