"""The data records that flow through SkySim: swarm state, plans and filter results.

Arrays, not objects: row i of every ``(N, 3)`` array is drone i.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from skysim.frames import yaw_of


def as_points(array: Any, name: str = "positions") -> np.ndarray:
    """Return ``array`` as a float64 ``(N, 3)`` array or raise ``ValueError`` naming ``name``."""
    points = np.asarray(array, dtype=np.float64)
    if points.ndim != 2 or points.shape[1] != 3:
        raise ValueError(f"{name} must have shape (N, 3), got {points.shape}")
    return points


@dataclass(frozen=True)
class SwarmState:
    """A snapshot of the swarm (the paper's ``/odom``).

    positions: (N, 3) m, world frame (X forward, Y left, Z up).
    velocities: (N, 3) m/s, world frame.
    time_s: simulated time of the snapshot, s.
    orientations: (N, 4) unit quaternions (x, y, z, w), body to world, where the backend
        knows attitudes (quadrotor, ROS 2 odometry); None = level, yaw 0 (kinematic).
    uncertainty_m: (N,) m, how far drone i may be from its reported position (ROS 2: v_max
        x the age of stale odometry); safety filters keep r_min + u_i + u_j between i and j
        and command drones with u_i > 0 zero velocity. None = all zero.
    """

    positions: np.ndarray
    velocities: np.ndarray
    time_s: float = 0.0
    orientations: np.ndarray | None = None
    uncertainty_m: np.ndarray | None = None

    @property
    def n(self) -> int:
        """Number of drones."""
        return int(self.positions.shape[0])

    @property
    def yaw_rad(self) -> np.ndarray:
        """(N,) rad: each drone's heading from ``orientations`` (zeros without them)."""
        if self.orientations is None:
            return np.zeros(self.n)
        return yaw_of(self.orientations)

    @classmethod
    def at_rest(cls, positions: Any, time_s: float = 0.0) -> SwarmState:
        """A swarm hovering still at ``positions`` (N, 3) m."""
        points = as_points(positions).copy()
        return cls(points, np.zeros_like(points), float(time_s))


@dataclass(frozen=True)
class PlanStep:
    """One step of a command of several ("take off, then form a circle, then land").

    goals: (N, 3) m, world, planned from the previous step's goals; row i is drone i's when
        ``ordered`` (and every step before was ordered), otherwise formation slots.
    """

    command: str
    goals: np.ndarray
    notes: tuple[str, ...] = ()
    warnings: tuple[str, ...] = ()
    spec: dict[str, Any] = field(default_factory=dict)
    ordered: bool = True

    def to_dict(self) -> dict[str, Any]:
        """JSON-able form: command, goals, ordered, notes, warnings, spec."""
        return {"command": self.command, "goals": np.round(self.goals, 6).tolist(),
                "ordered": self.ordered, "notes": list(self.notes),
                "warnings": list(self.warnings), "spec": self.spec}


@dataclass(frozen=True)
class Plan:
    """Goal positions for every drone, produced by a planner from one command.

    goals: (N, 3) m, world frame. Row i is drone i's goal when ``ordered`` is True (the
        command fixed who goes where: swap, relative moves); otherwise rows are formation
        slots still to be assigned to drones.
    latency_s: wall time the planner took, s.
    notes: what the planner assumed or did, in words (shown to the user).
    warnings: things the user should know (spacing below the safety radius, ...).
    spec: a JSON-able description of what was understood (shape and parameters);
        ``spec["action"]`` names a flight phase ("takeoff", "land") where there is one.
    steps: for a command of several steps, each step in order; ``goals`` is the last one's.
    """

    command: str
    planner: str
    goals: np.ndarray
    ordered: bool = False
    latency_s: float = 0.0
    notes: tuple[str, ...] = ()
    warnings: tuple[str, ...] = ()
    spec: dict[str, Any] = field(default_factory=dict)
    steps: tuple[PlanStep, ...] = ()

    @property
    def n(self) -> int:
        """Number of goals."""
        return int(self.goals.shape[0])

    @property
    def landing(self) -> bool:
        """True for a landing plan (``spec["action"] == "land"``): its goals may lie on the
        ground, z = 0, below the geofence floor (see `skysim.guard.check_goals`)."""
        return self.spec.get("action") == "land"

    def to_dict(self) -> dict[str, Any]:
        """JSON-able form used by ``skysim plan --json``."""
        return {
            "command": self.command,
            "planner": self.planner,
            "drones": self.n,
            "goals": np.round(self.goals, 6).tolist(),
            "ordered": self.ordered,
            "latency_s": self.latency_s,
            "notes": list(self.notes),
            "warnings": list(self.warnings),
            "spec": self.spec,
            **({"steps": [step.to_dict() for step in self.steps]} if self.steps else {}),
        }


@dataclass(frozen=True)
class FilterResult:
    """What a safety filter decided this tick.

    velocities: (N, 3) m/s, world frame, the commands to send.
    active: (N,) bool, True where a safety constraint changed drone i's command
        (repulsion or saturation for APF).
    info: filter-specific diagnostics (counts, neighbour pairs, ...).
    """

    velocities: np.ndarray
    active: np.ndarray
    info: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class Event:
    """Something that happened during a run, stamped with simulated time.

    kind: one of "command" (text received), "plan_applied" (new goals flying; starts a
        segment), "plan_rejected" (guard refused it; holding), "plan_failed" (planner error
        or timeout; holding), "converged", "stalled", "time_limit"; on ROS 2 "odom_stale",
        "odom_resumed" (`skysim.ros2.watchdog`).
    data: JSON-able details (planner, latency_s, reason, ...).
    """

    time_s: float
    kind: str
    message: str = ""
    data: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """JSON-able form."""
        return {"time_s": self.time_s, "kind": self.kind, "message": self.message,
                "data": self.data}
