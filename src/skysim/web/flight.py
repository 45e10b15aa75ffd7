"""The command the live swarm is flying, judged the way `Session.command` judges one.

Each tick `Flight.verdict` says whether the current goals are done with: converged (every
drone within the goal tolerance), stalled (everyone stopped short for `STALL_TIME_S`) or,
for a step before the last of a command of several, past the step's time limit. Then the
next step starts or the command ends (`LiveSession._judge_flight`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.spatial import cKDTree

from skysim.config import SimParams
from skysim.control.session import STALL_SPEED_MPS, STALL_TIME_S
from skysim.web.history import CommandRecord
from skysim.web.steps import StepRun

Verdict = tuple[str, str, str]
"""(status, message, reason): "converged" | "stalled" | "time_limit", in words."""


@dataclass
class Flight:
    """The flying command: its record, its steps (several only) and the stall clock.

    applied_s: simulated time its first goals took effect, s.
    stopped_since: simulated time every drone has been still since, s (None: moving).
    """

    record: CommandRecord
    applied_s: float
    steps: StepRun | None = None
    stopped_since: float | None = None

    @property
    def replanning(self) -> bool:
        """True while the next step is being planned (nothing to judge)."""
        return self.steps is not None and self.steps.pending is not None

    @property
    def more_steps(self) -> bool:
        """True on a step before the last one."""
        return self.steps is not None and not self.steps.last

    def verdict(self, error: np.ndarray, moving: float, now_s: float, sim: SimParams,
                emit: Callable[..., object]) -> Verdict | None:
        """The verdict on the current goals, or None while they still fly; logs its event.

        error: (N,) m, each drone's distance to its goal; moving: fastest speed, m/s.
        """
        since = self.applied_s if self.steps is None else self.steps.began_s
        if error.max(initial=0.0) <= sim.goal_tolerance_m:
            took = now_s - since
            emit("converged", f"converged in {took:.1f} s", convergence_time_s=took)
            return "converged", f"converged in {took:.1f} s", ""
        self.stopped_since = (None if moving > STALL_SPEED_MPS
                              else (self.stopped_since or now_s))
        if self.stopped_since is not None and now_s - self.stopped_since >= STALL_TIME_S:
            short = int((error > sim.goal_tolerance_m).sum())
            reason = (f"stalled: {short} drone(s) stopped short of their goals "
                      f"(max error {error.max():.2f} m)")
            emit("stalled", reason, reason=reason)
            return "stalled", reason, reason
        if self.more_steps and self.steps is not None and now_s - since >= self.steps.limit_s:
            reason = f"time limit {self.steps.limit_s:g} s reached before convergence"
            emit("time_limit", reason, reason=reason)
            return "time_limit", reason, reason
        return None

    def final(self, verdict: Verdict, now_s: float) -> Verdict:
        """The command's own verdict after its last goals' ``verdict``: a converged
        command's time counts from its first goals (all its steps)."""
        status, message, reason = verdict
        if status == "converged":
            took = now_s - self.applied_s
            self.record.convergence_time_s = took
            message = f"converged in {took:.1f} s" + (
                f" ({len(self.steps.texts)} steps)" if self.steps is not None else "")
        return status, message, reason

    def note_traffic(self, traffic: str | None) -> bool:
        """Show the filter's traffic mode among the record's notes (one line, the latest:
        "planning routes", then the verdict); plain reactive flight is no news. True if
        the notes changed."""
        if traffic is None or traffic == "reactive":
            return False
        line = f"traffic: {traffic}"
        if line in self.record.notes:
            return False
        self.record.notes = [n for n in self.record.notes if not n.startswith("traffic: ")]
        self.record.notes.append(line)
        return True


def tick_stats(positions: np.ndarray, speeds: np.ndarray, error: np.ndarray,
               tolerance: float) -> dict[str, Any]:
    """d_min_m (None for one drone), speed_max_mps, speed_mean_mps, error_max_m and at_goal
    (drones within ``tolerance`` m) of one tick: positions (N, 3) m, speeds (N,) m/s,
    error (N,) m to the goals."""
    d_min = (float(cKDTree(positions).query(positions, k=2)[0][:, 1].min())
             if len(positions) > 1 else None)
    return {"d_min_m": d_min, "speed_max_mps": float(speeds.max()),
            "speed_mean_mps": float(speeds.mean()), "error_max_m": float(error.max()),
            "at_goal": int((error <= tolerance).sum())}
