"""The live session behind the ground station: one `Session` ticking at 20 Hz in real time.

A thin shell over the core: each step polls the pending plan (`control.worker`), ticks the
`Session` (filter -> backend -> recorder) and judges the flying command the way
`Session.command` does (converged within the goal tolerance, stalled, ...). Commands never
block the loop: while a plan is pending the swarm keeps flying its last goals; a plan that
fails or is rejected leaves them in force. A command of several steps flies them in order,
each re-planned from the current state when the one before it ends (`skysim.web.steps`); a
local model's plan waits for a person's yes (`skysim.web.confirm`). Every public method
takes the one lock, so the web handlers (any thread) and the loop thread see a consistent
swarm.
"""

from __future__ import annotations

import threading
import time

import numpy as np

from skysim.config import Config
from skysim.control.session import Session
from skysim.control.tracking import MotionPlayer
from skysim.control.worker import PendingPlan, submit_plan, submit_prepared
from skysim.errors import PlanRejected, SkySimError
from skysim.planners.base import Planner
from skysim.planners.timed import motion_of
from skysim.telemetry.recorder import MemoryRecorder
from skysim.types import Plan
from skysim.web.confirm import CONFIRM_TIMEOUT_S, AwaitingConfirmation, ConfirmationGate, Parked
from skysim.web.flight import Flight, tick_stats
from skysim.web.health import LoopHealth
from skysim.web.history import CommandLog, CommandRecord
from skysim.web.limits import command_text, web_drone_count
from skysim.web.pattern import pattern_plan
from skysim.web.show_player import ShowPlayer
from skysim.web.steps import StepRun, first_step

MAX_RECORDED_DRONE_TICKS = 4_000_000
"""A recording episode rolls over past this many drone-ticks (~200 MB at float32)."""


class LiveSession:
    """A swarm that flies in real time while commands, drawings and settings come in."""

    def __init__(self, config: Config, n: int = 10, *, positions: np.ndarray | None = None,
                 time_scale: float = 1.0, planner: Planner | None = None) -> None:
        self.config = config.validate()
        self.time_scale = float(time_scale)
        self.paused = False
        self.log = CommandLog()
        self.episode = 0
        self.goals_version = 0
        self.lock = threading.RLock()
        self.gate = ConfirmationGate()
        self.confirm_timeout_s = CONFIRM_TIMEOUT_S
        self._pending: tuple[CommandRecord, PendingPlan] | None = None
        self._flying: Flight | None = None
        self._motion: MotionPlayer | None = None
        self.show: ShowPlayer | None = None
        self._stats: dict[str, float | None] = {}
        self._thread: threading.Thread | None = None
        self._stop = threading.Event()
        self.health = LoopHealth()
        self.session = self._new_session(web_drone_count(n), positions, planner)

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
            self._poll_step()
            if self.gate.parked is not None and self.gate.parked.expired():
                self._cancel(f"cancelled: not confirmed within {self.confirm_timeout_s:g} s")
            if self.paused:
                return
            self._play_motion()
            self._play_show()
            self.session.tick()
            self._after_tick()

    def _run(self) -> None:
        deadline = time.perf_counter()
        while not self._stop.is_set():
            self._guarded_step()
            period = self.config.sim.dt / max(self.time_scale, 1e-3)
            deadline = max(deadline + period, time.perf_counter() - period)
            self._stop.wait(max(0.0, deadline - time.perf_counter()))

    def _guarded_step(self) -> None:
        """`step`, surviving its failure: the error is logged (event "tick_failed", once per
        distinct error), the swarm holds where it is, the loop goes on, `health` says so."""
        try:
            self.step()
        except Exception as error:  # the loop must outlive any bug below it
            with self.lock:
                self.health.failed(f"{type(error).__name__}: {error}", self.session)
                self._end_flight("failed", f"not flown: tick failed ({error}) · holding")
                self._set_goals(self.session.state.positions.copy())
        else:
            self.health.ticked()

    # -- commands ---------------------------------------------------------------------------
    def command(self, text: str, source: str = "text") -> CommandRecord:
        """Plan ``text`` (typed, or ``source`` "voice": a transcript the person sent) off
        the loop; the record reports what becomes of it."""
        text = command_text(text)
        with self.lock:
            record = self._add(text, source)
            self.session.emit("command", text, command=text)
            self._supersede_pending("a newer command was sent")
            self.stop_show("stopped: a newer command was sent")
            s = self.session
            self._pending = (record, submit_plan(self.gate.wrap(s.planner), text, s.state,
                                                 s.ctx, self.config.planner.timeout_s,
                                                 prepare=self._prepare))
            return record

    def confirm(self, command_id: int, fly: bool) -> CommandRecord:
        """Fly (``fly``) or cancel the plan of command ``command_id`` awaiting confirmation."""
        with self.lock:
            parked = self.gate.take(command_id)
            if fly:
                self.session.emit("confirmed", f"confirmed: {parked.record.text}",
                                  command=parked.record.text, planner=parked.plan.planner)
                self._supersede_pending("a plan was confirmed")
                parked.record.finish("planning", "confirmed: assigning the drones to the goals")
                self._pending = (parked.record, self._prepared(parked.plan))
                self.log.touch()
            else:
                self._cancel(f"cancelled: {parked.plan.planner}'s plan was not confirmed",
                             parked=parked)
            return parked.record

    def pattern(self, points: object) -> CommandRecord:
        """Fly a drawn pattern (K, 3) m through the guard and the assignment."""
        with self.lock:
            plan = pattern_plan(points, self.session.n, self.config.apf.r_min)
            record = self._add(plan.command, "canvas")
            self.session.emit("command", plan.command, command=plan.command)
            self._supersede_pending("a drawn pattern was sent")
            self.stop_show("stopped: a drawn pattern was sent")
            self._pending = (record, self._prepared(plan))
            return record

    def stop_all(self) -> CommandRecord:
        """Hold everyone where they are now, dropping any pending plan."""
        with self.lock:
            self._supersede_pending("stopped: stop all", status="stopped")
            self.stop_show("stopped: stop all")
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
        except AwaitingConfirmation as waiting:
            self._pending = None
            plan = self.gate.park(record, waiting.plan, self.confirm_timeout_s).plan
            self.session.emit("awaiting_confirmation", f"{plan.planner}: {record.text}",
                              command=record.text, planner=plan.planner,
                              read_back=record.read_back)
            self.log.touch()
            return
        except SkySimError as error:
            self._pending = None
            self._refuse(record, error)
            return
        if plan is not None:
            self._pending = None
            assert pending.goals is not None  # a finished plan was prepared
            self._apply(record, plan, pending.goals)

    def _apply(self, record: CommandRecord, plan: Plan, goals: np.ndarray) -> None:
        """Fly ``plan`` (its first step, if several) to ``goals`` (N, 3) m, prepared."""
        record.take_plan(plan)
        several = len(plan.steps) > 1
        first = first_step(plan)
        self._end_flight("superseded", "superseded by a newer command")
        s = self.session
        self._fly(record, first, goals)
        record.applied_s = s.time_s
        steps = StepRun.begin(record, plan, s.planner, self.config.sim.max_time_s,
                              s.time_s) if several else None
        self._flying = Flight(record, s.time_s, steps)
        record.finish("flying", steps.label() if steps is not None
                      else f"flying {s.n} drones to the new goals")
        self.log.touch()

    def _prepare(self, plan: Plan) -> np.ndarray:
        """In the planning thread: the goals (N, 3) m of ``plan``'s first step (of the plan
        itself if it has one step) through the guard and the assignment."""
        return self.session.prepare_goals(first_step(plan))

    def _prepared(self, plan: Plan) -> PendingPlan:
        """``plan``, in hand already, prepared off the loop (guard and assignment)."""
        return submit_prepared(plan, self._prepare, self.config.planner.timeout_s)

    def _fly(self, record: CommandRecord, plan: Plan, goals: np.ndarray) -> None:
        """Make ``goals`` (N, 3) m current and log "plan_applied" (one segment per step); a
        moving formation plays from the goals held now (`MotionPlayer`), then ends there."""
        motion = motion_of(plan.spec)
        self._motion = None if motion is None else MotionPlayer(
            self.session.goals, motion, self.config.sim.dt, self.config.apf.kp)
        self._set_goals(goals if self._motion is None else self.session.goals.copy())
        self.session.emit("plan_applied", f"{plan.planner}: {plan.command}",
                          command=plan.command, planner=plan.planner,
                          latency_s=plan.latency_s, notes=list(plan.notes),
                          warnings=list(plan.warnings), of=record.text)

    def _cancel(self, message: str, status: str = "cancelled",
                parked: Parked | None = None) -> None:
        """Drop the plan awaiting confirmation (``parked``, else the gate's, if any):
        nothing of it is flown."""
        parked = parked or self.gate.drop()
        if parked is not None:
            parked.cancel(message, status)
            self.session.emit("plan_failed", message, command=parked.record.text,
                              reason=message)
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
        self._stats = tick_stats(state.positions, speeds, error, sim.goal_tolerance_m)
        flight = self._flying
        if flight is not None:
            if flight.note_traffic(self.session.traffic):
                self.log.touch()
            if not flight.replanning and self._motion is None:
                self._judge_flight(flight, error, float(speeds.max(initial=0.0)))
        recorder = self.session.recorder
        if isinstance(recorder, MemoryRecorder) and recorder.ticks * state.n > \
                MAX_RECORDED_DRONE_TICKS:
            self.session.recorder = MemoryRecorder(dtype=np.float32)
            self.episode += 1

    def _judge_flight(self, flight: Flight, error: np.ndarray, moving: float) -> None:
        """Once the current goals are done with, the next step starts or the command ends.

        error: (N,) m, each drone's distance to its goal; moving: fastest speed, m/s.
        """
        s = self.session
        verdict = flight.verdict(error, moving, s.time_s, self.config.sim, s.emit)
        if verdict is None:
            return
        if flight.more_steps and flight.steps is not None:
            flight.steps.advance(flight.record, verdict[0], s.state, s.ctx,
                                 self.config.planner.timeout_s, self.session.prepare_goals)
            self.log.touch()
        else:
            self._end_flight(*flight.final(verdict, s.time_s))

    def _poll_step(self) -> None:
        """Fly the next step's goals once re-planned; a failed re-plan ends the command."""
        flight = self._flying
        if flight is None or flight.steps is None or flight.steps.pending is None:
            return
        steps = flight.steps
        try:
            plan = steps.pending.poll()
            if plan is None:
                return
            goals = steps.pending.goals
            assert goals is not None  # a finished plan was prepared
        except SkySimError as error:
            status, message, reason = steps.failed(flight.record, error)
            kind = "plan_rejected" if status == "rejected" else "plan_failed"
            self.session.emit(kind, reason, command=steps.text, reason=reason)
            self._end_flight(status, message, reason)
            return
        steps.started(flight.record, plan, self.session.time_s)
        flight.stopped_since = None
        self._fly(flight.record, plan, goals)
        self.log.touch()

    # -- helpers ------------------------------------------------------------------------------
    def _add(self, text: str, source: str) -> CommandRecord:
        return self.log.add(text, source, self.session.time_s)

    def _supersede_pending(self, reason: str, status: str = "superseded") -> None:
        self._cancel(reason, status)
        if self._pending is not None:
            record, _ = self._pending
            self._pending = None  # the worker thread is abandoned (a daemon)
            record.finish(status, reason, reason)
            self.log.touch()

    def _end_flight(self, status: str, message: str, reason: str = "") -> None:
        if self._flying is not None:
            record, self._flying = self._flying.record, None
            record.end_steps(status)
            record.finish(status, message, reason)
            self.log.touch()

    def _play_motion(self) -> None:
        """While a moving formation plays, its goals for this tick (the end once done)."""
        if self._motion is not None:
            self.session.goals = self._motion.next_goals()
            if self._motion.done:
                self._set_goals(self._motion.end)
                self._motion = None

    def _play_show(self) -> None:
        """While a show plays (`ShowPlayer`), its goals for this tick."""
        if self.show is not None and self.show.active:
            s, sim = self.session, self.config.sim
            goals = self.show.goals(s.state.positions, sim.goal_tolerance_m, sim.dt,
                                    self.config.apf.kp, s.time_s, s.emit)
            if goals is not None:
                s.goals = goals
            if not self.show.active:
                self.goals_version += 1

    def stop_show(self, reason: str) -> None:
        """End the show (a playing one holds the swarm at its reference now); Play can
        start it again."""
        if self.show is not None:
            held = self.show.stop(reason, self.session.emit)
            if held is not None:
                self._set_goals(held)

    def _set_goals(self, goals: np.ndarray) -> None:
        self.session.goals = goals
        self.goals_version += 1

    def _new_session(self, n: int, positions: np.ndarray | None,
                     planner: Planner | None = None) -> Session:
        """A new `Session` (episode); it keeps the current planner unless given one."""
        self._motion = None  # a moving formation of the old episode plays no more
        recorder = MemoryRecorder(dtype=np.float32)
        current = getattr(self, "session", None)
        planner = planner or (current.planner if current is not None else None)
        return Session(self.config, n, positions, recorder=recorder, planner=planner)

    @property
    def status(self) -> str:
        """What the swarm is doing in one word: paused, show (a show plays), planning,
        confirming (a plan awaits a person's yes), flying or holding."""
        if self.paused:
            return "paused"
        if self.show is not None and self.show.active:
            return "show"
        if self._pending is not None:
            return "planning"
        if self.gate.parked is not None:
            return "confirming"
        return "flying" if self._flying is not None else "holding"

    @property
    def stats(self) -> dict[str, float | None]:
        """Last tick's d_min_m, speed_max_mps, speed_mean_mps, error_max_m, at_goal."""
        return dict(self._stats)

