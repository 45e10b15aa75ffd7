"""Per-tick series of a run: separation, speed, filter intervention, collisions, settling.

Pure functions over a `Recording`'s arrays, the building blocks of
`skysim.telemetry.metrics` (which states the definitions: landed, d_min, collision, ...).
Every function works on any span of ticks, so a long run can be measured chunk by chunk.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial import cKDTree

from skysim.config import ApfParams
from skysim.telemetry.recorder import Recording

LANDED_HEIGHT_M = 0.02
"""A drone whose centre is at or below this height is on the ground, m."""

_PAIRWISE_MAX_N = 200  # above this a KD-tree per tick beats all-pairs differences
_CHUNK_ELEMENTS = 4_000_000  # bound on the (ticks, pairs, 3) temporary


def landed_mask(positions: np.ndarray) -> np.ndarray:
    """positions: (T, N, 3) m. Returns (T, N) bool, drones on the ground (z <= 0.02 m)."""
    return np.asarray(positions)[..., 2] <= LANDED_HEIGHT_M


def min_distance_series(positions: np.ndarray, landed: np.ndarray | None = None
                        ) -> np.ndarray:
    """positions: (T, N, 3) m. Returns (T,) m, the minimum inter-agent distance per tick
    (inf where N < 2). landed: (T, N) bool, if given: pairs of two landed drones are left
    out (inf where no other pair is left)."""
    positions = np.asarray(positions, dtype=np.float64)
    ticks, n = positions.shape[:2]
    if n < 2:
        return np.full(ticks, math.inf)
    if n <= _PAIRWISE_MAX_N:
        i, j = np.triu_indices(n, 1)
        step = max(1, _CHUNK_ELEMENTS // (3 * i.size))
        out = np.empty(ticks)
        for start in range(0, ticks, step):
            chunk = positions[start:start + step]
            diff = chunk[:, i] - chunk[:, j]
            squared = np.einsum("tpk,tpk->tp", diff, diff)
            if landed is not None:
                parked = landed[start:start + step]
                squared[parked[:, i] & parked[:, j]] = math.inf
            out[start:start + step] = np.sqrt(squared.min(axis=1))
        return out
    if landed is None:  # k=2: the nearest neighbour other than the point itself.
        return np.array([cKDTree(p).query(p, k=2)[0][:, 1].min() for p in positions])
    return np.array([_airborne_min_distance(p, down) for p, down in zip(positions, landed,
                                                                         strict=True)])


def _airborne_min_distance(p: np.ndarray, landed: np.ndarray) -> float:
    """Smallest distance, m, between drones p (N, 3) m of which one at least is airborne
    (landed: (N,) bool): among the airborne, and from each landed one to the airborne."""
    air = p[~landed]
    if len(air) == 0:
        return math.inf
    tree = cKDTree(air)
    best = tree.query(air, k=2)[0][:, 1].min() if len(air) > 1 else math.inf
    if landed.any():
        best = min(best, tree.query(p[landed], k=1)[0].min())
    return float(best)


def intervention_series(recording: Recording, apf: ApfParams | None = None,
                        previous: np.ndarray | None = None) -> np.ndarray:
    """(T, N) m/s: how much the filter changed each drone's command each tick,
    |u_sent - u_nominal|, with u_nominal = sat(Kp (goal - p), v_max) the APF attraction
    (every filter's nominal) at the state the filter saw: the previous tick's positions
    (tick 0 uses ``previous`` (N, 3) m, the tick before the recording, else its own, the
    start not being recorded). Includes any deadlock bias."""
    apf = apf or ApfParams()
    if recording.ticks == 0:
        return np.zeros((0, recording.n))
    first = recording.positions[:1] if previous is None else np.asarray(previous)[None]
    seen = np.concatenate([first, recording.positions[:-1]])
    nominal = apf.kp * (recording.goals - seen)
    speed = np.linalg.norm(nominal, axis=-1, keepdims=True)
    nominal *= apf.v_max / np.maximum(speed, apf.v_max)
    return np.linalg.norm(recording.commands - nominal, axis=-1)


def speed_series(velocities: np.ndarray) -> np.ndarray:
    """velocities: (T, N, 3) m/s. Returns (T, N) m/s, each drone's speed per tick."""
    return np.linalg.norm(np.asarray(velocities, dtype=np.float64), axis=-1)


def collision_pairs(positions: np.ndarray, distance: float,
                    min_distances: np.ndarray | None = None,
                    landed: np.ndarray | None = None) -> set[tuple[int, int]]:
    """positions: (T, N, 3) m; distance: m. Returns every pair (i, j), i < j, whose centre
    distance was strictly below ``distance`` at some tick, leaving out pairs of two landed
    drones where landed (T, N) bool is given. ``min_distances`` (T,) m is
    `min_distance_series(positions, landed)` if already known (only ticks below are
    searched)."""
    positions = np.asarray(positions, dtype=np.float64)
    if positions.shape[1] < 2:
        return set()
    d_min = (min_distance_series(positions, landed) if min_distances is None
             else min_distances)
    pairs: set[tuple[int, int]] = set()
    for tick in np.flatnonzero(d_min < distance):
        p = positions[tick]
        found = cKDTree(p).query_pairs(distance, output_type="ndarray")
        close = np.linalg.norm(p[found[:, 0]] - p[found[:, 1]], axis=1) < distance
        if landed is not None:
            close &= ~(landed[tick, found[:, 0]] & landed[tick, found[:, 1]])
        pairs.update((int(a), int(b)) for a, b in found[close])
    return pairs


def convergence_time(times: np.ndarray, positions: np.ndarray, goals: np.ndarray,
                     tolerance: float, start_time: float,
                     end_time: float = math.inf) -> float | None:
    """Seconds from ``start_time`` until every drone is within ``tolerance`` m of its goal
    and stays so for every tick in [start_time, end_time); None if that never happens
    (including when the window holds no tick). times: (T,) s; positions: (T, N, 3) m;
    goals: (T, N, 3) or (N, 3) m."""
    times = np.asarray(times, dtype=np.float64)
    window = (times >= start_time) & (times < end_time)
    goals = np.asarray(goals, dtype=np.float64)
    settled = np.zeros(times.size, bool)
    settled[window] = within_tolerance(np.asarray(positions)[window],
                                       goals[window] if goals.ndim == 3 else goals, tolerance)
    return settle_time(times, settled, start_time, end_time)


def within_tolerance(positions: np.ndarray, goals: np.ndarray, tolerance: float
                     ) -> np.ndarray:
    """positions, goals: (T, N, 3) m (goals may be (N, 3)). Returns (T,) bool: every drone
    within ``tolerance`` m (<=) of its goal at that tick."""
    error = np.linalg.norm(np.asarray(positions) - goals, axis=-1)
    return (error <= tolerance).all(axis=-1)


def settle_time(times: np.ndarray, settled: np.ndarray, start_time: float,
                end_time: float = math.inf) -> float | None:
    """`convergence_time` from a ``settled`` (T,) bool series (`within_tolerance`):
    seconds from ``start_time`` to the first tick of [start_time, end_time) from which
    every tick to the window's end is settled; None if the last one is not (or no tick)."""
    window = np.flatnonzero((times >= start_time) & (times < end_time))
    if window.size == 0:
        return None
    inside = np.asarray(settled)[window]
    if not inside[-1]:
        return None
    outside = np.flatnonzero(~inside)
    first = 0 if outside.size == 0 else int(outside[-1]) + 1
    return float(times[window[first]] - start_time)
