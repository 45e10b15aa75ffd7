"""The live session behind the ground station: one `Session` ticking at 20 Hz in real time.

A thin shell over the core: each step polls the pending plan (`control.worker`), ticks the
`Session` (filter -> backend -> recorder) and judges the flying command the way
`Session.command` does (converged within the goal tolerance, stalled, ...). Commands never
block the loop: while a plan is pending the swarm keeps flying its last goals; a plan that
fails or is rejected leaves them in force. Every public method takes the one lock, so the
web handlers (any thread) and the loop thread see a consistent swarm.
"""

from __future__ import annotations

import threading
import time
from typing import Any

import numpy as np
from scipy.spatial import cKDTree

from skysim.assignment import assigned_goals
from skysim.config import Config
from skysim.control.session import STALL_SPEED_MPS, STALL_TIME_S, Session
from skysim.control.worker import PendingPlan, submit_plan
from skysim.errors import InvalidInput, PlanRejected, SkySimError
from skysim.guard import check_goals
from skysim.spawn import check_drone_count
from skysim.telemetry.recorder import MemoryRecorder
from skysim.types import Plan
from skysim.web.history import CommandLog, CommandRecord
from skysim.web.pattern import pattern_plan

MAX_WEB_DRONES = 1000
"""Largest swarm the ground station streams (the core goes to 10,000)."""
MAX_COMMAND_CHARS = 2000
"""Longest command text accepted."""
MAX_RECORDED_DRONE_TICKS = 4_000_000
"""A recording episode rolls over past this many drone-ticks (~200 MB at float32)."""


class LiveSession:
    """A swarm that flies in real time while commands, drawings and settings come in."""

    def __init__(self, config: Config, n: int = 10, *, positions: np.ndarray | None = None,
                 time_scale: float = 1.0) -> None:
        self.config = config.validate()
        self.time_scale = float(time_scale)
        self.paused = False
        self.log = CommandLog()
        self.episode = 0
        self.goals_version = 0
        self.lock = threading.RLock()
        self._pending: tuple[CommandRecord, PendingPlan] | None = None
        self._flying: CommandRecord | None = None
        self._stopped_since: float | None = None
        self._stats: dict[str, float | None] = {}
        self._thread: threading.Thread | None = None
        self._stop = threading.Event()
        self.session = self._new_session(_web_drone_count(n), positions)

    # -- the loop -------------------------------------------------------------------------
    def start(self) -> None:
        """Run `step` at the control rate (times time_scale) in a daemon thread."""
        if self._thread is None:
            self._stop.clear()
            self._thread = threading.Thread(target=self._run, name="skysim-live", daemon=True)
            self._thread.start()

    def close(self) -> None:
        """Stop the loop thread (idempotent)."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=2.0)
            self._thread = None

    def step(self) -> None:
        """One control period: apply a finished plan, then tick unless paused."""
        with self.lock:
            self._poll_pending()
            if self.paused:
                return
            self.session.tick()
            self._after_tick()

    def _run(self) -> None:
        deadline = time.perf_counter()
        while not self._stop.is_set():
            self.step()
            period = self.config.sim.dt / max(self.time_scale, 1e-3)
            deadline = max(deadline + period, time.perf_counter() - period)
            self._stop.wait(max(0.0, deadline - time.perf_counter()))

    # -- commands ---------------------------------------------------------------------------
    def command(self, text: str) -> CommandRecord:
        """Plan ``text`` off the loop; the record reports what becomes of it."""
        text = _command_text(text)
        with self.lock:
            record = self._add(text, "text")
            self.session.emit("command", text, command=text)
            self._supersede_pending("a newer command was sent")
            s = self.session
            self._pending = (record, submit_plan(s.planner, text, s.state, s.ctx,
                                                 self.config.planner.timeout_s))
            return record

    def pattern(self, points: object) -> CommandRecord:
        """Fly a drawn pattern (K, 3) m through the guard and the assignment."""
        with self.lock:
            plan = pattern_plan(points, self.session.n, self.config.apf.r_min)
            record = self._add(plan.command, "canvas")
            self.session.emit("command", plan.command, command=plan.command)
            self._supersede_pending("a drawn pattern was sent")
            self._apply(record, plan)
            return record

    def stop_all(self) -> CommandRecord:
        """Hold everyone where they are now, dropping any pending plan."""
        with self.lock:
            self._supersede_pending("stopped: stop all", status="stopped")
            self._end_flight("stopped", "stopped: stop all")
            self._set_goals(self.session.state.positions.copy())
            self.session.emit("stop", "stop all: holding position")
            record = self._add("stop all", "control")
            record.finish("held", "stop all: every drone holds its position")
            return record

    def _poll_pending(self) -> None:
        if self._pending is None:
            return
        record, pending = self._pending
        try:
            plan = pending.poll()
        except SkySimError as error:
            self._pending = None
            self._refuse(record, error)
            return
        if plan is not None:
            self._pending = None
            self._apply(record, plan)

    def _apply(self, record: CommandRecord, plan: Plan) -> None:
        record.take_plan(plan)
        s = self.session
        try:
            goals = check_goals(plan.goals, s.n, self.config.geofence, landing=plan.landing)
        except PlanRejected as error:
            self._refuse(record, error)
            return
        if not plan.ordered:
            goals = assigned_goals(s.state.positions, goals)
        self._end_flight("superseded", "superseded by a newer command")
        self._set_goals(goals)
        s.emit("plan_applied", f"{plan.planner}: {record.text}", command=record.text,
               planner=plan.planner, latency_s=plan.latency_s, notes=list(plan.notes),
               warnings=list(plan.warnings))
        record.applied_s, self._flying, self._stopped_since = s.time_s, record, None
        record.finish("flying", f"flying {s.n} drones to the new goals")
        self.log.touch()

    def _refuse(self, record: CommandRecord, error: SkySimError) -> None:
        rejected = isinstance(error, PlanRejected)
        kind = "plan_rejected" if rejected else "plan_failed"
        self.session.emit(kind, str(error), command=record.text, reason=str(error))
        word = "rejected" if rejected else "not flown"
        record.finish("rejected" if rejected else "failed",
                      f"{word}: {error} · holding position", str(error))
        self.log.touch()

    def _after_tick(self) -> None:
        state, sim = self.session.state, self.config.sim
        error = np.linalg.norm(state.positions - self.session.goals, axis=1)
        speeds = np.linalg.norm(state.velocities, axis=1)
        self._stats = _tick_stats(state.positions, speeds, error, sim.goal_tolerance_m)
        if self._flying is not None:
            self._note_traffic(self._flying)
            self._judge_flight(error, float(speeds.max(initial=0.0)))
        recorder = self.session.recorder
        if isinstance(recorder, MemoryRecorder) and recorder.ticks * state.n > \
                MAX_RECORDED_DRONE_TICKS:
            self.session.recorder = MemoryRecorder(dtype=np.float32)
            self.episode += 1

    def _note_traffic(self, record: CommandRecord) -> None:
        """Show the filter's traffic mode among the flying command's notes (one line, the
        latest: "planning routes", then the verdict); plain reactive flight is no news."""
        traffic = self.session.traffic
        if traffic is None or traffic == "reactive":
            return
        line = f"traffic: {traffic}"
        if line not in record.notes:
            record.notes = [n for n in record.notes if not n.startswith("traffic: ")] + [line]
            self.log.touch()

    def _judge_flight(self, error: np.ndarray, moving: float) -> None:
        record, sim, now = self._flying, self.config.sim, self.session.time_s
        assert record is not None and record.applied_s is not None
        if error.max(initial=0.0) <= sim.goal_tolerance_m:
            took = now - record.applied_s
            record.convergence_time_s = took
            self.session.emit("converged", f"converged in {took:.1f} s",
                              convergence_time_s=took)
            self._end_flight("converged", f"converged in {took:.1f} s")
            return
        self._stopped_since = None if moving > STALL_SPEED_MPS else (self._stopped_since or now)
        if self._stopped_since is not None and now - self._stopped_since >= STALL_TIME_S:
            short = int((error > sim.goal_tolerance_m).sum())
            reason = (f"stalled: {short} drone(s) stopped short of their goals "
                      f"(max error {error.max():.2f} m)")
            self.session.emit("stalled", reason, reason=reason)
            self._end_flight("stalled", reason, reason)

    # -- helpers ------------------------------------------------------------------------------
    def _add(self, text: str, source: str) -> CommandRecord:
        return self.log.add(text, source, self.session.time_s)

    def _supersede_pending(self, reason: str, status: str = "superseded") -> None:
        if self._pending is not None:
            record, _ = self._pending
            self._pending = None  # the worker thread is abandoned (a daemon)
            record.finish(status, reason, reason)
            self.log.touch()

    def _end_flight(self, status: str, message: str, reason: str = "") -> None:
        if self._flying is not None:
            self._flying.finish(status, message, reason)
            self._flying = None
            self.log.touch()

    def _set_goals(self, goals: np.ndarray) -> None:
        self.session.goals = goals
        self.goals_version += 1

    def _new_session(self, n: int, positions: np.ndarray | None) -> Session:
        recorder = MemoryRecorder(dtype=np.float32)
        return Session(self.config, n, positions, recorder=recorder)

    @property
    def status(self) -> str:
        """What the swarm is doing in one word: paused, planning, flying or holding."""
        if self.paused:
            return "paused"
        if self._pending is not None:
            return "planning"
        return "flying" if self._flying is not None else "holding"

    @property
    def stats(self) -> dict[str, float | None]:
        """Last tick's d_min_m, speed_max_mps, speed_mean_mps, error_max_m, at_goal."""
        return dict(self._stats)


def _tick_stats(positions: np.ndarray, speeds: np.ndarray, error: np.ndarray,
                tolerance: float) -> dict[str, Any]:
    d_min = (float(cKDTree(positions).query(positions, k=2)[0][:, 1].min())
             if len(positions) > 1 else None)
    return {"d_min_m": d_min, "speed_max_mps": float(speeds.max()),
            "speed_mean_mps": float(speeds.mean()), "error_max_m": float(error.max()),
            "at_goal": int((error <= tolerance).sum())}


def _web_drone_count(n: object) -> int:
    n = check_drone_count(n)
    if n > MAX_WEB_DRONES:
        raise InvalidInput(f"the ground station flies at most {MAX_WEB_DRONES} drones, got {n}")
    return n


def _command_text(text: object) -> str:
    if not isinstance(text, str) or not text.strip():
        raise InvalidInput("the command text is empty; try \"Form a circle of radius 2 m\"")
    if len(text) > MAX_COMMAND_CHARS:
        raise InvalidInput(f"the command is {len(text)} characters; the limit is "
                           f"{MAX_COMMAND_CHARS}")
    return text.strip()
