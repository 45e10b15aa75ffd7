"""Telemetry: recording, metrics, reports and plots of a run.

matplotlib is never imported here; the figure functions in `skysim.telemetry.plots`
import it when called.
"""

from skysim.telemetry.metrics import (
    PLAN_EVENTS,
    MetricsAccumulator,
    collision_pairs,
    compute_metrics,
    convergence_time,
    min_distance_series,
    segment_metrics,
    speed_series,
)
from skysim.telemetry.plots import plots_available
from skysim.telemetry.recorder import (
    MemoryRecorder,
    MultiRecorder,
    Recorder,
    Recording,
    RollingRecorder,
)
from skysim.telemetry.report import (
    CSV_HEADER,
    read_trajectory_csv,
    write_events_json,
    write_metrics_json,
    write_report,
    write_trajectory_csv,
)
from skysim.telemetry.thinning import ThinningRecorder

__all__ = [
    "CSV_HEADER",
    "PLAN_EVENTS",
    "MemoryRecorder",
    "MetricsAccumulator",
    "MultiRecorder",
    "Recorder",
    "Recording",
    "RollingRecorder",
    "ThinningRecorder",
    "collision_pairs",
    "compute_metrics",
    "convergence_time",
    "min_distance_series",
    "plots_available",
    "read_trajectory_csv",
    "segment_metrics",
    "speed_series",
    "write_events_json",
    "write_metrics_json",
    "write_report",
    "write_trajectory_csv",
]
