"""A moving formation as a show segment: goals(t) and its feed-forward velocity.

`Moving` wraps a `skysim.formations.motion.Motion` of a base formation (a spin, orbit,
breath or wave; timed holds are plain `skysim.show.segments.Hold` s). Positions and
velocities are the motion's own (exact); accelerations are central differences of the
exact velocity. For export each drone's path is cut into `PIECE_S` pieces, each the quintic
that matches position, velocity and acceleration at both ends (error well under a
millimetre for the motions SkySim flies).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from skysim.formations.motion import Motion, sample
from skysim.show import profile
from skysim.show.segments import Piece, Samples

PIECE_S = 0.5
"""Length of one exported polynomial piece of a moving formation, s."""
DIFF_S = 1e-3
"""Step of the central difference giving accelerations, s."""


@dataclass(frozen=True)
class Moving:
    """``motion`` of ``base`` (N, 3) m, world, for the motion's duration_s s."""

    base: np.ndarray
    motion: Motion
    static = False

    @property
    def n(self) -> int:
        """Number of drones."""
        return int(self.base.shape[0])

    @property
    def duration_s(self) -> float:
        """How long the motion lasts, s (its speed-up and slow-down included)."""
        return self.motion.duration_s

    @property
    def end(self) -> np.ndarray:
        """Where the motion leaves the drones, (N, 3) m."""
        return sample(self.base, self.motion, np.array([self.duration_s]))[0][0]

    def sample(self, t: np.ndarray) -> Samples:
        """See `skysim.show.segments.Segment.sample`."""
        t = np.asarray(t, dtype=np.float64)
        pos, vel = sample(self.base, self.motion, t)
        ahead = sample(self.base, self.motion, np.minimum(t + DIFF_S, self.duration_s))[1]
        behind = sample(self.base, self.motion, np.maximum(t - DIFF_S, 0.0))[1]
        span = (np.minimum(t + DIFF_S, self.duration_s) - np.maximum(t - DIFF_S, 0.0))
        return pos, vel, (ahead - behind) / span[:, None, None]

    def pieces(self, drone: int) -> list[Piece]:
        """Quintic pieces of about `PIECE_S` s matching the motion at their ends."""
        count = max(1, math.ceil(self.duration_s / PIECE_S - 1e-9))
        knots = np.linspace(0.0, self.duration_s, count + 1)
        pos, vel, acc = (part[:, drone] for part in self.sample(knots))
        return [Piece(float(knots[k + 1] - knots[k]),
                      quintic(pos[k], vel[k], acc[k], pos[k + 1], vel[k + 1], acc[k + 1],
                              float(knots[k + 1] - knots[k])))
                for k in range(count)]


def quintic(p0: np.ndarray, v0: np.ndarray, a0: np.ndarray, p1: np.ndarray, v1: np.ndarray,
            a1: np.ndarray, h: float) -> np.ndarray:
    """(3, DEGREE + 1) coefficients (lowest power first, local time s) of the quintic from
    (p0 m, v0 m/s, a0 m/s^2) to (p1, v1, a1) in ``h`` s; each argument (3,)."""
    d = p1 - (p0 + v0 * h + a0 * h * h / 2)
    e = v1 - (v0 + a0 * h)
    f = a1 - a0
    coeffs = np.zeros((3, profile.DEGREE + 1))
    coeffs[:, 0], coeffs[:, 1], coeffs[:, 2] = p0, v0, a0 / 2
    coeffs[:, 3] = (10 * d - 4 * e * h + f * h * h / 2) / h**3
    coeffs[:, 4] = (-15 * d + 7 * e * h - f * h * h) / h**4
    coeffs[:, 5] = (6 * d - 3 * e * h + f * h * h / 2) / h**5
    return coeffs
