"""The one stateful shell: a live swarm that takes commands and flies them at 20 Hz.

Each command goes text -> planner -> guard -> assignment -> goals, all off the loop (a
planning thread); every tick
the safety filter turns (state, goals) into bounded velocities and the backend integrates
them. While a plan is pending, or after one fails or is rejected, the swarm holds its last
goals. Time is simulated (as fast as the machine allows) unless ``realtime`` is set or the
backend paces the wall clock (ROS 2): then the loop ticks every period while a command is
being planned, and new goals are swapped in between two ticks.
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass

import numpy as np

from skysim.assignment import assigned_goals
from skysim.backends.base import BACKENDS, Backend
from skysim.config import Config
from skysim.control.tracking import fly_motion, motion_for
from skysim.control.worker import submit_plan
from skysim.errors import InvalidInput, PlanRejected, SkySimError
from skysim.guard import check_goals
from skysim.planners.base import PLANNERS, PlanContext, Planner
from skysim.plugins import load_plugins
from skysim.safety.base import FILTERS, SafetyFilter
from skysim.spawn import check_drone_count, start_positions
from skysim.telemetry.recorder import MemoryRecorder, Recorder
from skysim.types import Event, Plan, SwarmState, as_points

STALL_SPEED_MPS = 0.005
"""Below this every drone counts as stopped (for stall detection), m/s."""
STALL_TIME_S = 3.0
"""A swarm stopped short of its goals this long has stalled (e.g. APF equilibrium), s."""
PLAN_GRACE_S = 0.5
"""In simulated time, planning shorter than this (wall s) is not simulated as hold time."""
HEARTBEAT_WALL_S = 2.0
"""A command still flying after this much wall time reports its progress, s."""
HEARTBEAT_SIM_S = 10.0
"""... and then every this much simulated time, s."""


@dataclass(frozen=True)
class CommandOutcome:
    """What became of one command.

    outcome: "converged", "stalled", "time_limit", "superseded" (flown: a newer command
    arrived while flying), or "rejected", "failed" (held).
    """

    command: str
    outcome: str
    plan: Plan | None
    reason: str
    start_s: float
    end_s: float
    convergence_time_s: float | None = None

    @property
    def flown(self) -> bool:
        """True if the plan's goals were flown."""
        return self.outcome in ("converged", "stalled", "time_limit", "superseded")


def load_components(config: Config, planner: Planner | None = None,
                    backend: Backend | None = None) -> tuple[Planner, SafetyFilter, Backend]:
    """The planner, filter and backend named in ``config``, built from their registries;
    a ``planner`` or ``backend`` given is used as it is (nothing built in its place)."""
    load_plugins()
    return (planner or PLANNERS.create(config.planner.name, config),
            FILTERS.create(config.filter, config),
            backend or BACKENDS.create(config.backend, config))


class Session:
    """A swarm of ``n`` drones under one config; `command` flies one text command."""

    def __init__(self, config: Config, n: int, positions: np.ndarray | None = None, *,
                 recorder: Recorder | None = None, realtime: bool = False,
                 planner: Planner | None = None, backend: Backend | None = None,
                 progress: Callable[[str], None] | None = None,
                 heartbeat: Callable[[str], None] | None = None) -> None:
        self.config = config.validate()
        self.n = check_drone_count(n)
        self.planner, self.safety, self.backend = load_components(config, planner, backend)
        start = (start_positions(self.n, config.sim, config.geofence, config.seed)
                 if positions is None else _start_positions(positions, self.n))
        self._events: list[Event] = []
        if hasattr(self.backend, "on_event"):  # e.g. the ROS 2 odometry watchdog
            self.backend.on_event = self.emit
        self.state: SwarmState = self.backend.reset(start)
        self.goals = self.state.positions.copy()
        self.recorder: Recorder = recorder if recorder is not None else MemoryRecorder()
        self.realtime = realtime
        self.progress = progress or (lambda message: None)
        self.heartbeat = heartbeat or (lambda message: None)
        self.ctx = PlanContext(geofence=config.geofence, r_min=config.apf.r_min,
                               v_max=config.apf.v_max)
        self.outcomes: list[CommandOutcome] = []
        self._traffic: str | None = None
        self._next_deadline = time.perf_counter()
        self.interrupted: Callable[[], bool] = lambda: False
        """Polled every tick while a command flies: True ends it as "superseded" (the ROS 2
        bridge sets it to "a newer command is waiting")."""

    @property
    def time_s(self) -> float:
        """Simulated time, s."""
        return self.state.time_s

    def emit(self, kind: str, message: str = "", **data: object) -> Event:
        """Queue an event; it is recorded with the next tick."""
        event = Event(self.time_s, kind, message, dict(data))
        self._events.append(event)
        return event

    def tick(self) -> None:
        """One control period: filter, step the backend, record."""
        dt = self.config.sim.dt
        began = time.perf_counter()
        result = self.safety.filter(self.state, self.goals, dt)
        filter_ms = (time.perf_counter() - began) * 1e3
        self._note_traffic(result.info.get("routes"))
        self.state = self.backend.step(result.velocities, dt)
        events, self._events = self._events, []
        self.recorder.record(self.time_s, self.state, self.goals, result.velocities, events,
                             active=result.active, filter_ms=filter_ms)
        if self.realtime:
            self._sleep_to_next_tick(dt)

    @property
    def traffic(self) -> str | None:
        """The filter's latest traffic mode (``info["routes"]``: the CBF's lattice routes),
        None for filters without one."""
        return self._traffic

    def _note_traffic(self, note: object) -> None:
        """Log (event "traffic") and show each new traffic mode of the filter (the CBF's
        lattice routes: planning, the verdict, an abandoned plan); plain reactive flight,
        the only mode of small swarms, is not news."""
        if not isinstance(note, str) or note == self._traffic:
            return
        self._traffic = note
        if note != "reactive":
            self.emit("traffic", note, mode=note)
            self.heartbeat(f"  traffic: {note}")

    def hold(self, seconds: float) -> None:
        """Fly the current goals for ``seconds`` of simulated time."""
        for _ in range(round(seconds * self.config.sim.rate_hz)):
            self.tick()

    def command(self, text: str, max_time_s: float | None = None) -> CommandOutcome:
        """Plan ``text``, guard and assign it, fly it until converged, stalled or timed out;
        a moving formation (`skysim.control.tracking`) first flies its motion from the
        formation held now, then settles on where the motion ends."""
        start = self.time_s
        self.emit("command", text, command=text)
        try:
            plan, goals = self._await_plan(text)
            motion = motion_for(self, plan)  # a moving formation: None for a static plan
        except SkySimError as error:
            kind = "plan_rejected" if isinstance(error, PlanRejected) else "plan_failed"
            outcome = "rejected" if kind == "plan_rejected" else "failed"
            plan = getattr(error, "plan", None)
            self.emit(kind, str(error), command=text, reason=str(error))
            self.tick()  # the hold is recorded, so the log shows the refusal
            return self._finish(CommandOutcome(text, outcome, plan, str(error), start,
                                               self.time_s))
        base, self.goals = self.goals, goals
        self.emit("plan_applied", f"{plan.planner}: {text}", command=text,
                  planner=plan.planner, latency_s=plan.latency_s,
                  notes=list(plan.notes), warnings=list(plan.warnings))
        if motion is not None and not fly_motion(self, motion, base):
            return self._finish(CommandOutcome(text, "superseded", plan, "superseded by a "
                                               "newer command", start, self.time_s))
        limit = self.config.sim.max_time_s if max_time_s is None else max_time_s
        return self._finish(self._fly(text, plan, start, limit))

    def run_script(self, steps: Iterable[tuple[str, float | None]]) -> list[CommandOutcome]:
        """Run (command, time limit) steps one after another."""
        return [self.command(text, limit) for text, limit in steps]

    @property
    def paced(self) -> bool:
        """True when ticks follow the wall clock (``realtime``, or a backend such as ROS 2
        that waits out each period): then the loop never waits on a plan."""
        return self.realtime or bool(getattr(self.backend, "wall_paced", False))

    def prepare_goals(self, plan: Plan) -> np.ndarray:
        """``plan``'s goals ready to fly: through the guard, then assigned to the drones
        where they are now, (N, 3) m in drone order. Raises `PlanRejected`. Thread-safe (it
        reads one state snapshot), so it runs in the planning thread."""
        goals = check_goals(plan.goals, self.n, self.config.geofence, landing=plan.landing)
        return goals if plan.ordered else assigned_goals(self.state.positions, goals)

    def _await_plan(self, text: str) -> tuple[Plan, np.ndarray]:
        pending = submit_plan(self.planner, text, self.state, self.ctx,
                              self.config.planner.timeout_s, prepare=self.prepare_goals)
        if self.paced:  # the wall clock rules: fly the last goals every tick meanwhile
            while (plan := pending.poll()) is None:
                self.tick()
        else:
            # In simulated time a plan ready within the grace window costs no tick, so runs
            # are deterministic even on a loaded machine; a slower planner is paced to the
            # wall clock, its latency showing up as simulated hold time.
            pending.wait(PLAN_GRACE_S)
            while (plan := pending.poll()) is None:
                if not pending.wait(self.config.sim.dt):
                    self.tick()
        assert pending.goals is not None  # a finished plan was prepared
        return plan, pending.goals

    def _fly(self, text: str, plan: Plan, start: float, limit: float) -> CommandOutcome:
        sim = self.config.sim
        applied, began = self.time_s, time.perf_counter()
        stopped_since: float | None = None
        every = round(HEARTBEAT_SIM_S * sim.rate_hz)
        for count in itertools.count(1):
            if self.time_s - applied >= limit:
                break
            if self.interrupted():
                reason = "superseded by a newer command"
                self.emit("superseded", reason, reason=reason)
                return CommandOutcome(text, "superseded", plan, reason, start, self.time_s)
            self.tick()
            error = np.linalg.norm(self.state.positions - self.goals, axis=1)
            if count % every == 0 and time.perf_counter() - began > HEARTBEAT_WALL_S:
                self.heartbeat(f"  t = {self.time_s - applied:.0f} s: "
                               f"{int((error <= sim.goal_tolerance_m).sum())}/{self.n} drones "
                               f"at their goals, max error {error.max():.2f} m")
            if error.max(initial=0.0) <= sim.goal_tolerance_m:
                took = self.time_s - applied
                self.emit("converged", f"converged in {took:.1f} s", convergence_time_s=took)
                self.hold(sim.settle_time_s)
                return CommandOutcome(text, "converged", plan, "", start, self.time_s, took)
            moving = np.linalg.norm(self.state.velocities, axis=1).max(initial=0.0)
            stopped_since = None if moving > STALL_SPEED_MPS else (stopped_since or self.time_s)
            if stopped_since is not None and self.time_s - stopped_since >= STALL_TIME_S:
                reason = (f"stalled: {int((error > sim.goal_tolerance_m).sum())} drone(s) "
                          f"stopped short of their goals (max error {error.max():.2f} m)")
                self.emit("stalled", reason, reason=reason)
                return CommandOutcome(text, "stalled", plan, reason, start, self.time_s)
        reason = f"time limit {limit:g} s reached before convergence"
        self.emit("time_limit", reason, reason=reason)
        self.tick()
        return CommandOutcome(text, "time_limit", plan, reason, start, self.time_s)

    def _finish(self, outcome: CommandOutcome) -> CommandOutcome:
        self.outcomes.append(outcome)
        self.progress(describe_outcome(outcome))
        return outcome

    def _sleep_to_next_tick(self, dt: float) -> None:
        self._next_deadline = max(self._next_deadline + dt, time.perf_counter() - dt)
        delay = self._next_deadline - time.perf_counter()
        if delay > 0:
            time.sleep(delay)


def describe_outcome(outcome: CommandOutcome) -> str:
    """One line for a user: what was planned and what happened."""
    if not outcome.flown:
        verb = "rejected" if outcome.outcome == "rejected" else "not flown"
        return f"{verb}: {outcome.reason} · holding position"
    plan = outcome.plan
    assert plan is not None  # flown outcomes always carry their plan
    head = f"planned {plan.n} goals in {_duration(plan.latency_s)} ({plan.planner})"
    if outcome.outcome == "converged":
        return f"{head} · converged in {outcome.convergence_time_s:.1f} s"
    return f"{head} · {outcome.reason}"


def _duration(seconds: float) -> str:
    return f"{seconds * 1e3:.1f} ms" if seconds < 1 else f"{seconds:.1f} s"


def _start_positions(positions: np.ndarray, n: int) -> np.ndarray:
    try:
        points = as_points(positions)
    except ValueError as error:
        raise InvalidInput(f"start positions: {error}") from None
    if len(points) != n:
        raise InvalidInput(f"start positions hold {len(points)} drones but the swarm has {n}")
    if not np.isfinite(points).all():
        raise InvalidInput("start positions contain non-finite numbers")
    return points.copy()
