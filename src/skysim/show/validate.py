"""Validating a planned show at fine time steps, independently of how it was planned.

The timeline is sampled every ``dt`` s through every moving segment (holds at their ends:
nothing moves there) and, per sample, the closest pair is found with
`skysim.telemetry.series.min_distance_series` (a KD-tree per sample above 200 drones;
pairs of two landed drones left out, as the flight metrics do), with the fastest speed and
the largest acceleration of any drone, both from the paths' exact derivatives. A show is
valid when its closest pair never comes below r_min and no drone exceeds v_max or a_max.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from skysim.show.segments import Timeline
from skysim.telemetry.series import landed_mask, min_distance_series

CHUNK_DRONE_SAMPLES = 2_000_000
"""Samples x drones evaluated at once (bounds the (T, N, 3) temporaries, ~50 MB each)."""
TOLERANCE = 1e-9
"""Relative slack on the limits (floating-point rounding of a path planned at a limit)."""


@dataclass(frozen=True)
class Limits:
    """What a show is judged against: r_min m, v_max m/s, a_max m/s^2."""

    r_min_m: float
    v_max_mps: float
    a_max_mps2: float


@dataclass(frozen=True)
class Series:
    """Per-sample series of a show: times (T,) s; min_distance (T,) m (inf: no pair);
    max_speed (T,) m/s; max_accel (T,) m/s^2."""

    times: np.ndarray
    min_distance: np.ndarray
    max_speed: np.ndarray
    max_accel: np.ndarray

    def span(self, start_s: float, end_s: float) -> Series:
        """The samples with start_s <= t <= end_s."""
        rows = (self.times >= start_s - 1e-9) & (self.times <= end_s + 1e-9)
        return Series(self.times[rows], self.min_distance[rows], self.max_speed[rows],
                      self.max_accel[rows])

    def summary(self, limits: Limits) -> dict[str, Any]:
        """min_distance_m (None without a pair), its time, max_speed_mps, max_accel_mps2,
        valid and, if not, problems (one phrase per broken limit)."""
        if not len(self.times):
            return {"min_distance_m": None, "max_speed_mps": 0.0, "max_accel_mps2": 0.0,
                    "valid": True, "problems": []}
        k = int(np.argmin(self.min_distance))
        d = float(self.min_distance[k])
        speed, accel = float(self.max_speed.max()), float(self.max_accel.max())
        problems = []
        if d < limits.r_min_m * (1 - TOLERANCE):
            problems.append(f"closest pair {d:.3f} m < r_min {limits.r_min_m:g} m "
                            f"at t = {self.times[k]:.2f} s")
        if speed > limits.v_max_mps * (1 + TOLERANCE):
            problems.append(f"speed {speed:.3f} m/s > v_max {limits.v_max_mps:g} m/s")
        if accel > limits.a_max_mps2 * (1 + TOLERANCE):
            problems.append(f"acceleration {accel:.3f} m/s² > a_max {limits.a_max_mps2:g} "
                            "m/s²")
        return {"min_distance_m": d if math.isfinite(d) else None,
                "min_distance_time_s": float(self.times[k]), "max_speed_mps": speed,
                "max_accel_mps2": accel, "valid": not problems, "problems": problems}


def show_series(timeline: Timeline, dt: float, dense: bool = False) -> Series:
    """Sample ``timeline`` every ``dt`` s (holds at their ends unless ``dense``)."""
    times = timeline.times(dt, dense)
    step = max(1, CHUNK_DRONE_SAMPLES // max(1, timeline.n))
    parts: list[tuple[np.ndarray, ...]] = []
    for first in range(0, len(times), step):
        t = times[first:first + step]
        pos, vel, acc = timeline.sample(t)
        parts.append((min_distance_series(pos, landed_mask(pos)), _row_max(vel),
                      _row_max(acc)))
    d, v, a = (np.concatenate(column) for column in zip(*parts, strict=True))
    return Series(times, d, v, a)


def _row_max(vectors: np.ndarray) -> np.ndarray:
    """(T, N, 3) -> (T,): the largest norm among the N vectors of each sample."""
    return np.sqrt(np.einsum("tnk,tnk->tn", vectors, vectors).max(axis=1))


def closest_pair(timeline: Timeline, t: float) -> tuple[int, int, float]:
    """The two drones closest at time t s (pairs of two landed ones left out) and their
    distance m; (-1, -1, inf) without a pair."""
    p = timeline.sample(np.array([t]))[0][0]
    down = p[:, 2] <= 0.02
    diff = p[:, None] - p[None]
    d = np.sqrt(np.einsum("ijk,ijk->ij", diff, diff)) if len(p) <= 500 else None
    if d is None:  # a KD-tree answer for very large swarms
        from scipy.spatial import cKDTree

        dist, idx = cKDTree(p).query(p, k=2)
        i = int(np.argmin(dist[:, 1]))
        return i, int(idx[i, 1]), float(dist[i, 1])
    d[np.diag_indices(len(p))] = np.inf
    d[down[:, None] & down[None]] = np.inf
    i, j = np.unravel_index(int(np.argmin(d)), d.shape)
    return (int(i), int(j), float(d[i, j])) if math.isfinite(d[i, j]) else (-1, -1, math.inf)
