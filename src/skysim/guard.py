"""The waypoint guard: a plan is accepted whole or rejected whole, with a reason.

The paper's first safety stage: any goal outside the geofence (X, Y in [-10, 10] m,
Z in [0.2, 5] m) rejects the plan and the swarm holds. We also refuse a wrong goal count
and non-finite numbers, which an LLM (or a bug) can produce. The one exception is a
landing plan (`skysim.types.Plan.landing`): its goals may sit on the ground, z = 0 exactly
(within GROUND_TOLERANCE_M), below the fence floor; x and y are still fenced.
"""

from __future__ import annotations

import numpy as np

from skysim.config import Geofence
from skysim.errors import PlanRejected

_AXES = "xyz"
GROUND_TOLERANCE_M = 1e-9
"""A landing goal's z within this of 0 m counts as on the ground (and is returned as 0)."""


def check_goals(goals: object, n: int, geofence: Geofence, *, landing: bool = False
                ) -> np.ndarray:
    """Return goals as a float64 (n, 3) array, m, world; raise `PlanRejected` if unsafe.

    Rejects: a shape other than (n, 3), any NaN/inf, any goal outside the geofence box.
    landing: the plan lands (`Plan.landing`), so goals with z = 0 (ground level, within
    GROUND_TOLERANCE_M) pass the z check and come back with z = 0.0 exactly; any other z
    still needs [z_min, z_max].
    """
    try:
        points = np.asarray(goals, dtype=np.float64)
    except (TypeError, ValueError):
        raise PlanRejected("plan goals are not a list of [x, y, z] numbers") from None
    if points.ndim != 2 or points.shape[1] != 3:
        raise PlanRejected(f"plan goals must be N×3, got shape {points.shape}")
    if points.shape[0] != n:
        raise PlanRejected(f"plan has {points.shape[0]} goals for {n} drones")
    bad = ~np.isfinite(points).all(axis=1)
    if bad.any():
        raise PlanRejected(f"{int(bad.sum())} goal(s) are not finite numbers "
                           f"(first: drone {int(np.argmax(bad))})")
    grounded = np.zeros(len(points), dtype=bool)
    if landing:
        grounded = np.abs(points[:, 2]) <= GROUND_TOLERANCE_M
        points = points.copy()
        points[grounded, 2] = 0.0
    _check_fence(points, geofence, grounded)
    return points


def _check_fence(points: np.ndarray, geofence: Geofence, grounded: np.ndarray) -> None:
    """grounded: (N,) bool, goals on the ground whose z is not fenced (a landing)."""
    lower = np.asarray(geofence.lower)
    upper = np.asarray(geofence.upper)
    below = points < lower
    below[grounded, 2] = False
    above = points > upper
    outside = (below | above).any(axis=1)
    if not outside.any():
        return
    i = int(np.argmax(outside))
    axis = int(np.argmax(below[i] | above[i]))
    value = points[i, axis]
    limit = lower[axis] if below[i, axis] else upper[axis]
    relation = "<" if below[i, axis] else ">"
    raise PlanRejected(
        f"{int(outside.sum())} of {len(points)} goals are outside the geofence "
        f"(x, y in [{geofence.x_min:g}, {geofence.x_max:g}] m, z in "
        f"[{geofence.z_min:g}, {geofence.z_max:g}] m): goal {i} has "
        f"{_AXES[axis]} = {value:.2f} m {relation} {limit:g} m"
    )
