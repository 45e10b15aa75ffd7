"""Flying a planned show in simulation, with the safety filter as the runtime safety net.

The show is flown through the ordinary `skysim.control.session.Session` (the configured
filter and backend at the configured rate). Every tick k the session's goals are set to a
*lead goal* g = p_ref(t_k) + v_ff / Kp, with v_ff = (p_ref(t_k+1) - p_ref(t_k)) / dt the
reference's velocity over the tick; every SkySim filter's nominal command is the attraction
Kp (g - p), so the nominal becomes

    u_nominal = v_ff + Kp (p_ref(t_k) - p)          (feed-forward + feedback)

and no filter or session code changes. A single-integrator (kinematic) swarm on a show
planned within v_max then tracks its reference exactly, so every difference between the
filter's command and u_nominal is the filter intervening: `InterventionMeter` counts the
drone-ticks where it exceeds `INTERVENTION_MPS` and the largest one. A validated show
should need none.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from skysim.control.session import Session
from skysim.control.tracking import lead_goals
from skysim.planners.offline import OfflinePlanner
from skysim.run import RunRecorder, run_settings
from skysim.scenario import Step
from skysim.show.planning import ShowPlan
from skysim.telemetry.recorder import MultiRecorder, Recording
from skysim.types import Event, SwarmState

INTERVENTION_MPS = 0.01
"""A command differing from the nominal by more than this is an intervention, m/s."""
SETTLE_S = 1.0
"""Flown after the show's end with the last formation as the goals, s."""
CHUNK_DRONE_TICKS = 500_000
"""Reference samples computed at once (ticks x drones)."""


class InterventionMeter:
    """A `Recorder` measuring the filter's interventions and the tracking error.

    kp: 1/s, the attraction gain (nominal = Kp (goal - p) at the positions the filter saw).
    ``reference`` (N, 3) m is set by the loop before each tick: where the drones should be
    after it; the error is |p - reference| after the tick.
    """

    def __init__(self, start: np.ndarray, kp: float) -> None:
        self.kp = kp
        self.previous = np.array(start, dtype=np.float64)
        self.reference: np.ndarray | None = None
        self.ticks = self.drone_ticks = self.intervened = 0
        self.max_deviation = self.sum_deviation = 0.0
        self.errors: list[np.ndarray] = []

    def record(self, t: float, state: SwarmState, goals: np.ndarray, cmds: np.ndarray,
               events: Sequence[Event] = (), active: np.ndarray | None = None,
               filter_ms: float = float("nan")) -> None:
        """Take one tick (shapes as `skysim.telemetry.recorder.Recorder.record`)."""
        deviation = np.linalg.norm(cmds - self.kp * (goals - self.previous), axis=1)
        self.ticks += 1
        self.drone_ticks += len(deviation)
        self.intervened += int((deviation > INTERVENTION_MPS).sum())
        self.max_deviation = max(self.max_deviation, float(deviation.max(initial=0.0)))
        self.sum_deviation += float(deviation.sum())
        if self.reference is not None:
            error = np.linalg.norm(state.positions - self.reference, axis=1)
            self.errors.append(np.array([error.mean(), error.max()]))
        self.previous = state.positions.copy()

    def summary(self) -> dict[str, Any]:
        """JSON-able: intervention_fraction (of drone-ticks), intervened_drone_ticks,
        max/mean deviation m/s, threshold, tracking_error_m {mean, max}."""
        errors = np.array(self.errors) if self.errors else np.zeros((1, 2))
        return {"intervention_threshold_mps": INTERVENTION_MPS,
                "intervention_fraction": self.intervened / max(1, self.drone_ticks),
                "intervened_drone_ticks": self.intervened, "drone_ticks": self.drone_ticks,
                "max_deviation_mps": self.max_deviation,
                "mean_deviation_mps": self.sum_deviation / max(1, self.drone_ticks),
                "tracking_error_m": {"mean": float(errors[:, 0].mean()),
                                     "max": float(errors[:, 1].max())}}


@dataclass(frozen=True)
class Flight:
    """A flown show: the run's metrics (``metrics["show_flight"]``: `InterventionMeter`),
    its recording and the files written."""

    metrics: dict[str, Any]
    recording: Recording
    files: list[Path]


def fly_show(plan: ShowPlan, out_dir: str | Path | None = None, *,
             backend: str | None = None, safety_filter: str | None = None,
             plots: bool = True, gif: bool = True,
             progress: Callable[[str], None] | None = None) -> Flight:
    """Fly ``plan`` (see the module docstring); with ``out_dir`` also write what `skysim run
    --out` writes there (metrics.json, trajectory.csv, events.json, figures, flight.gif,
    recording.mcap). backend, safety_filter: names overriding the plan's config."""
    config = replace(plan.config, backend=backend or plan.config.backend,
                     filter=safety_filter or plan.config.filter)
    recorder = RunRecorder(config.sim, config.apf)
    meter = InterventionMeter(plan.start, config.apf.kp)
    steps = [Step(scene.command) for scene in plan.scenes]
    mcap_files: list[Path] = []
    # the flight never plans: the offline planner stands in, so an LLM planner named in
    # the config (used to plan the scenes) is not built again without need
    session = Session(config, plan.n, plan.start, recorder=MultiRecorder(recorder, meter),
                      planner=OfflinePlanner())
    if out_dir is not None:
        from skysim.telemetry.run_recording import RunRecording

        with RunRecording(Path(out_dir) / "recording.mcap", steps) as mcap:
            session.recorder = MultiRecorder(recorder, meter, mcap.attach(session))
            _fly(session, plan, meter, progress)
        mcap_files = mcap.files
    else:
        _fly(session, plan, meter, progress)
    metrics = recorder.metrics()
    metrics.update(run_settings(config, session))
    metrics["show_flight"] = meter.summary()
    recording = recorder.recording()
    files: list[Path] = []
    if out_dir is not None:
        from skysim.telemetry.report import write_report

        files = write_report(Path(out_dir), recording, metrics, plots=plots, gif=gif,
                             title=plan.spec.name) + mcap_files
    return Flight(metrics, recording, files)


def _fly(session: Session, plan: ShowPlan, meter: InterventionMeter,
         progress: Callable[[str], None] | None) -> None:
    """Tick through the timeline with lead goals, then settle on the last formation."""
    dt, kp = session.config.sim.dt, session.config.apf.kp
    ticks = int(np.ceil(plan.timeline.duration_s / dt))
    scene_ticks = {int(round(scene.start_s / dt)): scene for scene in plan.scenes}
    chunk = max(1, CHUNK_DRONE_TICKS // plan.n)
    for first in range(0, ticks, chunk):
        count = min(chunk, ticks - first)
        reference = plan.timeline.sample((first + np.arange(count + 1)) * dt)[0]
        goals = lead_goals(reference, dt, kp)
        for k in range(count):
            scene = scene_ticks.get(first + k)
            if scene is not None:
                _announce(session, scene.index, scene.command, progress)
            session.goals = goals[k]
            meter.reference = reference[k + 1]
            session.tick()
    session.goals = plan.timeline.sample(np.array([plan.timeline.duration_s]))[0][0]
    meter.reference = session.goals
    session.hold(SETTLE_S)


def _announce(session: Session, index: int, command: str,
              progress: Callable[[str], None] | None) -> None:
    session.emit("command", command, command=command, scene=index)
    session.emit("plan_applied", f"show scene {index}: {command}", command=command,
                 planner="show", scene=index)
    if progress is not None:
        progress(f"  scene {index} at t = {session.time_s:.1f} s: {command}")
