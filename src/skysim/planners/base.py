"""The Planner seam: text + current swarm state -> `Plan`."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from skysim.config import ApfParams, Geofence
from skysim.registry import Registry
from skysim.types import Plan, SwarmState


@dataclass(frozen=True)
class PlanContext:
    """What a planner may know besides the command and the state."""

    geofence: Geofence = field(default_factory=Geofence)
    r_min: float = ApfParams().r_min
    """Safety radius, m: formations spaced closer than this get a warning."""
    v_max: float = ApfParams().v_max
    """Speed limit of the safety filter, m/s: a moving formation must stay within it."""
    home: np.ndarray | None = None
    """Where each drone started, (N, 3) m, world ("return home"); None when unknown."""
    hint: str | None = None
    """What another planner made of the command (the offline parser's refusal), for an LLM
    asked as the fallback of ``--planner auto``."""


class Planner(Protocol):
    """Turns a command into goals; may be slow and may raise `SkySimError`."""

    name: str

    def plan(self, command: str, state: SwarmState, ctx: PlanContext) -> Plan:
        """Return a plan with ``state.n`` goals (N, 3) m, world frame."""
        ...


PLANNERS: Registry[Planner] = Registry("planner")
"""Planner factories by name; each factory takes a `skysim.config.Config`."""
