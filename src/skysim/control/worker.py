"""Planning off the control loop: a plan runs in a daemon thread and is polled each tick.

A planner may take seconds or hang (an LLM over the network). The loop never waits on it
longer than one control period at a time, and abandons it after the timeout; a hung thread
is left behind as a daemon so it cannot keep the process alive. The preparation of a plan's
goals for flight (guard and assignment: ~0.1-0.3 s at N = 1000) runs in the same thread,
so a wall-clock loop only ever swaps in goals that are ready.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from skysim.errors import PlannerTimeout, SkySimError
from skysim.planners.base import PlanContext, Planner
from skysim.types import Plan, SwarmState

Prepare = Callable[[Plan], np.ndarray]
"""plan -> its goals ready to fly, (N, 3) m in drone order (guarded, assigned); raises
`SkySimError` (e.g. `PlanRejected`) when they must not be flown."""


@dataclass
class PendingPlan:
    """A plan being computed; `poll` returns it, raises its error, or returns None."""

    command: str
    timeout_s: float
    started: float = field(default_factory=time.perf_counter)
    _done: threading.Event = field(default_factory=threading.Event)
    _plan: Plan | None = None
    _goals: np.ndarray | None = None
    _error: BaseException | None = None

    @property
    def goals(self) -> np.ndarray | None:
        """The finished plan's goals as ``prepare`` made them, (N, 3) m; None without one."""
        return self._goals

    def elapsed_s(self) -> float:
        """Wall time since the plan was submitted, s."""
        return time.perf_counter() - self.started

    def wait(self, timeout_s: float) -> bool:
        """Block up to ``timeout_s`` of wall time; True if the plan has finished."""
        return self._done.wait(max(0.0, timeout_s))

    def poll(self) -> Plan | None:
        """The plan if ready; None while pending; raises its error or `PlannerTimeout`."""
        if self._done.is_set():
            if self._error is not None:
                raise self._error
            return self._plan
        if self.elapsed_s() > self.timeout_s:
            raise PlannerTimeout(f"planner gave no answer within {self.timeout_s:g} s; holding")
        return None


def submit_plan(planner: Planner, command: str, state: SwarmState, ctx: PlanContext,
                timeout_s: float, prepare: Prepare | None = None) -> PendingPlan:
    """Start ``planner.plan`` on a snapshot of ``state`` in a daemon thread, then
    ``prepare`` its goals there too."""
    return _start(PendingPlan(command, timeout_s),
                  lambda: planner.plan(command, state, ctx), prepare)


def submit_prepared(plan: Plan, prepare: Prepare, timeout_s: float) -> PendingPlan:
    """Only ``prepare`` off the loop, for a plan already in hand (confirmed, drawn)."""
    return _start(PendingPlan(plan.command, timeout_s), lambda: plan, prepare)


def _start(pending: PendingPlan, make: Callable[[], Plan],
           prepare: Prepare | None) -> PendingPlan:
    def work() -> None:
        plan = None
        try:
            plan = make()
            if prepare is not None:
                pending._goals = prepare(plan)
            pending._plan = plan
        except SkySimError as error:
            if plan is not None and getattr(error, "plan", None) is None:
                error.plan = plan  # type: ignore[attr-defined]  # the refused plan, for the log
            pending._error = error
        except Exception as error:  # a planner bug must not take the loop down
            pending._error = SkySimError(f"planner failed: {type(error).__name__}: {error}")
        finally:
            pending._done.set()

    threading.Thread(target=work, name=f"plan:{pending.command[:30]}", daemon=True).start()
    return pending
