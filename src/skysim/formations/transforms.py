"""Relative commands on the current swarm: pure functions from positions to goals.

Every function takes ``positions`` (N, 3) m, world frame (X forward, Y left, Z up), and
returns new goals (N, 3) m in the same drone order (row i is drone i's goal). The swap with
the drone opposite is a matching, in ``opposite``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from skysim.formations.primitives import min_spacing
from skysim.types import as_points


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
