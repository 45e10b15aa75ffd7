"""One episode of a sweep, flown on a fresh swarm: a results row, never an exception.

`run_episode` is what a pool process or a Ray task calls: it builds everything from the
`Episode` (config, steps, swarm), flies it through `skysim.run.fly` (no report files
unless ``report_dir`` is given) and returns one flat row. The same episode gives the same
row wherever it runs, apart from the `TIMING_FIELDS` (wall-clock measurements).
"""

from __future__ import annotations

import fnmatch
import json
import time
import traceback
from pathlib import Path
from typing import Any

import numpy as np

from skysim.sweep.spec import Episode

TIMING_FIELDS = ("wall_s", "cpu_s", "planner_latency_s", "planner_latencies_s",
                 "filter_ms.*", "segments.*.latency_s")
"""Columns (fnmatch patterns) measured on the wall clock: they differ from run to run and
are left out when rows are compared (`identity`). Everything else is deterministic."""
STATUSES = ("converged", "not_converged", "rejected", "failed", "error")
"""converged: every command flown and reached; not_converged: flown, some goal not reached
(stalled or time limit); rejected: a plan was unsafe (held); failed: a command the planner
did not understand or could not plan (held); error: the episode could not run."""


def run_episode(episode: Episode, report_dir: str | None = None) -> dict[str, Any]:
    """Fly ``episode`` and return its row: the axes, ``key``, ``episode`` (index),
    ``status``, ``error``, every metrics.json field flattened (`flatten`),
    ``arrived_fraction`` (share of drones within the goal tolerance at the end, flown
    episodes only), ``wall_s`` and ``cpu_s`` (this process's CPU time: below wall_s when
    other work shares the core)."""
    began, cpu = time.perf_counter(), time.process_time()
    row: dict[str, Any] = {"episode": episode.index, "key": episode.key, **episode.axes}
    try:
        metrics, arrived = _fly(episode, report_dir)
        status, error = episode_status(metrics)
        row.update(status=status, error=error,
                   arrived_fraction=arrived if status in STATUSES[:2] else None)
        for column, value in flatten(metrics).items():
            row.setdefault(column, value)
    except Exception as failure:  # noqa: BLE001  (a row, never a lost episode)
        row.update(status="error", error=describe_error(failure))
    row["wall_s"] = time.perf_counter() - began
    row["cpu_s"] = time.process_time() - cpu
    return row


def episode_status(metrics: dict[str, Any]) -> tuple[str, str]:
    """(status, error) from metrics.json's ``outcomes``: the first command not flown
    decides (rejected or failed, with its reason), else converged or not_converged (a
    show's flight has no outcomes: its ``converged`` decides)."""
    outcomes = metrics.get("outcomes") or []
    if not outcomes:
        return ("converged" if metrics.get("converged") else "not_converged"), ""
    for outcome in outcomes:
        if outcome["outcome"] in ("rejected", "failed"):
            return outcome["outcome"], " ".join(str(outcome["reason"]).split())
    if all(outcome["outcome"] == "converged" for outcome in outcomes):
        return "converged", ""
    reasons = [o["reason"] for o in outcomes if o["outcome"] != "converged" and o["reason"]]
    return "not_converged", " ".join(str(reasons[0]).split()) if reasons else ""


def describe_error(failure: BaseException) -> str:
    """One line: the message of a SkySim error, else its type, message and where."""
    from skysim.errors import SkySimError

    message = " ".join(str(failure).split()) or type(failure).__name__
    if isinstance(failure, SkySimError):
        return message
    frames = traceback.extract_tb(failure.__traceback__)
    where = f" (at {Path(frames[-1].filename).name}:{frames[-1].lineno})" if frames else ""
    return f"{type(failure).__name__}: {message}{where}"


def flatten(metrics: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    """metrics.json's values as flat columns: tables nest with ``.``
    (``intervention_mps.p50``), lists of tables by index (``segments.0.d_min_m``), other
    lists as JSON text; floats as metrics.json writes them (10 significant digits)."""
    from skysim.telemetry.report import _jsonable as jsonable

    flat: dict[str, Any] = {}
    items = metrics.items() if isinstance(metrics, dict) else enumerate(metrics)
    for key, value in items:
        name = f"{prefix}{key}"
        if isinstance(value, dict) or (isinstance(value, list) and value
                                       and all(isinstance(v, dict) for v in value)):
            flat.update(flatten(value, f"{name}."))
        elif isinstance(value, list | tuple):
            flat[name] = json.dumps(jsonable(value))
        else:
            flat[name] = jsonable(value)
    return flat


def is_timing(column: str) -> bool:
    """True for a wall-clock column (`TIMING_FIELDS`)."""
    return any(fnmatch.fnmatchcase(column, pattern) for pattern in TIMING_FIELDS)


def identity(row: dict[str, Any]) -> dict[str, Any]:
    """The row without its timing columns: what must match wherever the episode ran."""
    return {k: v for k, v in row.items() if not is_timing(k)}


def _fly(episode: Episode, report_dir: str | None
         ) -> tuple[dict[str, Any], float | None]:
    """Fly the episode; its metrics and the share of drones that arrived."""
    from skysim.spawn import check_drone_count

    config = episode.build_config()
    n = check_drone_count(episode.axes["drones"])
    out = None if report_dir is None else Path(report_dir) / f"{episode.index:05d}"
    if episode.file is not None and "scene" in episode.file:
        return _fly_show(episode, config, n, out)
    from skysim.run import fly, fly_and_report

    steps = _steps(episode)
    if out is None:
        result = fly(config, n, steps)
    else:
        result = fly_and_report(config, n, steps, out, gif=False)
    return result.metrics, arrived_fraction(result.recording, config.sim.goal_tolerance_m)


def _fly_show(episode: Episode, config: Any, n: int,
              out: Path | None) -> tuple[dict[str, Any], float | None]:
    """Plan and fly a show file (its [config] laid over the episode's config)."""
    from skysim.show.fly import fly_show
    from skysim.show.planning import plan_show
    from skysim.show.spec import show_from_dict

    assert episode.file is not None  # a show episode always carries its file
    spec = show_from_dict(episode.file, default_name=episode.file["name"], base=config)
    plan = plan_show(spec, n)
    flight = fly_show(plan, out, backend=config.backend, safety_filter=config.filter,
                      gif=False)
    return flight.metrics, arrived_fraction(flight.recording, config.sim.goal_tolerance_m)


def _steps(episode: Episode) -> list[Any]:
    """The commands to fly: a scenario file's steps, else the text's (several-step
    commands split as ``skysim run`` splits them)."""
    from skysim.planners.offline.sequence import split_steps
    from skysim.scenario import Step, scenario_from_dict

    if episode.file is not None:
        return list(scenario_from_dict(episode.file, episode.file["name"]).steps)
    text = episode.axes["command"]
    steps = split_steps(text)
    return [Step(step) for step in steps] if len(steps) > 1 else [Step(text)]


def arrived_fraction(recording: Any, tolerance_m: float) -> float | None:
    """Share of drones within ``tolerance_m`` of their goals at the last tick (None for an
    empty recording). recording: `skysim.telemetry.recorder.Recording`."""
    if recording.ticks == 0 or recording.n == 0:
        return None
    error = np.linalg.norm(recording.positions[-1] - recording.goals[-1], axis=-1)
    return float(np.mean(error <= tolerance_m))
