"""The ground station's confirmation gate for a local model's plan (`AutoPlanner.confirm`).

On a terminal `AutoPlanner` asks "fly this? [y/N]" inside its ``plan`` call. The live
session must not block its planning worker on a person, so the gate replaces that hook:
the hook only notes (per worker thread) that the plan needs a person's yes and lets the
planner return; `GatedPlanner` then raises `AwaitingConfirmation` carrying the plan, and
the live session parks it (the swarm holds its last goals, the loop keeps ticking) until
``POST /api/confirm`` decides or `CONFIRM_TIMEOUT_S` passes.
"""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass, field

from skysim.errors import InvalidInput, SkySimError
from skysim.planners.auto import AutoPlanner
from skysim.planners.base import PlanContext, Planner
from skysim.types import Plan, SwarmState
from skysim.web.history import CommandRecord

CONFIRM_TIMEOUT_S = 60.0
"""A parked plan not confirmed within this much wall time is cancelled, s."""


class AwaitingConfirmation(SkySimError):
    """Not an error to show: the plan is ready and waits for a person's yes or no."""

    def __init__(self, plan: Plan) -> None:
        super().__init__(f"{plan.planner}'s plan awaits confirmation")
        self.plan = plan


@dataclass
class Parked:
    """A plan waiting for confirmation; ``deadline`` is a `time.monotonic` time, s."""

    record: CommandRecord
    plan: Plan
    deadline: float = field(default_factory=lambda: time.monotonic() + CONFIRM_TIMEOUT_S)

    def expired(self) -> bool:
        """True once the deadline has passed."""
        return time.monotonic() >= self.deadline

    def cancel(self, message: str, status: str = "cancelled") -> None:
        """Nothing of the plan flies; the record says why (``message``)."""
        self.record.finish(status, f"{message} · holding position", message)


class ConfirmationGate:
    """Installs its hook on an `AutoPlanner` that asks for confirmation (see module) and
    keeps the one plan parked for a person's answer (the newest command's; a newer command,
    a stop or a reset cancels it)."""

    def __init__(self) -> None:
        self._asked = threading.local()
        self.parked: Parked | None = None

    def park(self, record: CommandRecord, plan: Plan, timeout_s: float) -> Parked:
        """Hold ``plan`` for ``timeout_s`` of wall time; ``record`` says so."""
        record.take_plan(plan)
        record.finish("awaiting_confirmation",
                      f"awaiting confirmation: fly {plan.planner}'s plan? (cancelled unless "
                      f"confirmed within {timeout_s:g} s) · holding position")
        self.parked = Parked(record, plan, time.monotonic() + timeout_s)
        return self.parked

    def take(self, command_id: int) -> Parked:
        """The parked plan of command ``command_id``, no longer parked."""
        parked = self.parked
        if parked is None or parked.record.id != command_id:
            raise InvalidInput(f"command {command_id} is not awaiting confirmation")
        self.parked = None
        return parked

    def drop(self) -> Parked | None:
        """The parked plan, if any, no longer parked (to cancel it)."""
        parked, self.parked = self.parked, None
        return parked

    def hook(self, plan: Plan) -> bool:
        """The replacement `AutoPlanner.confirm`: note the plan, let the planner return."""
        self._asked.plan = plan
        return True

    def wrap(self, planner: Planner) -> Planner:
        """``planner`` itself, or a gated view of it when it is an `AutoPlanner` with a
        confirm hook (the hook is replaced by this gate's, once)."""
        if not isinstance(planner, AutoPlanner) or planner.confirm is None:
            return planner
        if planner.confirm != self.hook:
            planner.confirm = self.hook
        return GatedPlanner(planner, self)

    def plan(self, planner: Planner, command: str, state: SwarmState, ctx: PlanContext) -> Plan:
        """``planner.plan``; raises `AwaitingConfirmation` when the hook was asked."""
        self._asked.plan = None
        plan = planner.plan(command, state, ctx)
        if getattr(self._asked, "plan", None) is not None:
            self._asked.plan = None
            raise AwaitingConfirmation(plan)
        return plan


class GatedPlanner:
    """A planner whose plans that need confirmation come back as `AwaitingConfirmation`."""

    def __init__(self, inner: Planner, gate: ConfirmationGate) -> None:
        self.inner, self.gate = inner, gate
        self.name = inner.name

    def plan(self, command: str, state: SwarmState, ctx: PlanContext) -> Plan:
        """See `ConfirmationGate.plan`."""
        return self.gate.plan(self.inner, command, state, ctx)
