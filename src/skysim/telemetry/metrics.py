"""Metrics of a run (the paper's Section 3.2): separation, speed, convergence, latency.

`compute_metrics` measures a `Recording`; `MetricsAccumulator` measures the same run fed
chunk by chunk (a long run's ticks as they are flown), with the same numbers, in memory
that grows by ~41 B per tick whatever N (the per-tick series are in
`skysim.telemetry.series`). Definitions (all SI, world frame):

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

from skysim.config import ApfParams, SimParams
from skysim.errors import InvalidInput
from skysim.telemetry.quantiles import Distribution
from skysim.telemetry.recorder import MemoryRecorder, Recording
from skysim.telemetry.series import (
    LANDED_HEIGHT_M,
    collision_pairs,
    convergence_time,
    intervention_series,
    landed_mask,
    min_distance_series,
    settle_time,
    speed_series,
    within_tolerance,
)
from skysim.telemetry.tracking import MOTION_EVENT, tracking_summary
from skysim.types import Event, SwarmState

__all__ = ["CHUNK_DRONE_TICKS", "LANDED_HEIGHT_M", "PLAN_EVENTS", "MetricsAccumulator",
           "collision_pairs", "compute_metrics", "convergence_time", "intervention_series",
           "landed_mask", "min_distance_series", "plan_events", "segment_metrics",
           "speed_series"]

PLAN_EVENTS = ("plan_applied", "plan_rejected", "plan_failed")
"""Event kinds that start a segment."""
CHUNK_DRONE_TICKS = 250_000
"""Drone-ticks measured at a time (a buffered chunk is ~25 MB at float64)."""
_LISTED_PAIRS = 50  # metrics.json lists at most this many colliding pairs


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
    goal_tolerance_m these were judged against); tracking_error_m {mean, p99, max, ...} of
    the moving formations flown (`skysim.telemetry.tracking`; None without any).
    """
    if recording.ticks == 0:
        raise InvalidInput("cannot compute metrics of an empty recording (no ticks)")
    accumulator = MetricsAccumulator(sim, apf)
    accumulator.add(recording)
    return accumulator.metrics()


class MetricsAccumulator:
    """`compute_metrics` of a run fed in order, tick by tick (``record``, a `Recorder`) or
    a `Recording` at a time (``add``, each continuing the ticks before), measured in
    chunks of `CHUNK_DRONE_TICKS`: ``metrics()`` gives the same numbers as
    `compute_metrics` of the whole run.

    Memory: six numbers per tick (41 B, any N: times, d_min, fastest and mean speed,
    settled, filter_ms; the segments need them), the plan events, the colliding pairs and
    the intervention values: all of them up to ``exact_values`` drone-ticks (None: no
    limit), then a ~1 MB histogram whose p50/p99 are within 0.01 % (`Distribution`).
    """

    def __init__(self, sim: SimParams | None = None, apf: ApfParams | None = None, *,
                 exact_values: int | None = None) -> None:
        self.sim, self.apf = sim or SimParams(), apf or ApfParams()
        self.ticks = 0
        self._n: int | None = None
        self._series: list[tuple[np.ndarray, ...]] = []
        self._events: list[Event] = []
        self._pairs: set[tuple[int, int]] = set()
        self._active = 0
        self._intervention = Distribution(exact_values)
        self._previous: np.ndarray | None = None  # positions (N, 3) m of the last tick
        self._final_error = np.zeros(0)
        self._chunk: MemoryRecorder | None = None  # ticks taken, not yet measured

    def record(self, t: float, state: SwarmState, goals: np.ndarray, cmds: np.ndarray,
               events: Sequence[Event] = (), active: np.ndarray | None = None,
               filter_ms: float = math.nan) -> None:
        """Take one tick (shapes as in `Recorder.record`); measured once a chunk is full."""
        chunk_ticks = max(1, CHUNK_DRONE_TICKS // max(1, state.n))
        if self._chunk is None:
            self._chunk = MemoryRecorder(capacity=chunk_ticks)
        self._chunk.record(t, state, goals, cmds, events, active, filter_ms)
        if self._chunk.ticks >= chunk_ticks:
            self._flush()

    def add(self, recording: Recording) -> None:
        """Measure the ticks of ``recording``, which follow those already taken."""
        self._flush()
        self._take(recording)

    def metrics(self) -> dict[str, Any]:
        """The metrics of every tick taken so far, as `compute_metrics` (keys there)."""
        self._flush()
        if self.ticks == 0:
            raise InvalidInput("cannot compute metrics of an empty recording (no ticks)")
        sim, apf = self.sim, self.apf
        times, d_min, v_max, v_mean, settled, filter_ms = (
            np.concatenate(series) for series in zip(*self._series, strict=True))
        events = plan_events(self._events)
        segments = _segments(times, settled, d_min, v_max, events)
        worst = int(np.argmin(d_min))
        latencies = [float(e.data["latency_s"]) for e in events
                     if _is_number(e.data.get("latency_s"))]
        final_error = self._final_error
        return {
            "drones": self._n,
            "ticks": self.ticks,
            "duration_s": float(times[-1] - times[0]),
            "rate_hz": _finite(1.0 / _median_dt(times)),
            "d_min_m": _finite(d_min[worst]),
            "d_min_time_s": _finite(times[worst]) if math.isfinite(d_min[worst]) else None,
            "v_peak_mps": _finite(v_max.max()),
            "v_mean_peak_mps": _finite(v_mean.max()),
            "collisions": len(self._pairs),
            "collision_pairs": [list(p) for p in sorted(self._pairs)[:_LISTED_PAIRS]],
            "below_r_min_s": float(_tick_periods(times)[d_min < apf.r_min].sum()),
            "active_fraction": self._active / (self.ticks * self._n),
            "intervention_mps": self._intervention.summary(),
            "final_error_m": {"max": _finite(final_error.max()),
                              "mean": _finite(final_error.mean())},
            "filter_ms": _percentiles(filter_ms),
            "planner_latency_s": latencies[-1] if latencies else None,
            "planner_latencies_s": latencies,
            "segments": segments,
            "tracking_error_m": tracking_summary(self._events),
            "limits": {"r_min_m": apf.r_min, "v_max_mps": apf.v_max,
                       "collision_distance_m": sim.collision_distance_m,
                       "goal_tolerance_m": sim.goal_tolerance_m},
            **_convergence(times, settled, segments),
        }

    def _flush(self) -> None:
        if self._chunk is not None:
            chunk, self._chunk = self._chunk, None
            self._take(chunk.recording())

    def _take(self, recording: Recording) -> None:
        self._events.extend(e for e in recording.events
                            if e.kind in PLAN_EVENTS or e.kind == MOTION_EVENT)
        if recording.ticks == 0:
            return
        if self._n is None:
            self._n = recording.n
        elif recording.n != self._n:
            raise InvalidInput(f"metrics got {recording.n} drones, but the run started "
                               f"with {self._n}")
        step = max(1, CHUNK_DRONE_TICKS // max(1, self._n))
        for start in range(0, recording.ticks, step):
            self._measure(_span(recording, slice(start, start + step)))

    def _measure(self, chunk: Recording) -> None:
        """Fold the ticks of ``chunk`` (a few, in order) into the running numbers."""
        positions = chunk.positions
        landed = landed_mask(positions)
        d_min = min_distance_series(positions, landed)
        speeds = speed_series(chunk.velocities)
        self._pairs |= collision_pairs(positions, self.sim.collision_distance_m, d_min,
                                       landed)
        settled = within_tolerance(positions, chunk.goals, self.sim.goal_tolerance_m)
        self._series.append((np.array(chunk.times, np.float64), d_min, speeds.max(axis=1),
                             speeds.mean(axis=1), settled,
                             np.array(chunk.filter_ms, np.float64)))
        self._active += int(np.count_nonzero(chunk.active))
        self._intervention.add(intervention_series(chunk, self.apf, self._previous))
        self._previous = np.array(positions[-1])
        self._final_error = np.linalg.norm(positions[-1] - chunk.goals[-1], axis=-1)
        self.ticks += chunk.ticks


def segment_metrics(recording: Recording, tolerance: float, d_min: np.ndarray,
                    speeds: np.ndarray) -> list[dict[str, Any]]:
    """One dict per plan event: command, outcome ("applied"/"rejected"/"failed"), planner,
    latency_s, reason, start_s, end_s, converged, convergence_time_s (from start_s),
    d_min_m, v_peak_mps. d_min: (T,) m; speeds: (T, N) m/s. Separation and speed are over
    the segment's own span; convergence is judged until the next "plan_applied" (a rejected
    or failed plan does not change the goals, so the flight it interrupts goes on)."""
    settled = within_tolerance(recording.positions, recording.goals, tolerance)
    return _segments(recording.times, settled, d_min, np.asarray(speeds).max(axis=1),
                     plan_events(recording.events))


def _segments(times: np.ndarray, settled: np.ndarray, d_min: np.ndarray,
              v_max: np.ndarray, events: Sequence[Event]) -> list[dict[str, Any]]:
    """`segment_metrics` from the per-tick series: times (T,) s, settled (T,) bool, d_min
    (T,) m, v_max (T,) m/s (the fastest drone), and the plan events in time order."""
    out = []
    for k, event in enumerate(events):
        end = events[k + 1].time_s if k + 1 < len(events) else math.inf
        goals_end = next((e.time_s for e in events[k + 1:] if e.kind == "plan_applied"),
                         math.inf)
        span = (times >= event.time_s) & (times < end)
        settle = settle_time(times, settled, event.time_s, goals_end)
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
            "v_peak_mps": _finite(v_max[span].max()) if span.any() else None,
        })
    return out


def _convergence(times: np.ndarray, settled: np.ndarray,
                 segments: list[dict[str, Any]]) -> dict[str, Any]:
    applied = [s for s in segments if s["outcome"] == "applied"] or segments
    if applied:
        settle = applied[-1]["convergence_time_s"]
    else:
        settle = settle_time(times, settled, float(times[0]))
    converged = all(s["converged"] for s in segments) if segments else settle is not None
    return {"converged": bool(converged and settle is not None),
            "convergence_time_s": settle}


def _span(recording: Recording, rows: slice) -> Recording:
    """The ticks ``rows`` of ``recording`` (views), with no events."""
    return Recording(recording.times[rows], recording.positions[rows],
                     recording.velocities[rows], recording.goals[rows],
                     recording.commands[rows], recording.active[rows],
                     recording.filter_ms[rows])


def _median_dt(times: np.ndarray) -> float:
    """Median control period, s (NaN with fewer than two ticks), as `Recording.dt`."""
    return float(np.median(np.diff(times))) if times.size > 1 else math.nan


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


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _finite(value: Any) -> float | None:
    """A float, or None for NaN/inf/missing (JSON has no inf)."""
    if not _is_number(value) and not isinstance(value, np.number):
        return None
    value = float(value)
    return value if math.isfinite(value) else None
