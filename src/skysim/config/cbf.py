"""The ``[cbf]`` config section: the control-barrier-function filter and its deadlock resolver.

A module of `skysim.config` (whose ``Config.cbf`` holds one), so the core config stays small.
The maths these numbers enter is documented in `skysim.safety.cbf`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from skysim.errors import ConfigError

CBF_SOLVERS = ("auto", "osqp", "decentralised")
"""auto: the sparse OSQP QP up to ``osqp_max_drones`` when osqp is installed, else the
vectorised decentralised form; osqp / decentralised force one."""
ROUTE_MODES = ("auto", "off")
"""auto: dense swarms whose positions and goals sit on one lattice fly planned lattice
routes (`skysim.safety.routes`) through the filter; off: always purely reactive."""


@dataclass(frozen=True)
class CbfParams:
    """Discrete-time CBF safety filter settings (SI units)."""

    gamma: float = 0.6
    """Barrier decay per tick, in (0, 1]: h(p+) >= (1 - gamma) h(p) with h = d - r_safe."""
    geofence_gamma: float = 0.3
    """The same decay for the geofence and ground barriers, in (0, 1]."""
    margin_m: float = 0.005
    """r_safe = apf.r_min + margin_m: the kept separation, m (absorbs float rounding)."""
    sensing_radius_m: float = 1.5
    """Neighbours within this centre distance enter the QP, m; must be at least
    r_safe + 2 v_max dt / gamma (checked when the filter is built)."""
    solver: str = "auto"
    """One of CBF_SOLVERS."""
    osqp_max_drones: int = 30
    """auto uses OSQP up to this many drones, the decentralised form above (the OSQP path
    deadlocked the N = 100 lattice swap, which the decentralised form completes)."""
    sweeps: int = 20
    """Dual coordinate-ascent sweeps of the decentralised solver (it certifies after)."""
    deadlock: bool = True
    """Detect drones stopped short of their goals and give them a right-hand bias."""
    deadlock_progress: float = 0.25
    """A drone is blocked while its speed towards its goal is below this share of the
    nominal speed, with a neighbour constraint active."""
    deadlock_detect_s: float = 1.0
    """Blocked this long counts as a deadlock, s."""
    deadlock_max_angle_deg: float = 90.0
    """Largest right-hand rotation of a blocked drone's nominal velocity, degrees."""
    deadlock_ramp_s: float = 1.0
    """The rotation grows linearly to its maximum over this blocked time, s."""
    route: str = "auto"
    """One of ROUTE_MODES."""
    route_min_drones: int = 500
    """auto plans lattice routes from this many drones up."""
    route_spacing_m: float = 1.0
    """Horizontal cell spacing of the routing lattice, m; at least r_safe (checked by the
    filter)."""
    route_level_spacing_m: float = 0.85
    """Vertical spacing of its levels, m; at least r_safe (checked by the filter)."""
    route_against_cost: float = 4.0
    """Cost of a lattice move against its one-way lane (a move along it costs 1)."""
    route_max_steps: int = 300
    """Longest route plan, lattice steps; drones not home by then finish reactively."""
    route_stretch: float = 1.5
    """Routes are flown only if the plan brings 95 % of the drones home within this many
    times the longest straight flight (in metres of lattice steps); else the filter stays
    reactive (see `skysim.safety.route_builder.fit_routes`)."""

    def validate(self) -> None:
        for name in ("gamma", "geofence_gamma"):
            value = getattr(self, name)
            if not (math.isfinite(value) and 0.0 < value <= 1.0):
                raise ConfigError(f"cbf.{name} must lie in (0, 1], got {value!r}")
        for name in ("margin_m", "deadlock_progress"):
            if not (math.isfinite(getattr(self, name)) and getattr(self, name) >= 0):
                raise ConfigError(f"cbf.{name} must be >= 0, got {getattr(self, name)!r}")
        for name in ("sensing_radius_m", "deadlock_detect_s", "deadlock_ramp_s"):
            if not (math.isfinite(getattr(self, name)) and getattr(self, name) > 0):
                raise ConfigError(f"cbf.{name} must be > 0, got {getattr(self, name)!r}")
        if self.solver not in CBF_SOLVERS:
            raise ConfigError(f"cbf.solver must be one of {', '.join(CBF_SOLVERS)}, "
                              f"got {self.solver!r}")
        if self.route not in ROUTE_MODES:
            raise ConfigError(f"cbf.route must be one of {', '.join(ROUTE_MODES)}, "
                              f"got {self.route!r}")
        for name in ("route_spacing_m", "route_level_spacing_m", "route_against_cost",
                     "route_stretch"):
            if not (math.isfinite(getattr(self, name)) and getattr(self, name) >= 1e-3):
                raise ConfigError(f"cbf.{name} must be positive, got {getattr(self, name)!r}")
        if self.route_min_drones < 1 or self.route_max_steps < 1:
            raise ConfigError("cbf.route_min_drones and cbf.route_max_steps must be >= 1")
        if self.sweeps < 1 or self.osqp_max_drones < 0:
            raise ConfigError("cbf.sweeps must be >= 1 and cbf.osqp_max_drones >= 0")
        if not 0.0 <= self.deadlock_max_angle_deg <= 90.0:
            raise ConfigError(f"cbf.deadlock_max_angle_deg must lie in [0, 90], got "
                              f"{self.deadlock_max_angle_deg!r}")
