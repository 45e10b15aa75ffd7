"""Deadlock detection and resolution for reactive safety filters (used by CBF and APF).

A drone is *blocked* in a tick when it is farther than the goal tolerance from its goal,
its nominal speed is not negligible, it has a neighbour row in the filter, the filter
changed its command (|u - u_bias| > BLOCK_EPS_MPS) and its speed towards the goal,
u . u0 / |u0|, is below ``cbf.deadlock_progress`` |u0|. (A drone held only by the
geofence is not in a deadlock: turning its nominal would only aim it at the fence.)
Each drone keeps a blocked time b_i (s): it grows by dt
while blocked, up to max(detect, ramp), and decays by DECAY_RATE dt otherwise
(hysteresis, so the bias fades out smoothly and quickly once the drone is free).
A drone blocked for ``cbf.deadlock_detect_s`` counts as one detected deadlock.

Resolution: the nominal velocity of a drone with b_i > 0 is turned to the drone's
*right*, towards u0 x Z (clockwise seen from above), by

    theta_i = deadlock_max_angle * min(1, b_i / deadlock_ramp_s).

Two drones meeting head-on both turn right and pass each other; a ring of drones swapping
through its centre forms a roundabout. The rule is the same for every drone, so it is
consistent, and it changes only the *nominal*: the CBF still certifies every command, so
the separation guarantee is untouched. (Under APF, `skysim.safety.apf.ApfFilter`, the
nominal is the clamped attraction and the rotated one enters Eq. 2 in its place.) Drones
whose goal lies within r_min of another drone's goal (converge-to-a-point) can never all
arrive; they get no bias, so such a swarm settles (and the session reports it as stalled)
instead of circling forever.
A steep nominal (climbing or descending through other layers) turns towards v x X
instead, so conflicts between layers are resolved the same way.

Escape upwards: a deadlocked drone whose air 1 m above is free (no drone within
ABOVE_CLEAR r_min of that point, `free_above`) also climbs, at CLIMB_MPS times
min(1, ceiling - z), up to ceiling = min(highest goal + ESCAPE_ABOVE_M, geofence top -
ESCAPE_BELOW_TOP_M): a dense pack a few layers deep boxes its drones in sideways, but the air
above it is free, so a drone that cannot get past its neighbours goes over them. Again
only the nominal changes. Measured at N = 1000 (3 layers): 27 -> 39 % arrived in the
lattice swap, 35 -> 52 % in the random permutation, after 120 s.

Priorities for late arrivals: a drone deadlocked (blocked >= detect time) next to drones
already settled at their goals makes them yield: each settled neighbour within
YIELD_RADIUS_M gets a nominal push away from it (`yield_velocities`), so a slot the
others have closed around opens, and they return once the late drone moves on.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy.spatial import cKDTree

from skysim.config.cbf import CbfParams

BLOCK_EPS_MPS = 0.02
"""The filter must have changed a command by more than this for it to count as blocked."""
DECAY_RATE = 2.0
"""Blocked time decays this many times faster than it grows (the bias fades in ~ramp/2)."""
YIELD_RADIUS_M = 1.5
"""Settled drones this close to a deadlocked one make way, m."""
YIELD_SETTLED_M = 0.3
"""A drone this close to its goal counts as settled (and may yield), m."""
YIELD_GAIN = 1.0
"""Yield speed per metre inside YIELD_RADIUS_M, 1/s."""
STEEP = 0.3
"""Below this |v x Z| / |v| a nominal counts as vertical and turns about X instead."""
CLIMB_MPS = 0.3
"""A deadlocked drone climbs at up to this speed (times min(1, ceiling - z)), m/s: the
pack is a few layers deep and the free air above it lets a boxed-in drone out."""
ESCAPE_ABOVE_M = 1.6
"""Deadlocked drones climb up to this far above the highest goal, m ..."""
ESCAPE_BELOW_TOP_M = 0.5
"""... and at least this far below the geofence top, m (1 m and 1 m before: the N = 1000
lattice swap arrived 38 % in 120 s; with 1.6 m and 0.5 m, 42-46 % in three runs; the
outcome is chaotic: after the 2.4 s hold of a rejected route plan it was 38.5 %)."""
ABOVE_CLEAR = 1.0
"""A deadlocked drone climbs only if no drone lies within this many r_min of the point
1 m above it (below 1 m / r_min, so the drone itself never counts)."""
MOVING_EPS_MPS = 1e-3
"""Nominal speeds below this (at or next to the goal) never count as blocked, m/s."""


def goal_conflicts(goals: np.ndarray, r_min: float) -> np.ndarray:
    """(N,) bool: drone i's goal lies within r_min (m) of another goal. goals: (N, 3) m."""
    n = goals.shape[0]
    conflict = np.zeros(n, dtype=bool)
    if n > 1:
        pairs = cKDTree(goals).query_pairs(r_min, output_type="ndarray")
        conflict[pairs.ravel()] = True
    return conflict


def rotate_right(v: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """Turn rows of v (N, 3) by theta (N,) rad towards their right, r = v x Z / |v x Z|
    (clockwise seen from above); a steep v (|v x Z| < STEEP |v|) turns towards v x X
    instead, so vertical conflicts (between layers) are resolved too. |v| is kept."""
    speed = np.linalg.norm(v, axis=1, keepdims=True)
    unit = v / np.maximum(speed, 1e-300)
    right = np.cross(unit, (0.0, 0.0, 1.0))
    steep = np.linalg.norm(right, axis=1) < STEEP
    right[steep] = np.cross(unit[steep], (1.0, 0.0, 0.0))
    right /= np.maximum(np.linalg.norm(right, axis=1, keepdims=True), 1e-300)
    return np.cos(theta)[:, None] * v + (np.sin(theta)[:, None] * speed) * right


def yield_velocities(positions: np.ndarray, goals: np.ndarray, stuck: np.ndarray,
                     tolerance_m: float) -> np.ndarray:
    """(N, 3) m/s: settled drones (within YIELD_SETTLED_M of their goals) step away from
    deadlocked neighbours closer than YIELD_RADIUS_M, at YIELD_GAIN (R - d) along the line
    between them, so a late drone can reach a slot the others have closed around."""
    out = np.zeros_like(positions)
    settled = np.linalg.norm(goals - positions, axis=1) <= max(YIELD_SETTLED_M, tolerance_m)
    movers = np.flatnonzero(stuck)
    if movers.size == 0 or not settled.any():
        return out
    near = cKDTree(positions[movers]).query_ball_point(positions[settled], YIELD_RADIUS_M)
    owner = np.repeat(np.flatnonzero(settled), [len(x) for x in near])
    other = movers[np.concatenate([np.asarray(x, dtype=np.intp) for x in near])]
    if owner.size == 0:
        return out
    diff = positions[owner] - positions[other]
    d = np.maximum(np.linalg.norm(diff, axis=1, keepdims=True), 1e-9)
    push = YIELD_GAIN * (YIELD_RADIUS_M - d) * diff / d
    for axis in range(3):
        out[:, axis] = np.bincount(owner, push[:, axis], positions.shape[0])
    return out


def free_above(positions: np.ndarray, movers: np.ndarray, r_min: float) -> np.ndarray:
    """(M,) bool: no other drone lies within ABOVE_CLEAR r_min of the point 1 m above
    each mover (positions (N, 3) m), i.e. the air a climb would enter is free."""
    tree = cKDTree(positions)
    probe = positions[movers] + (0.0, 0.0, 1.0)
    counts = tree.query_ball_point(probe, ABOVE_CLEAR * r_min, return_length=True)
    return np.asarray(counts) == 0


class DeadlockResolver:
    """Per-drone blocked timers (the only state of the CBF filter) and the bias rule."""

    def __init__(self, params: CbfParams, r_min: float, tolerance_m: float,
                 z_max: float = math.inf) -> None:
        self.params, self.r_min, self.tolerance_m = params, r_min, tolerance_m
        self.z_max = z_max
        self.blocked_s = np.zeros(0)
        self.detected = 0
        self._goals_key: bytes | None = None
        self._eligible = np.zeros(0, dtype=bool)
        self._biased: np.ndarray | None = None

    def _sync(self, goals: np.ndarray) -> None:
        key = goals.tobytes()
        if key == self._goals_key:
            return
        if goals.shape[0] != self.blocked_s.size:
            self.blocked_s = np.zeros(goals.shape[0])
        self._goals_key = key
        self._eligible = ~goal_conflicts(goals, self.r_min)

    def angles(self) -> np.ndarray:
        """(N,) rad, the current right-hand rotation of each drone's nominal."""
        p = self.params
        ramp = np.minimum(1.0, self.blocked_s / p.deadlock_ramp_s)
        return math.radians(p.deadlock_max_angle_deg) * ramp * self._eligible

    def bias(self, positions: np.ndarray, goals: np.ndarray, nominal: np.ndarray
             ) -> np.ndarray:
        """The nominal (N, 3) m/s with blocked drones' rotated to the right and settled
        drones next to a deadlocked one stepping aside (`yield_velocities`)."""
        self._sync(goals)
        theta = self.angles()
        biased = nominal if not theta.any() else rotate_right(nominal, theta)
        stuck = self.blocked_s >= self.params.deadlock_detect_s
        if stuck.any():
            biased = biased + yield_velocities(positions, goals, stuck, self.tolerance_m)
            if CLIMB_MPS > 0:
                ceiling = min(goals[:, 2].max() + ESCAPE_ABOVE_M, self.z_max - ESCAPE_BELOW_TOP_M)
                climb = CLIMB_MPS * np.clip(ceiling - positions[stuck, 2], 0.0, 1.0)
                climb *= free_above(positions, np.flatnonzero(stuck), self.r_min)
                biased = biased.copy()
                biased[stuck, 2] += climb
        self._biased = biased
        return biased

    def update(self, positions: np.ndarray, goals: np.ndarray, nominal: np.ndarray,
               command: np.ndarray, dt: float, crowded: np.ndarray | None = None
               ) -> dict[str, Any]:
        """Advance the timers after a tick; returns counts for the filter's info.

        crowded: (N,) bool, drones with at least one neighbour row in the filter; only they
        can be blocked (a drone held only by the geofence is not in a deadlock, and turning
        its nominal would only point it at the fence: a drone on a fence face with a
        vertical nominal turned about X kept flying into the wall)."""
        self._sync(goals)
        biased = nominal if self._biased is None else self._biased
        speed = np.sqrt(np.einsum("ij,ij->i", nominal, nominal))
        progress = np.einsum("ij,ij->i", command, nominal) / np.maximum(speed, 1e-12)
        away = np.linalg.norm(goals - positions, axis=1) > self.tolerance_m
        changed = np.linalg.norm(command - biased, axis=1) > BLOCK_EPS_MPS
        blocked = (away & changed & (speed > MOVING_EPS_MPS) & self._eligible
                   & (progress < self.params.deadlock_progress * speed))
        if crowded is not None:
            blocked &= crowded
        before = self.blocked_s
        detect = self.params.deadlock_detect_s
        cap = max(detect, self.params.deadlock_ramp_s)
        after = np.where(blocked, np.minimum(before + dt, cap),
                         np.maximum(before - DECAY_RATE * dt, 0.0))
        self.detected += int(((after >= detect) & (before < detect)).sum())
        self.blocked_s = after
        return {"blocked": int(blocked.sum()), "deadlocked": int((after >= detect).sum()),
                "deadlocks_detected": self.detected}
