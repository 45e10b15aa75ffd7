"""The ``[quadrotor]`` config section: airframe, physics rate and the world's disturbances.

A module of `skysim.config` (not of ``skysim.backends``, so importing the config never
imports a backend); ``Config.quadrotor`` holds one. Every disturbance is off by
default, and all of them draw from one generator seeded by ``seed``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from skysim.errors import ConfigError

AIRFRAMES = ("cf21", "cf21_brushless")
"""Airframe data files shipped in ``skysim/backends/quadrotor/airframes/``."""


@dataclass(frozen=True)
class QuadrotorParams:
    """Settings of the MuJoCo quadrotor backend (``--backend quadrotor``)."""

    airframe: str = "cf21"
    """Which airframe data file: "cf21" (Crazyflie 2.1) or "cf21_brushless"."""
    physics_hz: float = 500.0
    """MuJoCo step rate and the onboard attitude/rate loop rate, Hz (firmware: 500 Hz)."""
    velocity_loop_hz: float = 100.0
    """Onboard velocity loop rate, Hz (firmware position/velocity controller: 100 Hz)."""
    odometry_noise_m: float = 0.0
    """Std of Gaussian noise on reported positions, m (velocities get it per second)."""
    odometry_latency_s: float = 0.0
    """Age of the state the safety filter sees, s (rounded to whole control ticks)."""
    command_drop_rate: float = 0.0
    """Probability that a drone misses one 20 Hz velocity command (it keeps the last)."""
    wind_x_mps: float = 0.0
    """Constant wind velocity along X (forward), m/s, world frame."""
    wind_y_mps: float = 0.0
    """Constant wind velocity along Y (left), m/s, world frame."""
    gust_std_mps: float = 0.0
    """Std of the gust velocity (Ornstein-Uhlenbeck, per drone and axis), m/s."""
    gust_time_s: float = 2.0
    """Correlation time of gusts, s."""
    thrust_mismatch: float = 0.0
    """Std of each motor's relative thrust error (seeded once per reset), 1 = 100 %."""
    downwash: bool = False
    """Push a drone down while another flies above it (see disturbances.downwash_force)."""
    seed: int = 0
    """Seed of every disturbance draw."""

    def validate(self) -> None:
        if self.airframe not in AIRFRAMES:
            raise ConfigError(f"quadrotor.airframe must be one of {', '.join(AIRFRAMES)}, "
                              f"got {self.airframe!r}")
        if not (math.isfinite(self.physics_hz) and 100.0 <= self.physics_hz <= 10_000.0):
            raise ConfigError(f"quadrotor.physics_hz must lie in [100, 10000], "
                              f"got {self.physics_hz!r}")
        if not (math.isfinite(self.velocity_loop_hz)
                and 0 < self.velocity_loop_hz <= self.physics_hz):
            raise ConfigError("quadrotor.velocity_loop_hz must be > 0 and <= physics_hz")
        for name in ("odometry_noise_m", "odometry_latency_s", "gust_std_mps",
                     "thrust_mismatch"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise ConfigError(f"quadrotor.{name} must be >= 0, got {value!r}")
        if not 0.0 <= self.command_drop_rate < 1.0:
            raise ConfigError("quadrotor.command_drop_rate must lie in [0, 1)")
        if not (math.isfinite(self.gust_time_s) and self.gust_time_s > 0):
            raise ConfigError("quadrotor.gust_time_s must be > 0")
        if self.thrust_mismatch >= 0.5:
            raise ConfigError("quadrotor.thrust_mismatch must be below 0.5")

    @property
    def wind_mps(self) -> tuple[float, float, float]:
        """Constant wind velocity (x, y, 0), m/s, world frame."""
        return (self.wind_x_mps, self.wind_y_mps, 0.0)

    @property
    def disturbed(self) -> bool:
        """True if any disturbance is on."""
        return bool(self.odometry_noise_m or self.odometry_latency_s or self.command_drop_rate
                    or self.wind_x_mps or self.wind_y_mps or self.gust_std_mps
                    or self.thrust_mismatch or self.downwash)
