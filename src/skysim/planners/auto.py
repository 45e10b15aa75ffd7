"""`--planner auto`: the offline parser first, an LLM only when the parser does not understand.

The fallback is the LLM planner the user named (``[planner] fallback`` or ``--fallback``),
asked in its own mode and told what the parser understood and why it refused. It is never
asked when the parser refused because the text is not an order (a negation, condition or
question: `NotFlown`) or when a plan was understood but rejected as unsafe (`PlanRejected`).
The answer says which planner answered and reads the plan back in words. A local model's
plan (measured: the shipped small models misread most everyday commands) flies only once a
person confirmed that read-back: ``confirm(plan) -> bool``, by default a prompt on the
terminal, or ``[planner] confirm_local = false`` (``--yes``).
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from dataclasses import replace

from skysim.config import Config
from skysim.errors import CommandNotUnderstood, NotFlown
from skysim.planners.base import PLANNERS, PlanContext, Planner
from skysim.types import Plan, SwarmState

Confirm = Callable[[Plan], bool]


class AutoPlanner:
    """Offline first; ``fallback`` (an LLM planner) for commands the parser refuses."""

    name = "auto"

    def __init__(self, offline: Planner, fallback: Planner | None = None,
                 confirm: Confirm | None = None) -> None:
        self.offline = offline
        self.fallback = fallback
        self.confirm = confirm

    def plan(self, command: str, state: SwarmState, ctx: PlanContext) -> Plan:
        """The offline plan, or the fallback's when the parser did not understand."""
        try:
            return self.offline.plan(command, state, ctx)
        except NotFlown:
            raise
        except CommandNotUnderstood as refusal:
            if self.fallback is None:
                raise CommandNotUnderstood(f"{refusal} (no fallback planner is set: "
                                           "--fallback gemini|openai|local)") from None
            return self._ask_fallback(command, state, ctx, str(refusal))

    def _ask_fallback(self, command: str, state: SwarmState, ctx: PlanContext,
                      refusal: str) -> Plan:
        assert self.fallback is not None
        plan = self.fallback.plan(command, state, replace(ctx, hint=refusal))
        name = self.fallback.name
        plan = replace(plan, planner=f"{name} (fallback)",
                       notes=(f"the offline parser refused ({refusal}); answered by {name}",
                              *plan.notes))
        if self.confirm is not None and not self.confirm(plan):
            raise CommandNotUnderstood(f"{name}'s plan was not confirmed, so nothing is "
                                       f"flown ({plan.notes[1] if len(plan.notes) > 1 else ''})")
        return plan


def ask_on_terminal(plan: Plan) -> bool:
    """Show the read-back and ask "fly this? [y/N]"; no terminal means no."""
    if not sys.stdin.isatty():
        raise CommandNotUnderstood(f"{plan.planner} answered, and a local model's plan must "
                                   "be confirmed before it flies: run in a terminal or pass "
                                   "--yes")
    print("\n".join(f"  {note}" for note in plan.notes), file=sys.stderr)
    answer = input(f"fly {plan.planner}'s plan? [y/N] ")
    return answer.strip().lower() in ("y", "yes")


def make_auto_planner(config: Config) -> AutoPlanner:
    """Registry factory: offline, plus ``config.planner.fallback`` when one is named."""
    name = config.planner.fallback
    fallback = PLANNERS.create(name, config) if name else None
    confirm = ask_on_terminal if name == "local" and config.planner.confirm_local else None
    return AutoPlanner(PLANNERS.create("offline", config), fallback, confirm)
