"""The normalised motion profiles of a transition, as polynomials in u = t / tau in [0, 1].

- ``MIN_JERK``: sigma(u) = 10 u^3 - 15 u^4 + 6 u^5, the minimum-jerk rest-to-rest profile
  (0 -> 1 with zero velocity and acceleration at both ends). Peak sigma' = 1.875 at u = 0.5;
  peak |sigma''| = 10 / sqrt(3) ~ 5.774 at u = 0.5 -+ sqrt(3) / 6.
- ``BUMP``: b(u) = 64 u^3 (1 - u)^3, a vertical detour shape: 0 at both ends with zero first
  and second derivatives there, 1 at u = 0.5.

Both are of degree <= 7, so every piece of a show is exactly one row of Crazyswarm2's
polynomial trajectory CSV (8 coefficients per axis, see `skysim.show.export`).
"""

from __future__ import annotations

import numpy as np
from numpy.polynomial import polynomial

DEGREE = 7
"""Pieces are polynomials of at most this degree (Crazyswarm2 / Crazyflie firmware)."""
MIN_JERK = np.array([0.0, 0.0, 0.0, 10.0, -15.0, 6.0, 0.0, 0.0])
"""sigma(u) coefficients, lowest power first."""
BUMP = np.array([0.0, 0.0, 0.0, 64.0, -192.0, 192.0, -64.0, 0.0])
"""b(u) = 64 u^3 (1 - u)^3 coefficients, lowest power first."""
PEAK_SPEED = 1.875
"""max sigma'(u)."""
PEAK_ACCEL = 10.0 / np.sqrt(3.0)
"""max |sigma''(u)|."""


def evaluate(coeffs: np.ndarray, u: np.ndarray, order: int = 0) -> np.ndarray:
    """The ``order``-th derivative (d/du) of the polynomial ``coeffs`` at ``u`` (any shape)."""
    return polynomial.polyval(u, polynomial.polyder(coeffs, order) if order else coeffs)


def in_time(coeffs: np.ndarray, tau: float) -> np.ndarray:
    """Coefficients of p(t) = coeffs(t / tau) in local time t, s: c_k / tau^k, (8,)."""
    return coeffs / tau ** np.arange(len(coeffs))
