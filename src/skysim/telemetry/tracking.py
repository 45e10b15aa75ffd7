"""Tracking error of a run's moving formations, from its "motion_done" events.

Each moving formation flown by a session (`skysim.control.tracking`) ends with a
"motion_done" event holding the tracking error |p - p_ref| over its drone-ticks: mean,
p99, max (m). A run's ``tracking_error_m`` combines them: the mean weighted by drone-ticks,
the largest p99 (an upper bound of the run's p99) and the largest max; None without moving
formations.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from skysim.types import Event

MOTION_EVENT = "motion_done"


def tracking_summary(events: Sequence[Event]) -> dict[str, Any] | None:
    """{mean, p99, max m, motions, drone_ticks} over the run's "motion_done" events."""
    rows = [(e.data["tracking_error_m"], int(e.data.get("drone_ticks", 0))) for e in events
            if e.kind == MOTION_EVENT and isinstance(e.data.get("tracking_error_m"), dict)]
    if not rows:
        return None
    weight = sum(count for _, count in rows) or 1
    return {"mean": sum(err["mean"] * count for err, count in rows) / weight,
            "p99": max(err["p99"] for err, _ in rows),
            "max": max(err["max"] for err, _ in rows),
            "motions": len(rows), "drone_ticks": sum(count for _, count in rows)}
