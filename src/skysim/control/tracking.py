"""Flying a moving formation: the session's goals follow a reference p_ref(t) every tick.

The safety filters are unchanged. Every SkySim filter's nominal command is the attraction
Kp (g - p), so setting the goal of tick k to the *lead goal*

    g_k = p_ref(t_k) + (p_ref(t_k+1) - p_ref(t_k)) / (Kp dt)

makes the nominal u = v_ff + Kp (p_ref(t_k) - p): feed-forward plus feedback. A single
integrator on the reference then tracks it exactly; the filter still bounds every command
at v_max and keeps drones r_min apart. The tracking error is |p - p_ref| after each tick;
its mean, p99 and max over drone-ticks go out with the "motion_done" event (and from there
into metrics.json, `skysim.telemetry.tracking`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from skysim.formations.motion import Motion, end_positions, sample
from skysim.planners.timed import check_path, motion_of
from skysim.types import Plan

if TYPE_CHECKING:
    from skysim.control.session import Session

CHUNK_DRONE_TICKS = 500_000
"""Reference samples computed at once (ticks x drones)."""


def lead_goals(reference: np.ndarray, dt: float, kp: float) -> np.ndarray:
    """reference: (K + 1, N, 3) m at ticks k..k+K. Returns (K, N, 3) m goals whose
    attraction Kp (g - p_ref) is the reference's velocity over each tick."""
    return reference[:-1] + (reference[1:] - reference[:-1]) / (dt * kp)


def error_summary(errors: np.ndarray) -> dict[str, float]:
    """{mean, p99, max} m of tracking errors (any shape, m); zeros when empty."""
    values = np.asarray(errors, dtype=np.float64).ravel()
    if values.size == 0:
        return {"mean": 0.0, "p99": 0.0, "max": 0.0}
    return {"mean": float(values.mean()), "p99": float(np.percentile(values, 99)),
            "max": float(values.max())}


def motion_for(session: Session, plan: Plan) -> Motion | None:
    """The plan's motion, checked again from the formation the session holds (its goals,
    which the motion moves); None for a static plan. Raises `PlanRejected`."""
    motion = motion_of(plan.spec)
    if motion is not None:
        check_path(session.goals, motion, session.ctx)
    return motion


def fly_motion(session: Session, motion: Motion, base: np.ndarray) -> bool:
    """Fly ``motion`` of ``base`` (N, 3) m tick by tick; leave the session's goals at its
    end formation. False if a newer command interrupted it (event "superseded")."""
    dt, kp = session.config.sim.dt, session.config.apf.kp
    ticks = int(np.ceil(motion.duration_s / dt - 1e-9))
    chunk = max(1, CHUNK_DRONE_TICKS // max(1, len(base)))
    errors: list[np.ndarray] = []
    began = session.time_s
    for first in range(0, ticks, chunk):
        count = min(chunk, ticks - first)
        reference = sample(base, motion, (first + np.arange(count + 1)) * dt)[0]
        goals = lead_goals(reference, dt, kp)
        for k in range(count):
            if session.interrupted():
                reason = "superseded by a newer command"
                session.emit("superseded", reason, reason=reason)
                return False
            session.goals = goals[k]
            session.tick()
            errors.append(np.linalg.norm(session.state.positions - reference[k + 1], axis=1))
    session.goals = end_positions(base, motion)
    summary = error_summary(np.array(errors))
    session.emit("motion_done", f"{motion.kind} done: tracking error mean "
                 f"{summary['mean'] * 100:.1f} cm, p99 {summary['p99'] * 100:.1f} cm",
                 motion=motion.to_dict(), started_s=began, tracking_error_m=summary,
                 drone_ticks=int(sum(len(e) for e in errors)))
    return True


class MotionPlayer:
    """A motion played one tick at a time by a loop that owns its ticks (the ground
    station): ``next_goals()`` gives the lead goals (N, 3) m of the coming tick, advancing
    the motion's clock by dt while not ``done``; ``end`` is where it stops, (N, 3) m."""

    def __init__(self, base: np.ndarray, motion: Motion, dt: float, kp: float) -> None:
        self.base, self.motion, self.dt, self.kp = np.asarray(base, float), motion, dt, kp
        self.ticks = int(np.ceil(motion.duration_s / dt - 1e-9))
        self.tick = 0
        self.end = end_positions(self.base, motion)

    @property
    def done(self) -> bool:
        """True once every tick of the motion has been handed out."""
        return self.tick >= self.ticks

    def next_goals(self) -> np.ndarray:
        """The lead goals of the coming tick (the end formation once done)."""
        if self.done:
            return self.end
        times = (self.tick + np.arange(2)) * self.dt
        self.tick += 1
        return lead_goals(sample(self.base, self.motion, times)[0], self.dt, self.kp)[0]
