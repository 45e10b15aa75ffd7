"""Commands of several steps in the live session: which step flies, and its re-plan.

The planner plans every step up front (so a command whose third step is impossible is
refused before anything moves), each from the previous step's goals. The live session flies
the first step's goals as planned (slots assigned to the drones where they are); each later
step is planned again from the swarm's current state when the one before it has converged,
stalled or run past its time limit, so the assignment of drones to goals fits where the
drones really are.
"""

from __future__ import annotations

from dataclasses import dataclass

from skysim.control.worker import PendingPlan, Prepare, submit_plan
from skysim.errors import PlanRejected, SkySimError
from skysim.planners.auto import AutoPlanner
from skysim.planners.base import PlanContext, Planner
from skysim.types import Plan, SwarmState
from skysim.web.history import CommandRecord, read_back_line


@dataclass
class StepRun:
    """The steps of the flying command.

    texts: each step's command text, in order; index: the current step (0-based).
    began_s: simulated time the current step's goals took effect, s.
    limit_s: simulated time a step may fly before the next one starts, s.
    pending: the current step's re-plan while it is being computed.
    """

    texts: tuple[str, ...]
    planner: Planner
    limit_s: float
    began_s: float = 0.0
    index: int = 0
    pending: PendingPlan | None = None

    @property
    def last(self) -> bool:
        """True on the final step."""
        return self.index >= len(self.texts) - 1

    @property
    def text(self) -> str:
        """The current step's command text."""
        return self.texts[self.index]

    def label(self) -> str:
        """"step 2/3: form a circle"."""
        return f"step {self.index + 1}/{len(self.texts)}: {self.text}"

    @classmethod
    def begin(cls, record: CommandRecord, plan: Plan, planner: Planner, limit_s: float,
              now_s: float) -> StepRun:
        """The steps of ``plan`` (its first one flying from ``now_s``), shown in ``record``."""
        record.set_steps([(step.command, read_back_line(step.notes)) for step in plan.steps])
        record.mark_step(0, "flying")
        return cls(tuple(step.command for step in plan.steps), step_planner(planner), limit_s,
                   now_s)

    def advance(self, record: CommandRecord, outcome: str, state: SwarmState,
                ctx: PlanContext, timeout_s: float, prepare: Prepare | None = None) -> None:
        """Close the current step with ``outcome``; plan the next one from ``state`` (and
        ``prepare`` its goals, both off the loop)."""
        record.mark_step(self.index, outcome)
        self.index += 1
        record.step = self.index
        record.mark_step(self.index, "planning")
        self.pending = submit_plan(self.planner, self.text, state, ctx, timeout_s, prepare)
        record.message = f"{self.label()} (planning from where the drones are)"

    def started(self, record: CommandRecord, plan: Plan, now_s: float) -> None:
        """The current step's re-plan ``plan`` flies from ``now_s``."""
        self.pending, self.began_s = None, now_s
        record.mark_step(self.index, "flying", read_back_line(plan.notes))
        record.message = self.label()

    def failed(self, record: CommandRecord, error: SkySimError) -> tuple[str, str, str]:
        """The current step's re-plan failed: mark it; the command's (status, message,
        reason)."""
        rejected = isinstance(error, PlanRejected)
        status = "rejected" if rejected else "failed"
        reason = f"step {self.index + 1} ('{self.text}'): {error}"
        self.pending = None
        record.mark_step(self.index, status)
        return (status, f"{'rejected' if rejected else 'not flown'}: {reason} · holding "
                "position", reason)


def first_step(plan: Plan) -> Plan:
    """What flies first: ``plan`` itself unless it has several steps, else the first of
    ``plan.steps`` as a plan of its own: goals (N, 3) m, in drone order when the step says
    so (``PlanStep.ordered``, True where a planner has no such field), else slots to
    assign."""
    if len(plan.steps) <= 1:
        return plan
    step = plan.steps[0]
    return Plan(command=step.command, planner=plan.planner, goals=step.goals,
                ordered=bool(getattr(step, "ordered", True)),
                latency_s=plan.latency_s, notes=step.notes, warnings=step.warnings,
                spec=step.spec)


def step_planner(planner: Planner) -> Planner:
    """Who re-plans the steps: the offline parser inside `AutoPlanner` (only it splits
    commands into steps, and each step was already understood by it), else ``planner``."""
    return planner.offline if isinstance(planner, AutoPlanner) else planner
