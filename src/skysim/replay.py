"""``skysim replay``: metrics and figures again from a recording, and re-flying it.

`replay` rebuilds the `Recording` from ``recording.mcap`` and writes the same report a run
writes. `verify` re-flies the run on the kinematic backend from the recorded config, seed
and start positions and compares the trajectories tick by tick:

- mode "commands" (offline planner): the recorded text commands go through the whole
  pipeline again (planner, guard, assignment, filter, backend);
- mode "goals" (any other planner, e.g. an LLM whose answers are not reproducible): the
  recorded goal schedule is flown tick by tick through the filter and backend.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from skysim.control.session import Session
from skysim.telemetry.mcap_reader import RecordedRun, read_run
from skysim.telemetry.metrics import compute_metrics
from skysim.telemetry.recorder import MemoryRecorder, Recording

POSITION_TOLERANCE_M = 1e-9
"""Largest position difference that still counts as the same trajectory, m."""


@dataclass(frozen=True)
class ReplayResult:
    """The run read back, its metrics and the files written (empty without ``out_dir``)."""

    run: RecordedRun
    metrics: dict[str, Any]
    files: list[Path]


@dataclass(frozen=True)
class VerifyResult:
    """Outcome of re-flying a recording.

    mode: "commands" or "goals". ticks: ticks compared. recorded_ticks, reflown_ticks:
    lengths of both trajectories. max_error_m: largest position difference, m.
    """

    ok: bool
    mode: str
    ticks: int
    recorded_ticks: int
    reflown_ticks: int
    max_error_m: float
    message: str


def replay(path: str | Path, out_dir: str | Path | None = None, *, plots: bool = True,
           gif: bool = False) -> ReplayResult:
    """Read ``path`` and compute its metrics; with ``out_dir`` write the run's report."""
    run = read_run(path)
    metrics = compute_metrics(run.recording, run.config.sim, run.config.apf)
    metrics.update({"planner": run.config.planner.name, "filter": run.config.filter,
                    "backend": run.config.backend, "seed": run.config.seed,
                    "replayed_from": str(path), "recording_complete": run.complete})
    files: list[Path] = []
    if out_dir is not None:
        from skysim.telemetry.report import write_report

        title = " → ".join(text for text, _ in run.steps) or " → ".join(run.commands)
        files = write_report(Path(out_dir), run.recording, metrics, plots=plots, gif=gif,
                             title=title)
    return ReplayResult(run, metrics, files)


def verify(run: RecordedRun, tolerance_m: float = POSITION_TOLERANCE_M) -> VerifyResult:
    """Re-fly ``run`` on the kinematic backend and compare positions tick by tick."""
    mode = "commands" if run.config.planner.name == "offline" else "goals"
    reflown = _refly_commands(run) if mode == "commands" else _refly_goals(run)
    recorded = run.recording
    ticks = min(recorded.ticks, reflown.ticks)
    error = (float(np.abs(recorded.positions[:ticks] - reflown.positions[:ticks]).max())
             if ticks else 0.0)
    cut_short = not run.complete or any(e.kind == "interrupted" for e in recorded.events)
    same_length = recorded.ticks == reflown.ticks or (cut_short and ticks == recorded.ticks)
    ok = ticks > 0 and same_length and error <= tolerance_m
    message = (f"{mode}: {ticks} ticks compared ({recorded.ticks} recorded, {reflown.ticks} "
               f"re-flown), max position difference {error:.3g} m")
    if not same_length:
        message += "; the trajectories differ in length"
    return VerifyResult(ok, mode, ticks, recorded.ticks, reflown.ticks, error, message)


def _session(run: RecordedRun) -> tuple[Session, MemoryRecorder]:
    # Kinematic physics; the planner is only asked in "commands" mode, which is offline.
    config = replace(run.config, backend="kinematic",
                     planner=replace(run.config.planner, name="offline"))
    recorder = MemoryRecorder()
    session = Session(config, len(run.names), run.start_positions, recorder=recorder)
    return session, recorder


def _refly_commands(run: RecordedRun) -> Recording:
    session, recorder = _session(run)
    steps = run.steps or [(text, None) for text in run.commands]
    limit = run.recording.ticks if not run.complete else None
    holds = planning_holds(run.recording, session.config.sim.dt)
    for (text, max_time), hold in zip(steps, holds + [0] * len(steps), strict=False):
        session.hold(hold * session.config.sim.dt)
        session.command(text, max_time)
        if limit is not None and recorder.ticks >= limit:
            break
    return recorder.recording()


def planning_holds(recording: Recording, dt: float) -> list[int]:
    """Ticks the swarm held while each recorded command was planned (a realtime run, or
    a loaded machine, ticks while the planner thinks; a re-flight plans at once), from
    each "command" event to the next plan_applied / plan_rejected / plan_failed, or to the
    end of the recording for a command interrupted while it was planned."""
    holds, asked = [], None
    for event in recording.events:
        if event.kind == "command":
            asked = event.time_s
        elif event.kind in ("plan_applied", "plan_rejected", "plan_failed") and asked is not None:
            holds.append(round((event.time_s - asked) / dt))
            asked = None
    if asked is not None and recording.ticks:
        holds.append(round((float(recording.times[-1]) - asked) / dt))
    return holds


def _refly_goals(run: RecordedRun) -> Recording:
    session, recorder = _session(run)
    for goals in run.recording.goals:
        session.goals = np.array(goals)
        session.tick()
    return recorder.recording()
