"""What `skysim show` writes: show.json, trajectories.csv and crazyswarm2/<drone>.csv.

- ``trajectories.csv``: long format, header ``t,drone,x,y,z`` (s, index, m world), one row
  per drone every ``sample_dt_s`` through moves and at both ends of holds.
- ``crazyswarm2/<name>.csv``: each drone's whole show as polynomial pieces in the format
  Crazyswarm2's ``crazyflie_py.uav_trajectory.Trajectory.loadcsv`` reads (and
  ``cf.uploadTrajectory`` sends to the Crazyflie's high-level commander): a header row
  ``Duration,x^0,...,x^7,y^0,...,y^7,z^0,...,z^7,yaw^0,...,yaw^7`` then one row per piece:
  duration s and 8 coefficients per axis, lowest power first, of the piece's local time;
  yaw stays 0. The pieces are exact (minimum-jerk moves are degree 5, detours degree 6);
  positions are absolute, world frame (fly with ``startTrajectory(relative=False)``).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from skysim.ros2.names import drone_names
from skysim.show.planning import ShowPlan
from skysim.show.segments import Piece, Timeline
from skysim.show.validate import Series

TRAJECTORY_HEADER = "t,drone,x,y,z"
AXES = ("x", "y", "z", "yaw")
CRAZYSWARM2_HEADER = "Duration," + ",".join(f"{a}^{k}" for a in AXES for k in range(8))
CRAZYFLIE_MAX_PIECES = 31
"""Pieces that fit the Crazyflie's 4 kB trajectory memory (132 B each)."""
MAX_CSV_ROWS = 2_000_000
"""trajectories.csv takes every k-th sample beyond this many rows."""


def show_report(plan: ShowPlan, series: Series, validation_s: float,
                flight: dict[str, Any] | None = None) -> dict[str, Any]:
    """The show.json object: valid, min_distance_m, max_speed_mps, max_accel_mps2,
    duration_s, drones, timings, limits, problems, scenes (one row each), flight."""
    whole = series.summary(plan.limits)
    scenes = []
    for scene in plan.scenes:
        judged = series.span(scene.start_s, scene.end_s).summary(plan.limits)
        scenes.append({**scene.row(), **judged})
    pieces = max(len(merge_pieces(plan.timeline.pieces(i))) for i in range(plan.n))
    report = {"name": plan.spec.name, "valid": whole["valid"],
              "min_distance_m": whole["min_distance_m"],
              "min_distance_time_s": whole.get("min_distance_time_s"),
              "max_speed_mps": whole["max_speed_mps"],
              "max_accel_mps2": whole["max_accel_mps2"],
              "duration_s": plan.timeline.duration_s, "drones": plan.n,
              "planning_s": plan.planning_s, "validation_s": validation_s,
              "problems": whole["problems"],
              "limits": {"r_min_m": plan.limits.r_min_m, "v_max_mps": plan.limits.v_max_mps,
                         "a_max_mps2": plan.limits.a_max_mps2,
                         "sample_dt_s": float(np.median(np.diff(series.times)))
                         if len(series.times) > 1 else None, **plan.settings},
              "crazyflie_pieces_max": pieces, "scenes": scenes}
    if flight is not None:
        report["flight"] = flight
    return report


def write_trajectories(timeline: Timeline, path: Path, dt: float) -> Path:
    """trajectories.csv (see the module docstring); rows thinned beyond MAX_CSV_ROWS."""
    times = timeline.times(dt)
    stride = max(1, math.ceil(len(times) * timeline.n / MAX_CSV_ROWS))
    times = times[::stride] if times[::stride][-1] == times[-1] else \
        np.append(times[::stride], times[-1])
    drone = np.arange(timeline.n)
    with path.open("w", encoding="utf-8", newline="") as out:
        out.write(TRAJECTORY_HEADER + "\n")
        step = max(1, 200_000 // timeline.n)
        for first in range(0, len(times), step):
            t = times[first:first + step]
            pos = timeline.sample(t)[0]
            rows = np.column_stack([np.repeat(t, timeline.n), np.tile(drone, len(t)),
                                    pos.reshape(-1, 3)])
            np.savetxt(out, rows, fmt=["%.3f", "%d", "%.4f", "%.4f", "%.4f"], delimiter=",")
    return path


def merge_pieces(pieces: list[Piece]) -> list[Piece]:
    """Adjacent constant pieces at the same point joined into one (fewer pieces to upload)."""
    merged: list[Piece] = []
    for piece in pieces:
        last = merged[-1] if merged else None
        if last is not None and _constant(last) and _constant(piece) \
                and np.allclose(last.coeffs[:, 0], piece.coeffs[:, 0], atol=1e-12):
            merged[-1] = Piece(last.duration_s + piece.duration_s, last.coeffs)
        else:
            merged.append(piece)
    return merged


def _constant(piece: Piece) -> bool:
    return not np.any(piece.coeffs[:, 1:])


def write_crazyswarm2(timeline: Timeline, folder: Path) -> list[Path]:
    """One Crazyswarm2 polynomial CSV per drone (module docstring), named as the ROS 2
    bridge names the drones (crazyflie, crazyflie2, ...)."""
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for i, name in enumerate(drone_names(timeline.n)):
        pieces = merge_pieces(timeline.pieces(i))
        rows = 0.0 + np.array([np.concatenate([[p.duration_s], p.coeffs.ravel(), np.zeros(8)])
                         for p in pieces])
        path = folder / f"{name}.csv"
        np.savetxt(path, rows, fmt="%.10g", delimiter=",", header=CRAZYSWARM2_HEADER,
                   comments="")
        paths.append(path)
    return paths
