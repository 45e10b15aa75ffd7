"""Report files of a run: metrics.json, trajectory.csv, events.json and the figures.

Data first, figures last: `write_report` writes the three data files before it touches
matplotlib, so a missing or failing plotting stack never costs the numbers.
"""

from __future__ import annotations

import json
import math
import textwrap
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from skysim.telemetry.recorder import Recording

CSV_HEADER = "t,drone,x,y,z,vx,vy,vz,gx,gy,gz,cmd_vx,cmd_vy,cmd_vz"
_ROW_FORMAT = "%.4f,%d" + ",%.6f" * 12 + "\n"
_ROWS_PER_CHUNK = 20_000

MAX_CSV_ROWS = 1_000_000
"""trajectory.csv is thinned in time beyond this many rows (about 130 MB).

The figures use every tick of the recording given (`skysim run` gives a copy thinned in
time beyond `skysim.run.MEMORY_DRONE_TICKS`)."""
TITLE_CHARS = 52
"""Longer command texts are shortened in figure titles so they fit the figure."""
FIGURES = ("formation.png", "distances.png", "velocity.png", "intervention.png")
ANIMATION = "flight.gif"
_PAPER_LIMITS = {"r_min_m": 0.8, "v_max_mps": 0.5, "collision_distance_m": 0.11}


def write_metrics_json(path: str | Path, metrics: Mapping[str, Any]) -> Path:
    """Write ``metrics`` as indented JSON (NaN/inf become null, numpy scalars plain)."""
    path = Path(path)
    path.write_text(json.dumps(_jsonable(metrics), indent=2, allow_nan=False) + "\n",
                    encoding="utf-8")
    return path


def write_events_json(path: str | Path, recording: Recording) -> Path:
    """Write the run's events as a JSON list of {time_s, kind, message, data}."""
    path = Path(path)
    events = [_jsonable(event.to_dict()) for event in recording.events]
    path.write_text(json.dumps(events, indent=2, allow_nan=False) + "\n", encoding="utf-8")
    return path


def csv_stride(recording: Recording, max_rows: int = MAX_CSV_ROWS) -> int:
    """Every how many ticks trajectory.csv keeps a row per drone, so it stays under
    ``max_rows`` rows (1 = every tick; large swarms on long runs are thinned in time)."""
    return max(1, math.ceil(recording.ticks * recording.n / max_rows))


def write_trajectory_csv(path: str | Path, recording: Recording, stride: int = 1) -> Path:
    """Write the run in long format, one row per drone for every ``stride``-th tick and the
    last tick, after the header `CSV_HEADER`: t s; drone index; position m; velocity m/s;
    goal m; command m/s."""
    path = Path(path)
    ticks, n = recording.ticks, recording.n
    with path.open("w", encoding="utf-8", newline="") as handle:
        handle.write(CSV_HEADER + "\n")
        if ticks == 0 or n == 0:
            return path
        kept = np.unique(np.append(np.arange(0, ticks, stride), ticks - 1))
        drone = np.arange(n, dtype=np.float64)
        step = max(1, _ROWS_PER_CHUNK // n)
        for start in range(0, kept.size, step):
            rows = _rows(recording, kept[start:start + step], drone)
            # One %-format per chunk: C-speed formatting without a Python loop per row.
            handle.write((_ROW_FORMAT * rows.shape[0]) % tuple(rows.ravel().tolist()))
    return path


def _rows(recording: Recording, ticks: np.ndarray, drone: np.ndarray) -> np.ndarray:
    """(len(ticks) * N, 14) float array of CSV rows for the tick indices ``ticks``."""
    n = drone.size
    count = ticks.size
    rows = np.empty((count, n, 14))
    rows[:, :, 0] = recording.times[ticks, None]
    rows[:, :, 1] = drone
    rows[:, :, 2:5] = recording.positions[ticks]
    rows[:, :, 5:8] = recording.velocities[ticks]
    rows[:, :, 8:11] = recording.goals[ticks]
    rows[:, :, 11:14] = recording.commands[ticks]
    return rows.reshape(count * n, 14)


def read_trajectory_csv(path: str | Path) -> np.ndarray:
    """Read a trajectory CSV back as a (T * N, 14) float array (columns as `CSV_HEADER`)."""
    return np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


def write_report(out_dir: str | Path, recording: Recording, metrics: Mapping[str, Any], *,
                 plots: bool = True, gif: bool = True, title: str = "",
                 r_min: float | None = None, collision_distance: float | None = None,
                 v_max: float | None = None) -> list[Path]:
    """Write metrics.json, trajectory.csv, events.json and (``plots``) formation.png,
    distances.png, velocity.png, intervention.png and (``gif``) flight.gif into
    ``out_dir`` (created).

    Returns the written paths. Without matplotlib the data files are written and then
    `skysim.errors.BackendUnavailable` is raised (``skysim.telemetry.plots_available()``
    tells a caller beforehand; pass ``plots=False`` to skip figures silently).
    r_min, collision_distance: m, the lines on the distance plot; v_max: m/s, the line on
    the velocity plot. Unset, they come from ``metrics["limits"]`` (`compute_metrics`
    records the config it judged by), else the paper's 0.8 m, 0.11 m and 0.5 m/s.
    An empty recording gets the data files only.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    stride = csv_stride(recording)
    thinned = metrics.get("memory")  # a long run's recording is a thinned copy (run.py)
    kept = thinned.get("recording_stride_ticks", 1) if isinstance(thinned, Mapping) else 1
    metrics = {**metrics, "trajectory_csv_stride_ticks": stride * kept}
    written = [write_metrics_json(out / "metrics.json", metrics),
               write_trajectory_csv(out / "trajectory.csv", recording, stride),
               write_events_json(out / "events.json", recording)]
    if not plots or recording.ticks == 0:
        return written
    from skysim.telemetry import plots as figures

    figures.require_matplotlib()
    limits = {**_PAPER_LIMITS, **metrics.get("limits", {})}
    r_min = limits["r_min_m"] if r_min is None else r_min
    v_max = limits["v_max_mps"] if v_max is None else v_max
    if collision_distance is None:
        collision_distance = limits["collision_distance_m"]
    title = textwrap.shorten(title, TITLE_CHARS, placeholder=" …")
    label = f"{title} — " if title else ""
    written.append(figures.plot_formation(recording, out / FIGURES[0],
                                          f"{label}final formation"))
    written.append(figures.plot_distances(recording, metrics, r_min, collision_distance,
                                          out / FIGURES[1], title=f"{label}separation"))
    written.append(figures.plot_velocity(recording, v_max, out / FIGURES[2],
                                         title=f"{label}velocity profile"))
    written.append(figures.plot_intervention(recording, out / FIGURES[3],
                                             title=f"{label}filter intervention",
                                             apf=_apf_of(metrics)))
    if gif:
        written.append(figures.animate_flight(recording, out / ANIMATION, title=title))
    return written


def _apf_of(metrics: Mapping[str, Any]) -> Any:
    """The ApfParams a run's metrics.json names (its "apf" settings), else the paper's."""
    from skysim.config import ApfParams

    given = metrics.get("apf")
    if not isinstance(given, Mapping):
        return ApfParams()
    known = {k: given[k] for k in ("kp", "v_max") if _is_float(given.get(k))}
    return ApfParams(**known)


def _is_float(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and value > 0


def _jsonable(value: Any) -> Any:
    """A copy of ``value`` that `json.dumps(allow_nan=False)` accepts."""
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple | set | frozenset):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return _jsonable(value.tolist())
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float):
        # 10 significant digits: drops float noise (7.349999999999982) and keeps sub-mm.
        return float(f"{value:.10g}") if math.isfinite(value) else None
    if value is None or isinstance(value, bool | int | float | str):
        return value
    if isinstance(value, Path):
        return str(value)
    return repr(value)
