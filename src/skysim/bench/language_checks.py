"""The geometric checks of the language benchmark, one small pure function each.

Every check takes goals ``G`` (N, 3) m, world, and returns None when it holds or a one-line
reason when it does not. Shape checks (`SHAPE_CHECKS`) look at ``G`` alone. Per-drone checks
(`DRONE_CHECKS`) compute where each drone should be from the start ``P`` (N, 3) m and are
judged by `compare`: drone i against drone i when the plan is ordered, and as sets (the best
one-to-one matching) when it is not. Tolerances are those of the case schema
(docs/language.md).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from scipy.optimize import linear_sum_assignment
from scipy.spatial import cKDTree
from scipy.spatial.distance import cdist

TOL_M = 0.05
"""Tolerance of positions, heights and extents, m."""
RADIUS_REL = 0.02
SPACING_REL = 0.05
OFFSET_TOL_M = 0.01
POSE_TOL_M = 0.02
"""Tolerance of rotations, scalings, mirrors and 'the same as the start', m."""
_PLANES = {"xy": (2, (0, 1)), "xz": (1, (0, 2)), "yz": (0, (1, 2))}
_AXIS = "xyz"

Expected = tuple[np.ndarray, tuple[int, ...], float]
"""Expected positions (N, 3) m, the columns compared, the tolerance m."""
ShapeCheck = Callable[[np.ndarray, Any], "str | None"]
DroneCheck = Callable[[np.ndarray, Any], Expected]


def _off(name: str, got: float, want: float, tol: float) -> str | None:
    if abs(got - want) <= tol:
        return None
    return f"{name} is {got:.3f} m, expected {want:g} ± {tol:.3g} m"


def _distances(goals: np.ndarray) -> np.ndarray:
    """Each goal's 3D distance from the goals' centroid, (N,) m."""
    return np.linalg.norm(goals - goals.mean(axis=0), axis=1)


def _nearest(goals: np.ndarray) -> np.ndarray:
    """Each goal's nearest-neighbour distance, (N,) m; needs N >= 2."""
    return cKDTree(goals).query(goals, k=2)[0][:, 1]


def check_centroid_xy(goals: np.ndarray, xy: list[float]) -> str | None:
    """The centroid of G in x, y is (x, y) within 0.05 m."""
    c = goals[:, :2].mean(axis=0)
    if np.hypot(*(c - np.asarray(xy, dtype=float))) <= TOL_M:
        return None
    return f"centroid_xy is ({c[0]:.3f}, {c[1]:.3f}) m, expected ({xy[0]:g}, {xy[1]:g}) m"


def check_centroid_z(goals: np.ndarray, z: float) -> str | None:
    """The centroid of G in z is z within 0.05 m."""
    return _off("centroid_z", float(goals[:, 2].mean()), z, TOL_M)


def check_z(goals: np.ndarray, h: float) -> str | None:
    """Every goal's z is h within 0.05 m."""
    i = int(np.argmax(np.abs(goals[:, 2] - h)))
    return _off(f"z of goal {i}", float(goals[i, 2]), h, TOL_M)


def check_z_min(goals: np.ndarray, h: float) -> str | None:
    """The lowest goal's z is h within 0.05 m."""
    return _off("z_min", float(goals[:, 2].min()), h, TOL_M)


def check_z_max(goals: np.ndarray, h: float) -> str | None:
    """The highest goal's z is h within 0.05 m."""
    return _off("z_max", float(goals[:, 2].max()), h, TOL_M)


def radius_tolerance(r: float) -> float:
    """Tolerance of a radius r, m: max(0.05 m, 2 % of r)."""
    return max(TOL_M, RADIUS_REL * r)


def check_radius(goals: np.ndarray, r: float) -> str | None:
    """Every goal is r from G's centroid (3D) within max(0.05, 2 % of r)."""
    d = _distances(goals)
    i = int(np.argmax(np.abs(d - r)))
    return _off(f"radius of goal {i}", float(d[i]), r, radius_tolerance(r))


def check_max_radius(goals: np.ndarray, r: float) -> str | None:
    """The farthest goal from G's centroid is r from it, within max(0.05, 2 % of r)."""
    return _off("max_radius", float(_distances(goals).max()), r, radius_tolerance(r))


def check_equidistant(goals: np.ndarray, _: bool = True) -> str | None:
    """Every goal is the same distance from G's centroid, within 2 % of the mean distance."""
    d = _distances(goals)
    mean = float(d.mean())
    spread = float(np.abs(d - mean).max())
    if spread <= RADIUS_REL * mean + 1e-9:
        return None
    return f"distances from the centroid span {d.min():.3f}..{d.max():.3f} m (not equidistant)"


def check_plane(goals: np.ndarray, plane: str) -> str | None:
    """All goals in one plane of orientation ``plane`` (normal spread <= 0.05 m), not a line."""
    normal, (u, v) = _PLANES[plane]
    spread = float(np.ptp(goals[:, normal]))
    if spread > TOL_M:
        return (f"plane {plane}: goals spread {spread:.3f} m along {_AXIS[normal]} "
                f"(limit {TOL_M:g} m)")
    flat = goals[:, (u, v)] - goals[:, (u, v)].mean(axis=0)
    if len(goals) < 3:
        return f"plane {plane}: {len(goals)} goal(s) lie on one line"
    across = np.abs(flat @ np.linalg.svd(flat, full_matrices=False)[2][-1])
    if float(across.max()) <= TOL_M:
        return f"plane {plane}: the goals lie on one line"
    return None


def check_spacing(goals: np.ndarray, s: float) -> str | None:
    """Every goal's nearest-neighbour distance is s within 5 %."""
    if len(goals) < 2:
        return "spacing: one goal has no neighbour"
    nn = _nearest(goals)
    i = int(np.argmax(np.abs(nn - s)))
    return _off(f"nearest-neighbour distance of goal {i}", float(nn[i]), s, SPACING_REL * s)


def check_min_spacing(goals: np.ndarray, s: float) -> str | None:
    """Every nearest-neighbour distance is at least s − 0.02 m."""
    if len(goals) < 2:
        return None
    nn = _nearest(goals)
    i = int(np.argmin(nn))
    if nn[i] >= s - POSE_TOL_M:
        return None
    return f"goal {i} is {nn[i]:.3f} m from its nearest neighbour, below {s:g} m"


def _extent(axis: int) -> ShapeCheck:
    def check(goals: np.ndarray, size: float) -> str | None:
        return _off(f"extent_{_AXIS[axis]}", float(np.ptp(goals[:, axis])), size, TOL_M)

    check.__doc__ = f"The bounding box of G along {_AXIS[axis]} is this long within 0.05 m."
    check.__name__ = f"check_extent_{_AXIS[axis]}"
    return check


def distinct_count(values: np.ndarray, tol: float = TOL_M) -> int:
    """How many distinct values ``values`` (K,) hold, values closer than ``tol`` being one."""
    ordered = np.sort(values)
    return 1 + int((np.diff(ordered) > tol).sum())


def check_grid(goals: np.ndarray, shape: list[int]) -> str | None:
    """G is a regular a × b grid: the counts of distinct values along the two in-plane axes
    (the normal being the axis of least extent) are {a, b}, in either order."""
    normal = int(np.argmin(np.ptp(goals, axis=0)))
    counts = [distinct_count(goals[:, axis]) for axis in range(3) if axis != normal]
    if sorted(counts) == sorted(shape):
        return None
    axes = "".join(_AXIS[a] for a in range(3) if a != normal)
    return (f"grid: {counts[0]} x {counts[1]} distinct values along {axes}, expected "
            f"{shape[0]} x {shape[1]}")


def check_near(goals: np.ndarray, where: list[float]) -> str | None:
    """Every goal lies within d m of (x, y, z), given as [x, y, z, d]."""
    d = np.linalg.norm(goals - np.asarray(where[:3], dtype=float), axis=1)
    i = int(np.argmax(d))
    if d[i] <= where[3]:
        return None
    return f"goal {i} is {d[i]:.3f} m from ({where[0]:g}, {where[1]:g}, {where[2]:g}), " \
           f"more than {where[3]:g} m"


def match_deviation(goals: np.ndarray, expected: np.ndarray, ordered: bool,
                    tol: float) -> tuple[float, int]:
    """The largest distance, m, between a goal and its expected position, and which drone.

    goals, expected: (N, K) m (K coordinates compared). Ordered: row i against row i.
    Otherwise the one-to-one matching that keeps every pair within ``tol`` where one exists
    (then the least total distance), as sets.
    """
    if ordered:
        d = np.linalg.norm(goals - expected, axis=1)
    else:
        cost = cdist(goals, expected)
        rows, cols = linear_sum_assignment(cost + 1e6 * (cost > tol))
        d = np.zeros(len(goals))
        d[rows] = cost[rows, cols]
    i = int(np.argmax(d)) if len(d) else 0
    return (float(d[i]) if len(d) else 0.0), i


def compare(name: str, goals: np.ndarray, expected: np.ndarray, ordered: bool,
            tol: float) -> str | None:
    """None if every goal is within ``tol`` of its expected position, else a reason."""
    worst, i = match_deviation(goals, expected, ordered, tol)
    if worst <= tol:
        return None
    how = "drone" if ordered else "matched goal"
    return f"{name}: {how} {i} is {worst:.3f} m from where it should be (tolerance {tol:g} m)"


def _about_centroid(start: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    c = start.mean(axis=0)
    return c, start - c


def expect_offset(start: np.ndarray, offset: list[float]) -> Expected:
    """Each drone moved by ``offset`` (dx, dy, dz) m: P_i + offset, within 0.01 m."""
    return start + np.asarray(offset, dtype=float), (0, 1, 2), OFFSET_TOL_M


def expect_xy_unchanged(start: np.ndarray, _: bool = True) -> Expected:
    """Each drone keeps its x and y, within 0.01 m (z is free)."""
    return start, (0, 1), OFFSET_TOL_M


def expect_rotation(start: np.ndarray, degrees: float) -> Expected:
    """c + R_z(θ)(P_i − c), θ counter-clockwise seen from above, within 0.02 m."""
    c, rel = _about_centroid(start)
    t = np.radians(degrees)
    rz = np.array([[np.cos(t), -np.sin(t), 0.0], [np.sin(t), np.cos(t), 0.0], [0, 0, 1.0]])
    return c + rel @ rz.T, (0, 1, 2), POSE_TOL_M


def expect_scale(start: np.ndarray, k: float) -> Expected:
    """c + k (P_i − c), within 0.02 m."""
    c, rel = _about_centroid(start)
    return c + k * rel, (0, 1, 2), POSE_TOL_M


def expect_mirror_y(start: np.ndarray, _: bool = True) -> Expected:
    """(x_i, 2 c_y − y_i, z_i): flipped left <-> right about the centroid, within 0.02 m."""
    out = start.copy()
    out[:, 1] = 2 * start[:, 1].mean() - start[:, 1]
    return out, (0, 1, 2), POSE_TOL_M


def expect_reflect_xy(start: np.ndarray, _: bool = True) -> Expected:
    """(2 c_x − x_i, 2 c_y − y_i, z_i): every drone to the opposite side, within 0.02 m."""
    out = start.copy()
    out[:, :2] = 2 * start[:, :2].mean(axis=0) - start[:, :2]
    return out, (0, 1, 2), POSE_TOL_M


def check_same_as(goals: np.ndarray, start: np.ndarray) -> str | None:
    """G equals P as a set, within 0.02 m (whatever the plan's order)."""
    return compare("same_as start", goals, start, False, POSE_TOL_M)


SHAPE_CHECKS: dict[str, ShapeCheck] = {
    "centroid_xy": check_centroid_xy, "centroid_z": check_centroid_z, "z": check_z,
    "z_min": check_z_min, "z_max": check_z_max, "radius": check_radius,
    "max_radius": check_max_radius, "equidistant": check_equidistant, "plane": check_plane,
    "spacing": check_spacing, "min_spacing": check_min_spacing, "extent_x": _extent(0),
    "extent_y": _extent(1), "extent_z": _extent(2), "grid": check_grid, "near": check_near,
}
DRONE_CHECKS: dict[str, DroneCheck] = {
    "offset": expect_offset, "xy_unchanged": expect_xy_unchanged,
    "rotation_deg": expect_rotation, "scale": expect_scale, "mirror_y": expect_mirror_y,
    "reflect_xy": expect_reflect_xy,
}
"""Per-drone checks: start (N, 3) and the value -> (expected (N, 3), columns compared, tol)."""
