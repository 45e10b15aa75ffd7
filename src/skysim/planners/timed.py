"""Moving-formation requests -> a flyable `skysim.formations.motion.Motion`, or a refusal.

A `MotionRequest` is what a command said (the offline parser's reading, or an LLM's
``{"kind": "motion", ...}`` program): the kind and any of rate, duration, period, turns,
angle, amplitude, pivot and sense. `resolve_motion` fills what was not said with the
defaults below, then checks the motion along its whole path:

- speed: the fastest drone (a spin's rim: omega r) must stay within
  `SPEED_FRACTION` x v_max, leaving the rest to the feedback. A motion the command *said*
  exactly (a rate, a period, an angle in a time) that needs more is **refused** with the
  fastest rate that fits; one whose speed SkySim chose is **slowed** to fit; the notes say
  which;
- geofence: every drone at every instant (checked every 50 ms) inside the fence;
- spacing: a motion that changes the spacing (breathe, wave) must keep neighbours r_min
  apart if they were.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from skysim.errors import CommandNotUnderstood, PlanRejected
from skysim.formations import min_spacing
from skysim.formations.layout import SPACING_TOLERANCE_M
from skysim.formations.motion import (
    Motion,
    check_times,
    end_positions,
    peak_speed,
    pivot_of,
    radius_of,
    sample,
    with_ramp,
)
from skysim.planners.base import PlanContext
from skysim.types import SwarmState

SPEED_FRACTION = 0.9
"""A motion's feed-forward may use this share of v_max (the rest is for feedback)."""
DEFAULT_RATE_DEG_S = 10.0
DEFAULT_PERIOD_S = {"breathe": 8.0, "wave": 4.0}
DEFAULT_AMPLITUDE_M = {"breathe": 0.5, "wave": 0.3}
DEFAULT_CYCLES = {"breathe": 1, "wave": 2}
MAX_DURATION_S = 600.0
SPACING_SAMPLES = 24
"""Instants at which a breathing or waving formation's spacing is checked."""


@dataclass(frozen=True)
class MotionRequest:
    """What a command asked for; None = not said. Rates deg/s (sense from ``clockwise``),
    times s, lengths m, pivot (x, y) m world."""

    kind: str
    rate_deg_s: float | None = None
    duration_s: float | None = None
    period_s: float | None = None
    turns: float | None = None
    angle_deg: float | None = None
    amplitude_m: float | None = None
    pivot: tuple[float, float] | None = None
    clockwise: bool = False
    """A spin or orbit turns clockwise (seen from above); a breath shrinks first."""
    continuous: bool = False

    def to_dict(self) -> dict[str, object]:
        """JSON-able: {"kind": "motion", "motion": kind, ...what was said}."""
        out: dict[str, object] = {"kind": "motion", "motion": self.kind}
        for key in ("rate_deg_s", "duration_s", "period_s", "turns", "angle_deg",
                    "amplitude_m", "pivot"):
            value = getattr(self, key)
            if value is not None:
                out[key] = list(value) if isinstance(value, tuple) else value
        if self.clockwise:
            out["clockwise"] = True
        return out


def resolve_motion(request: MotionRequest, positions: np.ndarray, ctx: PlanContext
                   ) -> tuple[Motion, list[str], list[str]]:
    """The checked motion of ``positions`` (N, 3) m and its notes and warnings.

    Raises `CommandNotUnderstood` (a missing or contradictory number) or `PlanRejected`
    (too fast as said, out of the fence, too tight)."""
    base = np.asarray(positions, dtype=np.float64)
    notes: list[str] = []
    if request.kind == "hold":
        if request.duration_s is None:
            raise CommandNotUnderstood("a timed hold needs a time, e.g. 'hold for 5 s'")
        motion = Motion("hold", _duration(request.duration_s))
    elif request.kind in ("spin", "orbit"):
        motion = _turning(request, base, notes)
    else:
        motion = _periodic(request, notes)
    motion = _fit_speed(base, motion, _said_speed(request), ctx, notes)
    check_path(base, motion, ctx)
    return motion, notes, []


def _duration(value: float) -> float:
    if not 0 < value <= MAX_DURATION_S:
        raise PlanRejected(f"a motion must last between 0 and {MAX_DURATION_S:g} s, got "
                           f"{value:g} s")
    return float(value)


def _turning(request: MotionRequest, base: np.ndarray, notes: list[str]) -> Motion:
    """A spin or orbit: rate from the rate, the period, or an angle or turns in a time."""
    if request.kind == "orbit" and request.pivot is None:
        raise CommandNotUnderstood("an orbit needs the point to circle, e.g. 'orbit the "
                                   "point (2, 0) once every 30 s'")
    rate, duration = request.rate_deg_s, request.duration_s
    sweep = request.angle_deg if request.angle_deg is not None else (
        None if request.turns is None else 360.0 * request.turns)
    if request.period_s is not None:
        if rate is not None:
            raise CommandNotUnderstood("both a rate and a period: give one")
        rate = 360.0 / request.period_s
    if rate is None and sweep is not None and duration is not None:
        rate = sweep / duration
    elif sweep is not None and duration is None and rate is not None:
        duration = sweep / rate
    elif sweep is not None and duration is not None:
        raise CommandNotUnderstood("a rate, an angle and a time all at once: give two")
    if rate is None:
        rate = DEFAULT_RATE_DEG_S
        notes.append(f"no rate given: turning at {rate:g} deg/s")
    if not 0 < abs(rate) <= 360:
        raise PlanRejected(f"a turning rate must be above 0 and at most 360 deg/s, got "
                           f"{rate:g}")
    if duration is None:
        duration = 360.0 / abs(rate)
        notes.append(f"{'continuously: ' if request.continuous else ''}for one full turn "
                     f"({duration:.3g} s); say 'for N s' for another length")
    pivot = request.pivot if request.kind == "orbit" else request.pivot
    motion = Motion(request.kind, _duration(duration),
                    -abs(rate) if request.clockwise else abs(rate), pivot)
    if pivot is None:
        x, y = pivot_of(base, motion)
        notes.append(f"about the formation's centre ({x:.2f}, {y:.2f})")
    return motion


def _periodic(request: MotionRequest, notes: list[str]) -> Motion:
    """A breath or a wave: amplitude, period and duration, defaults where not said."""
    kind = request.kind
    amplitude = request.amplitude_m
    if amplitude is None:
        amplitude = DEFAULT_AMPLITUDE_M[kind]
        notes.append(f"no size given: {'radius changes by' if kind == 'breathe' else 'height'}"
                     f" {amplitude:g} m")
    period = request.period_s or DEFAULT_PERIOD_S[kind]
    if request.period_s is None:
        notes.append(f"one cycle every {period:g} s")
    duration = request.duration_s
    if duration is None:
        cycles = request.turns or DEFAULT_CYCLES[kind]
        duration = cycles * period
        notes.append(f"for {cycles:g} cycle{'s' if cycles != 1 else ''} ({duration:g} s)")
    if not 0 < period <= MAX_DURATION_S:
        raise PlanRejected(f"a period must be above 0 s, got {period:g} s")
    sign = -1.0 if request.clockwise else 1.0  # "shrink and grow": smaller first
    return Motion(kind, _duration(duration), amplitude_m=sign * abs(amplitude),
                  period_s=period)


def _said_speed(request: MotionRequest) -> bool:
    """True when the command fixed the motion's speed (it is then refused, not slowed)."""
    if request.kind in ("spin", "orbit"):
        return request.rate_deg_s is not None or request.period_s is not None or (
            request.duration_s is not None and (request.angle_deg is not None
                                                or request.turns is not None))
    return request.amplitude_m is not None and request.period_s is not None


def _fit_speed(base: np.ndarray, motion: Motion, said: bool, ctx: PlanContext,
               notes: list[str]) -> Motion:
    """``motion`` with its ramp, slowed (if SkySim chose the speed) or refused when its
    fastest drone would exceed SPEED_FRACTION x ctx.v_max."""
    limit = SPEED_FRACTION * ctx.v_max
    needed = peak_speed(base, replace(motion, ramp_s=0.0))
    if needed > limit + 1e-9:
        slower = limit / needed
        if said:
            raise PlanRejected(f"{_speed_words(motion, slower)}: the fastest drone would "
                               f"need {needed:.2f} m/s, above {limit:.2f} m/s "
                               f"({SPEED_FRACTION:.0%} of v_max {ctx.v_max:g} m/s); nothing "
                               "is flown")
        motion = _slowed(motion, slower)
        notes.append(f"slowed to fit the speed limit: {_speed_words(motion, 1.0)} "
                     f"({needed:.2f} m/s was needed, above {limit:.2f} m/s)")
    return with_ramp(base, motion)


def _slowed(motion: Motion, factor: float) -> Motion:
    """The same motion, its speed times ``factor`` < 1 (longer periods, lower rates)."""
    if motion.kind in ("spin", "orbit"):
        return replace(motion, rate_deg_s=motion.rate_deg_s * factor)
    return replace(motion, period_s=motion.period_s / factor,
                   duration_s=min(MAX_DURATION_S, motion.duration_s / factor))


def _speed_words(motion: Motion, factor: float) -> str:
    """The rate (rounded down to 0.1 deg/s) or period (up to 0.1 s) that fits."""
    if motion.kind in ("spin", "orbit"):
        return f"at most {math.floor(abs(motion.rate_deg_s) * factor * 10) / 10:g} deg/s fits"
    return f"at least {math.ceil(motion.period_s / factor * 10) / 10:g} s per cycle fits"


def check_path(base: np.ndarray, motion: Motion, ctx: PlanContext) -> None:
    """Refuse a motion that leaves the fence or brings neighbours closer than r_min."""
    if motion.kind == "hold":
        return
    times = check_times(motion.duration_s)
    positions = sample(base, motion, times)[0]
    fence = ctx.geofence
    low = np.array([fence.x_min, fence.y_min, fence.z_min])
    high = np.array([fence.x_max, fence.y_max, fence.z_max])
    outside = ((positions < low) | (positions > high)).any(axis=-1)
    if outside.any():
        k, drone = np.argwhere(outside)[0]
        x, y, z = positions[k, drone]
        raise PlanRejected(f"the motion takes drone {drone} out of the geofence at "
                           f"t = {times[k]:.1f} s (to ({x:.2f}, {y:.2f}, {z:.2f}) m); "
                           "nothing is flown")
    if motion.kind in ("breathe", "wave") and len(base) > 1:
        _check_spacing(base, positions, times, ctx)
    if motion.kind == "breathe" and radius_of(base) + motion.amplitude_m <= 0:
        raise PlanRejected("shrinking by that much would close the formation to a point")


def _check_spacing(base: np.ndarray, positions: np.ndarray, times: np.ndarray,
                   ctx: PlanContext) -> None:
    before = min_spacing(base)
    if before < ctx.r_min - SPACING_TOLERANCE_M:
        return  # already tighter than r_min: the static warning said so
    rows = np.unique(np.linspace(0, len(times) - 1, SPACING_SAMPLES).astype(int))
    for k in rows:
        spacing = min_spacing(positions[k])
        if spacing < ctx.r_min - SPACING_TOLERANCE_M:
            raise PlanRejected(f"the motion brings neighbours {spacing:.2f} m apart at "
                               f"t = {times[k]:.1f} s, below the safety radius "
                               f"{ctx.r_min:g} m; nothing is flown")


def motion_spec(base: np.ndarray, motion: Motion) -> dict[str, object]:
    """A plan's JSON spec for ``motion`` of ``base`` (N, 3) m: {"kind": "motion", ...}
    with ``about_m`` (x, y) the pivot a spin or orbit turns about (read back)."""
    spec: dict[str, object] = {"kind": "motion", **motion.to_dict()}
    if motion.kind in ("spin", "orbit"):
        spec["about_m"] = [round(float(c), 3) + 0.0 for c in pivot_of(base, motion)]
    return spec


def seconds_words(seconds: float) -> str:
    """"15 s", "1.5 min" style duration text."""
    return f"{seconds:.3g} s" if seconds < 120 or not math.isfinite(seconds) else \
        f"{seconds / 60:.3g} min"


def motion_goals(request: MotionRequest, state: SwarmState, ctx: PlanContext
                 ) -> tuple[np.ndarray, list[str], list[str], dict[str, object]]:
    """(goals (N, 3) m in drone order: where the motion ends, notes, warnings, spec) for
    ``request`` applied to the formation at ``state.positions``."""
    if state.n == 0:
        raise PlanRejected("the swarm has no drones to move")
    motion, notes, warnings = resolve_motion(request, state.positions, ctx)
    return (end_positions(state.positions, motion), notes, warnings,
            motion_spec(state.positions, motion))


def motion_of(spec: dict[str, object]) -> Motion | None:
    """The `Motion` of a plan's spec ({"kind": "motion", ...}), None for a static plan."""
    return Motion.from_dict(spec) if spec.get("kind") == "motion" else None
