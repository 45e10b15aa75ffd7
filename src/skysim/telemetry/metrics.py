"""Metrics of a run (the paper's Section 3.2): separation, speed, convergence, latency.

Pure functions over a `Recording`'s arrays. Definitions (all SI, world frame):

- landed: a drone at z <= LANDED_HEIGHT_M is on the ground (started there, or landed).
  The ground is no fence violation (no metric judges the fence: the guard and the filters
  keep it), and a pair of two landed drones is parked, not flying: it enters neither
  d_min, nor collisions, nor below_r_min_s.
- d_min(t): the smallest centre-to-centre distance at tick t between two drones of which
  at least one is airborne, m.
- speed: |v| of each drone at each tick, m/s (from the recorded state velocities).
- collision: a pair (not both landed) whose centre distance ever fell strictly below
  ``distance`` (2 x drone radius = 0.11 m by default); each pair counts once per run.
- segment: the span from one plan event ("plan_applied", "plan_rejected", "plan_failed")
  to the next plan event (or the end of the recording).
- convergence: every drone is within ``tolerance`` (<=) of the goal in force at that tick
  and stays so until the window ends; the time is measured from the window start.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from scipy.spatial import cKDTree

from skysim.config import ApfParams, SimParams
from skysim.errors import InvalidInput
from skysim.telemetry.recorder import Recording
from skysim.types import Event

PLAN_EVENTS = ("plan_applied", "plan_rejected", "plan_failed")
"""Event kinds that start a segment."""
LANDED_HEIGHT_M = 0.02
"""A drone whose centre is at or below this height is on the ground, m."""

_PAIRWISE_MAX_N = 200  # above this a KD-tree per tick beats all-pairs differences
_CHUNK_ELEMENTS = 4_000_000  # bound on the (ticks, pairs, 3) temporary
_LISTED_PAIRS = 50  # metrics.json lists at most this many colliding pairs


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


def intervention_series(recording: Recording, apf: ApfParams | None = None) -> np.ndarray:
    """(T, N) m/s: how much the filter changed each drone's command each tick,
    |u_sent - u_nominal|, with u_nominal = sat(Kp (goal - p), v_max) the APF attraction
    (every filter's nominal) at the state the filter saw: the previous tick's positions
    (tick 0 uses its own, the start not being recorded). Includes any deadlock bias."""
    apf = apf or ApfParams()
    if recording.ticks == 0:
        return np.zeros((0, recording.n))
    seen = np.concatenate([recording.positions[:1], recording.positions[:-1]])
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
    window = np.flatnonzero((times >= start_time) & (times < end_time))
    if window.size == 0:
        return None
    goals = np.asarray(goals, dtype=np.float64)
    goals = goals[window] if goals.ndim == 3 else goals
    error = np.linalg.norm(np.asarray(positions)[window] - goals, axis=-1)
    inside = (error <= tolerance).all(axis=1)
    if not inside[-1]:
        return None
    outside = np.flatnonzero(~inside)
    first = 0 if outside.size == 0 else int(outside[-1]) + 1
    return float(times[window[first]] - start_time)


def plan_events(events: Sequence[Event]) -> list[Event]:
    """The events that start segments, in time order."""
    return sorted((e for e in events if e.kind in PLAN_EVENTS), key=lambda e: e.time_s)


def compute_metrics(recording: Recording, sim: SimParams | None = None,
                    apf: ApfParams | None = None) -> dict[str, Any]:
    """JSON-able metrics of a run (NaN/inf become None); sim/apf default to the paper's.

    Keys: drones, ticks, duration_s, rate_hz; d_min_m, d_min_time_s (whole run, pairs of
    two landed drones left out; None for N=1 or no such pair); v_peak_mps (max speed of
    any drone), v_mean_peak_mps (max over time of the swarm's mean speed); collisions
    (count of distinct pairs below sim.collision_distance_m, not both landed) and
    collision_pairs (the first 50, as [i, j]); below_r_min_s (time some pair, not both
    landed, was below apf.r_min: those ticks times their period); active_fraction
    (share of drone-ticks the filter changed); intervention_mps {mean, p50, p99, max} of
    `intervention_series` over drone-ticks; final_error_m {max, mean} distance to goals
    at the last tick, m; filter_ms {p50, p99, max}; planner_latency_s (the last plan event
    carrying data["latency_s"]) and planner_latencies_s (all, in time order); segments
    (see `segment_metrics`); converged (every segment converged; with no plan events, the
    whole run); convergence_time_s (of the last "plan_applied" segment, from its event;
    else of the last segment; with no plan events, of the whole run from its first tick;
    None if not converged); limits (the r_min_m, v_max_mps, collision_distance_m and
    goal_tolerance_m these were judged against).
    """
    sim, apf = sim or SimParams(), apf or ApfParams()
    if recording.ticks == 0:
        raise InvalidInput("cannot compute metrics of an empty recording (no ticks)")
    times = recording.times
    landed = landed_mask(recording.positions)
    d_min = min_distance_series(recording.positions, landed)
    speeds = speed_series(recording.velocities)
    pairs = collision_pairs(recording.positions, sim.collision_distance_m, d_min, landed)
    segments = segment_metrics(recording, sim.goal_tolerance_m, d_min, speeds)
    worst = int(np.argmin(d_min))
    latencies = [float(e.data["latency_s"]) for e in plan_events(recording.events)
                 if _is_number(e.data.get("latency_s"))]
    final_error = np.linalg.norm(recording.positions[-1] - recording.goals[-1], axis=-1)
    return {
        "drones": recording.n,
        "ticks": recording.ticks,
        "duration_s": float(times[-1] - times[0]),
        "rate_hz": _finite(1.0 / recording.dt),
        "d_min_m": _finite(d_min[worst]),
        "d_min_time_s": _finite(times[worst]) if math.isfinite(d_min[worst]) else None,
        "v_peak_mps": _finite(speeds.max()),
        "v_mean_peak_mps": _finite(speeds.mean(axis=1).max()),
        "collisions": len(pairs),
        "collision_pairs": [list(p) for p in sorted(pairs)[:_LISTED_PAIRS]],
        "below_r_min_s": float(_tick_periods(times)[d_min < apf.r_min].sum()),
        "active_fraction": float(np.asarray(recording.active).mean()),
        "intervention_mps": _mean_percentiles(intervention_series(recording, apf)),
        "final_error_m": {"max": _finite(final_error.max()),
                          "mean": _finite(final_error.mean())},
        "filter_ms": _percentiles(recording.filter_ms),
        "planner_latency_s": latencies[-1] if latencies else None,
        "planner_latencies_s": latencies,
        "segments": segments,
        "limits": {"r_min_m": apf.r_min, "v_max_mps": apf.v_max,
                   "collision_distance_m": sim.collision_distance_m,
                   "goal_tolerance_m": sim.goal_tolerance_m},
        **_convergence(recording, sim.goal_tolerance_m, segments),
    }


def segment_metrics(recording: Recording, tolerance: float, d_min: np.ndarray,
                    speeds: np.ndarray) -> list[dict[str, Any]]:
    """One dict per plan event: command, outcome ("applied"/"rejected"/"failed"), planner,
    latency_s, reason, start_s, end_s, converged, convergence_time_s (from start_s),
    d_min_m, v_peak_mps. d_min: (T,) m; speeds: (T, N) m/s. Separation and speed are over
    the segment's own span; convergence is judged until the next "plan_applied" (a rejected
    or failed plan does not change the goals, so the flight it interrupts goes on)."""
    times = recording.times
    events = plan_events(recording.events)
    out = []
    for k, event in enumerate(events):
        end = events[k + 1].time_s if k + 1 < len(events) else math.inf
        goals_end = next((e.time_s for e in events[k + 1:] if e.kind == "plan_applied"),
                         math.inf)
        span = (times >= event.time_s) & (times < end)
        settle = convergence_time(times, recording.positions, recording.goals, tolerance,
                                  event.time_s, goals_end)
        out.append({
            "command": str(event.data.get("command", event.message)),
            "outcome": event.kind.removeprefix("plan_"),
            "planner": event.data.get("planner"),
            "latency_s": _finite(event.data.get("latency_s")),
            "reason": event.data.get("reason"),
            "start_s": float(event.time_s),
            "end_s": _finite(min(end, float(times[-1]))),
            "converged": settle is not None,
            "convergence_time_s": settle,
            "d_min_m": _finite(d_min[span].min()) if span.any() else None,
            "v_peak_mps": _finite(speeds[span].max()) if span.any() else None,
        })
    return out


def _convergence(recording: Recording, tolerance: float,
                 segments: list[dict[str, Any]]) -> dict[str, Any]:
    applied = [s for s in segments if s["outcome"] == "applied"] or segments
    if applied:
        settle = applied[-1]["convergence_time_s"]
    else:
        settle = convergence_time(recording.times, recording.positions, recording.goals,
                                  tolerance, float(recording.times[0]))
    converged = all(s["converged"] for s in segments) if segments else settle is not None
    return {"converged": bool(converged and settle is not None),
            "convergence_time_s": settle}


def _tick_periods(times: np.ndarray) -> np.ndarray:
    """(T,) s: how long each tick's sample stands for (the last one gets the median dt)."""
    if times.size < 2:
        return np.zeros(times.size)
    diffs = np.diff(times)
    return np.append(diffs, np.median(diffs))


def _percentiles(values: np.ndarray) -> dict[str, float | None]:
    values = np.asarray(values, dtype=np.float64)
    values = values[np.isfinite(values)]
    if values.size == 0:
        return {"p50": None, "p99": None, "max": None}
    p50, p99 = np.percentile(values, [50, 99])
    return {"p50": float(p50), "p99": float(p99), "max": float(values.max())}


def _mean_percentiles(values: np.ndarray) -> dict[str, float | None]:
    return {"mean": _finite(values.mean()) if values.size else None, **_percentiles(values)}


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _finite(value: Any) -> float | None:
    """A float, or None for NaN/inf/missing (JSON has no inf)."""
    if not _is_number(value) and not isinstance(value, np.number):
        return None
    value = float(value)
    return value if math.isfinite(value) else None
