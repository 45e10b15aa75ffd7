"""A show's timeline: segments of time, each a pure function of time to the swarm's
reference positions, velocities and accelerations.

A segment is anything with ``n``, ``duration_s``, ``sample(t)`` and ``pieces(i)``
(`Segment`): a `Hold` (static formation), a `Transition` (staggered minimum-jerk paths with
optional vertical detours), and later a moving formation whose ``sample`` is goals(t) with
its feed-forward velocity. The `Timeline` concatenates them; validation, export and flight
only ever call ``sample`` and ``pieces``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from skysim.show import profile

Samples = tuple[np.ndarray, np.ndarray, np.ndarray]
"""(positions m, velocities m/s, accelerations m/s^2), each (T, N, 3), world."""
EPS_S = 1e-9
"""Pieces shorter than this are dropped from an export, s."""


@dataclass(frozen=True)
class Piece:
    """One polynomial piece of one drone: ``duration_s`` and ``coeffs`` (3, 8), x y z rows,
    coefficients of local time t' in s, lowest power first (positions m, world)."""

    duration_s: float
    coeffs: np.ndarray


class Segment(Protocol):
    """A span of the show: reference motion of all ``n`` drones for ``duration_s`` s."""

    n: int
    duration_s: float
    static: bool
    """True if nothing moves (one sample tells all: validation samples its ends only)."""

    def sample(self, t: np.ndarray) -> Samples:
        """t: (T,) s, local time in [0, duration_s]. Returns `Samples` (T, N, 3)."""
        ...

    def pieces(self, drone: int) -> list[Piece]:
        """Drone ``drone``'s motion in this segment as polynomial pieces (total duration_s)."""
        ...


def _constant(point: np.ndarray, duration: float) -> Piece:
    coeffs = np.zeros((3, profile.DEGREE + 1))
    coeffs[:, 0] = point
    return Piece(duration, coeffs)


@dataclass(frozen=True)
class Hold:
    """Every drone stays at ``positions`` (N, 3) m for ``duration_s`` s."""

    positions: np.ndarray
    duration_s: float
    static = True

    @property
    def n(self) -> int:
        """Number of drones."""
        return int(self.positions.shape[0])

    def sample(self, t: np.ndarray) -> Samples:
        """See `Segment.sample`: the positions repeated, zero velocity and acceleration."""
        pos = np.broadcast_to(self.positions, (len(t), *self.positions.shape)).copy()
        return pos, np.zeros_like(pos), np.zeros_like(pos)

    def pieces(self, drone: int) -> list[Piece]:
        """One constant piece."""
        return [_constant(self.positions[drone], self.duration_s)] if self.duration_s > EPS_S \
            else []


@dataclass(frozen=True)
class Transition:
    """Drone i waits ``delays[i]`` s at ``start[i]``, then flies to ``end[i]`` in ``tau`` s
    along p(u) = start + sigma(u) (end - start) + bumps[i] b(u) z (u = (t - delay) / tau;
    `skysim.show.profile`), then waits there until ``duration_s``.

    start, end: (N, 3) m, world. delays: (N,) s >= 0. bumps: (N,) m, vertical detour height
    at mid-path (0 = straight line). tau: s > 0. duration_s >= max(delays) + tau.
    """

    start: np.ndarray
    end: np.ndarray
    delays: np.ndarray
    bumps: np.ndarray
    tau: float
    duration_s: float
    static = False

    @property
    def n(self) -> int:
        """Number of drones."""
        return int(self.start.shape[0])

    def sample(self, t: np.ndarray) -> Samples:
        """See `Segment.sample`."""
        return sample_paths(self.start, self.end, self.delays, self.bumps, self.tau, t)

    def pieces(self, drone: int) -> list[Piece]:
        """Wait (delay), move (one degree-6 piece), wait (the rest); empty ones dropped."""
        delay = float(self.delays[drone])
        delta = self.end[drone] - self.start[drone]
        coeffs = np.outer(delta, profile.in_time(profile.MIN_JERK, self.tau))
        coeffs[:, 0] += self.start[drone]
        coeffs[2] += self.bumps[drone] * profile.in_time(profile.BUMP, self.tau)
        rest = self.duration_s - delay - self.tau
        pieces = [_constant(self.start[drone], delay), Piece(self.tau, coeffs),
                  _constant(self.end[drone], rest)]
        return [piece for piece in pieces if piece.duration_s > EPS_S]


def sample_paths(start: np.ndarray, end: np.ndarray, delays: np.ndarray, bumps: np.ndarray,
                 tau: float, t: np.ndarray) -> Samples:
    """`Transition` motion at times t (T,) s: `Samples` (T, N, 3). Shapes as `Transition`;
    delays and bumps may also be (T, N) or broadcast to it (the resolver's candidates)."""
    u = np.clip((np.asarray(t, dtype=np.float64)[:, None] - delays) / tau, 0.0, 1.0)
    delta = end - start
    pos = start + profile.evaluate(profile.MIN_JERK, u)[..., None] * delta
    vel = (profile.evaluate(profile.MIN_JERK, u, 1) / tau)[..., None] * delta
    acc = (profile.evaluate(profile.MIN_JERK, u, 2) / tau**2)[..., None] * delta
    pos[..., 2] += bumps * profile.evaluate(profile.BUMP, u)
    vel[..., 2] += bumps * profile.evaluate(profile.BUMP, u, 1) / tau
    acc[..., 2] += bumps * profile.evaluate(profile.BUMP, u, 2) / tau**2
    return pos, vel, acc


class Timeline:
    """Segments one after another; ``starts`` (S,) s, ``duration_s`` the total."""

    def __init__(self, segments: Sequence[Segment]) -> None:
        if not segments:
            raise ValueError("a timeline needs at least one segment")
        self.segments = list(segments)
        lengths = np.array([segment.duration_s for segment in self.segments])
        self.starts = np.concatenate([[0.0], np.cumsum(lengths)[:-1]])
        self.duration_s = float(lengths.sum())
        self.n = self.segments[0].n

    def times(self, dt: float, dense: bool = False) -> np.ndarray:
        """(T,) s, increasing: every dt through each moving segment and both ends of each
        segment; static segments (holds) only at their ends unless ``dense``."""
        grids = []
        for start, segment in zip(self.starts, self.segments, strict=True):
            if segment.static and not dense:
                grids.append(np.array([start]))
            else:
                grids.append(start + np.arange(0.0, segment.duration_s, dt))
        grids.append(np.array([self.duration_s]))
        return np.unique(np.concatenate(grids))

    def sample(self, t: np.ndarray) -> Samples:
        """`Samples` (T, N, 3) at absolute times t (T,) s, clipped to [0, duration_s]."""
        t = np.clip(np.asarray(t, dtype=np.float64), 0.0, self.duration_s)
        which = np.clip(np.searchsorted(self.starts, t, side="right") - 1, 0,
                        len(self.segments) - 1)
        out = [np.empty((len(t), self.n, 3)) for _ in range(3)]
        for k in np.unique(which):
            rows = which == k
            local = np.minimum(t[rows] - self.starts[k], self.segments[k].duration_s)
            for array, part in zip(out, self.segments[k].sample(local), strict=True):
                array[rows] = part
        return out[0], out[1], out[2]

    def pieces(self, drone: int) -> list[Piece]:
        """Drone ``drone``'s whole show as polynomial pieces, in order."""
        return [piece for segment in self.segments for piece in segment.pieces(drone)]
