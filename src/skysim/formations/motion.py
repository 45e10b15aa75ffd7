"""Moving formations: a formation as a function of time, goals(t) with its velocity.

A `Motion` moves a base formation ``base`` (N, 3) m, world, for ``duration_s`` s:

- ``spin``: rigid rotation about the vertical through ``pivot`` (x, y) m (None: the
  base's centroid) at ``rate_deg_s`` (counter-clockwise seen from above is positive);
- ``orbit``: the same about a given pivot (the whole formation circles the point);
- ``breathe``: scaled about its centroid so its radius goes r0 -> r0 + amplitude -> r0
  every ``period_s`` (a negative amplitude shrinks first);
- ``wave``: a vertical travelling wave along the formation's long horizontal axis,
  ``amplitude_m`` high, one cycle every ``period_s``, ``wavelength_m`` long (None: the
  formation's length), faded in over the first period and out over the last;
- ``hold``: nothing moves.

Every motion starts and ends at rest: it runs on a warped clock s(t) whose rate rises
smoothly (smoothstep) from 0 to 1 over ``ramp_s`` and falls back over the last ``ramp_s``,
so a spin covers ``rate * (duration - ramp)`` degrees (`with_ramp` adds the ramp to the
duration a command said, so the sweep is the one it said). Pure functions, vectorised over
time and drones.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, replace
from typing import Any

import numpy as np

MOTIONS = ("spin", "orbit", "breathe", "wave", "hold")
RAMP_MIN_S = 1.0
"""Shortest speed-up (and slow-down) of a motion, s."""
A_MAX_MPS2 = 1.0
"""Acceleration the speed-up is sized for, m/s^2 (a show's default limit)."""
SAMPLE_DT_S = 0.05
"""Time step of the checks along a motion (the 20 Hz control period), s."""
MAX_SAMPLES = 4000
"""A longer motion is checked at this many evenly spaced times."""

Trajectory = tuple[np.ndarray, np.ndarray]
"""(positions m, velocities m/s), each (T, N, 3), world."""


@dataclass(frozen=True)
class Motion:
    """One moving formation (see the module docstring; SI units, degrees for rates)."""

    kind: str
    duration_s: float
    rate_deg_s: float = 0.0
    pivot: tuple[float, float] | None = None
    amplitude_m: float = 0.0
    period_s: float = 0.0
    wavelength_m: float | None = None
    ramp_s: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        """JSON-able: {"motion": kind, "duration_s", ...} (zero and None fields left out)."""
        out: dict[str, Any] = {"motion": self.kind}
        for key, value in asdict(self).items():
            if key != "kind" and value not in (None, 0.0):
                out[key] = list(value) if isinstance(value, tuple) else value
        return out

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Motion:
        """The inverse of `to_dict` (extra keys, e.g. a plan spec's "kind", ignored)."""
        pivot = data.get("pivot")
        return cls(str(data["motion"]), float(data["duration_s"]),
                   float(data.get("rate_deg_s", 0.0)),
                   None if pivot is None else (float(pivot[0]), float(pivot[1])),
                   float(data.get("amplitude_m", 0.0)), float(data.get("period_s", 0.0)),
                   None if data.get("wavelength_m") is None else float(data["wavelength_m"]),
                   float(data.get("ramp_s", 0.0)))


def clock(t: np.ndarray, duration: float, ramp: float) -> tuple[np.ndarray, np.ndarray]:
    """The warped clock: (s (T,) s, ds/dt (T,)) at times t (T,) s, clipped to [0, duration]."""
    t = np.clip(np.asarray(t, dtype=np.float64), 0.0, duration)
    if ramp <= 0:
        return t, np.ones_like(t)
    up = np.clip(t / ramp, 0.0, 1.0)
    down = np.clip((duration - t) / ramp, 0.0, 1.0)
    rate = np.minimum(_smooth(up), _smooth(down))
    total = duration - ramp
    s = np.where(t < ramp, ramp * _smooth_integral(up),
                 np.where(t > duration - ramp, total - ramp * _smooth_integral(down),
                          ramp / 2 + t - ramp))
    return s, rate


def _smooth(u: np.ndarray) -> np.ndarray:
    return u * u * (3.0 - 2.0 * u)


def _smooth_integral(u: np.ndarray) -> np.ndarray:
    return u**3 - u**4 / 2.0


def sample(base: np.ndarray, motion: Motion, t: np.ndarray) -> Trajectory:
    """Positions and velocities (T, N, 3) of ``motion`` applied to ``base`` (N, 3) m at
    local times t (T,) s in [0, duration_s] (clipped)."""
    base = np.asarray(base, dtype=np.float64)
    s, rate = clock(t, motion.duration_s, motion.ramp_s)
    if motion.kind in ("spin", "orbit"):
        pos, dpos = _rotation(base, motion, s)
    elif motion.kind == "breathe":
        pos, dpos = _breath(base, motion, s)
    elif motion.kind == "wave":
        pos, dpos = _wave(base, motion, s, motion.duration_s - motion.ramp_s)
    elif motion.kind == "hold":
        pos = np.broadcast_to(base, (len(s), *base.shape)).copy()
        dpos = np.zeros_like(pos)
    else:
        raise ValueError(f"unknown motion {motion.kind!r}; valid: {', '.join(MOTIONS)}")
    return pos, dpos * rate[:, None, None]


def pivot_of(base: np.ndarray, motion: Motion) -> np.ndarray:
    """The (x, y) m a spin or orbit turns about: ``motion.pivot`` or the base's centroid."""
    if motion.pivot is not None:
        return np.array(motion.pivot, dtype=np.float64)
    return np.asarray(base, dtype=np.float64)[:, :2].mean(axis=0)


def _rotation(base: np.ndarray, motion: Motion, s: np.ndarray) -> Trajectory:
    omega = math.radians(motion.rate_deg_s)
    arm = base[:, :2] - pivot_of(base, motion)
    angle = omega * s
    cos, sin = np.cos(angle)[:, None], np.sin(angle)[:, None]
    pos = np.broadcast_to(base, (len(s), *base.shape)).copy()
    pos[..., 0] = pivot_of(base, motion)[0] + cos * arm[:, 0] - sin * arm[:, 1]
    pos[..., 1] = pivot_of(base, motion)[1] + sin * arm[:, 0] + cos * arm[:, 1]
    dpos = np.zeros_like(pos)
    dpos[..., 0] = -omega * (pos[..., 1] - pivot_of(base, motion)[1])
    dpos[..., 1] = omega * (pos[..., 0] - pivot_of(base, motion)[0])
    return pos, dpos


def radius_of(base: np.ndarray) -> float:
    """The formation's radius: the largest distance of a drone from the centroid, m."""
    base = np.asarray(base, dtype=np.float64)
    return float(np.linalg.norm(base - base.mean(axis=0), axis=1).max(initial=0.0))


def _breath(base: np.ndarray, motion: Motion, s: np.ndarray) -> Trajectory:
    centre = base.mean(axis=0)
    radius = max(radius_of(base), 1e-9)
    phase = 2 * math.pi * s / motion.period_s
    factor = 1 + motion.amplitude_m / radius * (1 - np.cos(phase)) / 2
    dfactor = motion.amplitude_m / radius * math.pi / motion.period_s * np.sin(phase)
    arm = base - centre
    return centre + factor[:, None, None] * arm, dfactor[:, None, None] * arm


def long_axis(base: np.ndarray) -> tuple[np.ndarray, float]:
    """((N,) m each drone's place along the formation's long horizontal axis from its
    centroid, the formation's length along it m)."""
    xy = np.asarray(base, dtype=np.float64)[:, :2]
    arm = xy - xy.mean(axis=0)
    if len(xy) < 2 or not np.any(arm):
        return np.zeros(len(xy)), 0.0
    axis = np.linalg.svd(arm, full_matrices=False)[2][0]
    along = arm @ axis
    return along, float(np.ptp(along))


def _wave(base: np.ndarray, motion: Motion, s: np.ndarray, total: float) -> Trajectory:
    along, length = long_axis(base)
    wavelength = motion.wavelength_m or max(length, 1.0)
    period = motion.period_s
    phase = 2 * math.pi * (s[:, None] / period - along[None, :] / wavelength)
    fade_in = np.clip(s / period, 0.0, 1.0)
    fade_out = np.clip((total - s) / period, 0.0, 1.0)
    envelope = _smooth(fade_in) * _smooth(fade_out)
    denvelope = (6 * fade_in * (1 - fade_in) / period * _smooth(fade_out)
                 - _smooth(fade_in) * 6 * fade_out * (1 - fade_out) / period)
    pos = np.broadcast_to(base, (len(s), *base.shape)).copy()
    dpos = np.zeros_like(pos)
    pos[..., 2] += motion.amplitude_m * envelope[:, None] * np.sin(phase)
    dpos[..., 2] = motion.amplitude_m * (denvelope[:, None] * np.sin(phase) + envelope[:, None]
                                         * np.cos(phase) * 2 * math.pi / period)
    return pos, dpos


def check_times(duration: float) -> np.ndarray:
    """(T,) s: the times a motion of ``duration`` s is checked at (both ends included)."""
    count = min(MAX_SAMPLES, max(2, int(math.ceil(duration / SAMPLE_DT_S)) + 1))
    return np.linspace(0.0, duration, count)


def peak_speed(base: np.ndarray, motion: Motion) -> float:
    """The fastest any drone moves during ``motion`` from ``base`` (N, 3) m, m/s."""
    if motion.kind == "hold" or len(base) == 0:
        return 0.0
    velocities = sample(base, motion, check_times(motion.duration_s))[1]
    return float(np.linalg.norm(velocities, axis=-1).max())


def with_ramp(base: np.ndarray, motion: Motion) -> Motion:
    """``motion`` (no ramp yet, ``duration_s`` its nominal length) with a speed-up and a
    slow-down of ramp = max(RAMP_MIN_S, 1.5 v / a) s each, reaching its peak speed v at about
    `A_MAX_MPS2` (smoothstep's steepest slope is 1.5), at most the nominal length. The
    duration grows by ramp (half of each ramp is lost to the warped clock), so the motion
    still covers its nominal sweep: a spin at w for T turns w T."""
    steady = peak_speed(base, replace(motion, ramp_s=0.0))
    ramp = min(max(RAMP_MIN_S, 1.5 * steady / A_MAX_MPS2), motion.duration_s)
    if motion.kind == "hold":
        ramp = 0.0
    return replace(motion, ramp_s=ramp, duration_s=motion.duration_s + ramp)


def nominal_s(motion: Motion) -> float:
    """The motion's length on its own clock (its duration less the speed-up), s."""
    return motion.duration_s - motion.ramp_s


def end_positions(base: np.ndarray, motion: Motion) -> np.ndarray:
    """Where ``motion`` leaves the drones, (N, 3) m."""
    return sample(base, motion, np.array([motion.duration_s]))[0][0]
