"""The CBF's box barrier (2): the geofence and the ground as per-axis velocity bounds.

For drone i and axis k, with floor f_i (the fence's z_min, or the ground z = 0 for a
drone that is landing) as the lower face of z,

    x_k+ - lower_k >= (1 - gamma_f)(x_k - lower_k),   upper_k - x_k+ >= (1 - gamma_f)(upper_k - x_k)

i.e. -gamma_f (x_k - lower_k) / dt <= u_k <= gamma_f (upper_k - x_k) / dt, intersected with
|u_k| <= v_max. A drone already outside a face (a drone resting on the ground below z_min,
a lagged backend overshooting) gets "do not go further out" from that face instead of
"come back now": the bound is clipped at 0, so being at rest is always feasible and it may
move back in at any speed the limit allows. Only the floor is ever relaxed, and only for
drones whose goal lies below the fence floor (a landing: `skysim.guard` lets only a
landing plan put goals there, at z = 0); the sides and the ceiling always hold.
"""

from __future__ import annotations

import numpy as np

from skysim.config import Geofence

GROUND_Z_M = 0.0
"""Height of the ground, m, world: the floor of a landing drone."""


def landing_floor(goals: np.ndarray, fence: Geofence) -> np.ndarray:
    """The floor of each drone, (N,) m: the ground for goals (N, 3) m below z_min (a
    landing), the fence's z_min for every other drone."""
    return np.where(goals[:, 2] < fence.z_min, GROUND_Z_M, fence.z_min)


def fence_box(p: np.ndarray, dt: float, v_max: float, gamma_f: float, fence: Geofence,
              floor: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Bounds (lo, hi), each (N, 3) m/s, with lo <= 0 <= hi, on the velocity of drones at
    p (N, 3) m for one step of dt s; floor: (N,) m, the lower face of z per drone
    (default: the fence's z_min)."""
    lower = np.broadcast_to(np.asarray(fence.lower), p.shape).copy()
    if floor is not None:
        lower[:, 2] = floor
    upper = np.asarray(fence.upper)
    g = gamma_f / dt
    hi = np.clip(g * (upper - p), 0.0, v_max)
    lo = np.clip(-g * (p - lower), -v_max, 0.0)
    return lo, hi
