"""Fly commands on a fresh swarm and write the run directory (metrics, CSV, plots).

Memory is bounded: a run keeps every tick in memory up to `MEMORY_DRONE_TICKS` drone-ticks
(ticks x N); a longer run keeps a copy thinned in time for trajectory.csv and the figures
and measures its metrics as it flies (`RunRecorder`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from skysim.config import ApfParams, Config, SimParams
from skysim.control.session import CommandOutcome, Session
from skysim.scenario import Step
from skysim.telemetry.metrics import MetricsAccumulator, compute_metrics
from skysim.telemetry.recorder import MultiRecorder, Recorder, Recording
from skysim.telemetry.thinning import ThinningRecorder
from skysim.types import Event, SwarmState

MEMORY_DRONE_TICKS = 2_000_000
"""Beyond this many drone-ticks (~190 MB: 10^4 ticks at N = 200) a run is thinned."""


@dataclass(frozen=True)
class RunResult:
    """Everything a finished run produced."""

    outcomes: list[CommandOutcome]
    metrics: dict[str, Any]
    recording: Recording
    files: list[Path] = field(default_factory=list)
    planner_requests: list[dict[str, Any]] = field(default_factory=list)
    """One row per LLM request (empty for the offline planner); see planners/llm/log.py."""


class RunRecorder:
    """What a run keeps in memory: every tick up to ``max_drone_ticks`` (ticks x N), and
    then a bounded copy thinned in time (`ThinningRecorder`) plus metrics measured as it
    flies (`MetricsAccumulator`, from the first tick on).

    ``recording()`` is the whole run while ``thinned`` is False, else every
    ``stride``-th tick and the last; ``metrics()`` is `compute_metrics` of the whole run
    either way (beyond the limit the intervention p50/p99 come from a histogram, within
    0.01 %, and a "memory" entry says what the recording kept). Memory: at most
    ~97 B x max_drone_ticks for the copy, plus 41 B per tick (any N) for the metrics.
    """

    def __init__(self, sim: SimParams | None = None, apf: ApfParams | None = None,
                 max_drone_ticks: int = MEMORY_DRONE_TICKS) -> None:
        self.sim, self.apf = sim or SimParams(), apf or ApfParams()
        self.max_drone_ticks = max_drone_ticks
        self.copy = ThinningRecorder(max_drone_ticks=max_drone_ticks)
        self.accumulator: MetricsAccumulator | None = None

    @property
    def thinned(self) -> bool:
        """True once ticks were dropped from the copy (metrics are the streamed ones)."""
        return self.copy.stride > 1

    @property
    def stride(self) -> int:
        """The copy keeps every stride-th tick (and the last)."""
        return self.copy.stride

    def record(self, t: float, state: SwarmState, goals: np.ndarray, cmds: np.ndarray,
               events: Sequence[Event] = (), active: np.ndarray | None = None,
               filter_ms: float = math.nan) -> None:
        """Keep the tick (shapes as in `Recorder.record`); on the first one that would thin
        the copy, measure the whole copy first and every later tick as it comes."""
        if self.accumulator is None and self.copy.full:
            self.accumulator = MetricsAccumulator(self.sim, self.apf, exact_values=0)
            self.accumulator.add(self.copy.recording())
        if self.accumulator is not None:
            self.accumulator.record(t, state, goals, cmds, events, active, filter_ms)
        self.copy.record(t, state, goals, cmds, events, active, filter_ms)

    def recording(self) -> Recording:
        """The whole run, or its thinned copy (see ``thinned``)."""
        return self.copy.recording()

    def metrics(self) -> dict[str, Any]:
        """`compute_metrics` of every tick recorded (keys there; "memory" if thinned)."""
        if self.accumulator is None:
            return compute_metrics(self.copy.recording(), self.sim, self.apf)
        metrics = self.accumulator.metrics()
        if self.thinned:
            metrics["memory"] = {"max_drone_ticks": self.max_drone_ticks,
                                 "recording_stride_ticks": self.stride,
                                 "recording_ticks": self.copy.recording().ticks}
        return metrics


def fly(config: Config, n: int, steps: Sequence[Step], *, positions: np.ndarray | None = None,
        realtime: bool = False, progress: Callable[[str], None] | None = None,
        heartbeat: Callable[[str], None] | None = None,
        attach: Callable[[Session], Recorder] | None = None,
        max_drone_ticks: int = MEMORY_DRONE_TICKS) -> RunResult:
    """Fly ``steps`` on ``n`` drones and compute the run's metrics (nothing written).

    progress gets one line per finished command; heartbeat a line now and then while a
    long command flies; attach(session), if given, returns a further recorder fed every
    tick (e.g. MCAP); beyond max_drone_ticks (ticks x N) the result's recording is thinned
    in time (see `RunRecorder`).
    """
    recorder = RunRecorder(config.sim, config.apf, max_drone_ticks)
    session = Session(config, n, positions, recorder=recorder, realtime=realtime,
                      progress=progress, heartbeat=heartbeat)
    if attach is not None:
        session.recorder = MultiRecorder(recorder, attach(session))
    try:
        session.run_script((step.command, step.max_time_s) for step in steps)
    except KeyboardInterrupt:
        session.emit("interrupted", "stopped by the user")
        session.tick()
    recording = recorder.recording()
    metrics = recorder.metrics()
    metrics.update(run_settings(config, session))
    requests = list(getattr(session.planner, "request_log", None) or [])
    return RunResult(session.outcomes, metrics, recording, planner_requests=requests)


def run_settings(config: Config, session: Session) -> dict[str, Any]:
    """The settings a reader needs beside the numbers in metrics.json."""
    return {
        "planner": config.planner.name,
        "filter": config.filter,
        "backend": config.backend,
        "seed": config.seed,
        "apf": {"kp": config.apf.kp, "krep": config.apf.krep, "r_min": config.apf.r_min,
                "v_max": config.apf.v_max, "clamp_attraction": config.apf.clamp_attraction},
        "outcomes": [{"command": o.command, "outcome": o.outcome, "reason": o.reason,
                      "notes": list(o.plan.notes) if o.plan else [],
                      "warnings": list(o.plan.warnings) if o.plan else []}
                     for o in session.outcomes],
        **backend_diagnostics(session.backend),
    }


def backend_diagnostics(backend: object) -> dict[str, Any]:
    """What a backend reports about itself (e.g. quadrotor: its settings and the engine's
    contact counts as ``contacts``); {} for backends without ``diagnostics()``."""
    diagnostics = getattr(backend, "diagnostics", None)
    return diagnostics() if callable(diagnostics) else {}


def fly_and_report(config: Config, n: int, steps: Sequence[Step], out_dir: str | Path, *,
                   positions: np.ndarray | None = None, realtime: bool = False,
                   plots: bool = True, gif: bool = True, title: str | None = None,
                   progress: Callable[[str], None] | None = None,
                   heartbeat: Callable[[str], None] | None = None,
                   max_drone_ticks: int = MEMORY_DRONE_TICKS) -> RunResult:
    """`fly` while recording recording.mcap, then write metrics.json, trajectory.csv,
    events.json, the figures and (LLM planners) planner_log.csv into ``out_dir``. The
    MCAP file holds every tick; beyond max_drone_ticks trajectory.csv and the figures are
    drawn from the thinned copy (metrics.json "memory" says so)."""
    from skysim.telemetry.report import write_report
    from skysim.telemetry.run_recording import RunRecording

    with RunRecording(Path(out_dir) / "recording.mcap", steps) as mcap:
        result = fly(config, n, steps, positions=positions, realtime=realtime,
                     progress=progress, heartbeat=heartbeat, attach=mcap.attach,
                     max_drone_ticks=max_drone_ticks)
    if title is None:
        title = " → ".join(step.command for step in steps)
    files = write_report(Path(out_dir), result.recording, result.metrics, plots=plots,
                         gif=gif, title=title) + mcap.files
    if result.planner_requests:
        from skysim.planners.llm.log import write_request_log

        files = [*files, write_request_log(result.planner_requests, out_dir)]
    return RunResult(result.outcomes, result.metrics, result.recording, list(files),
                     result.planner_requests)
