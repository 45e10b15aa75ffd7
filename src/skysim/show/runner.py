"""`skysim show FILE --out DIR`: plan, validate, export and fly a show, and write it all."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from skysim.show.export import show_report, write_crazyswarm2, write_trajectories
from skysim.show.fly import Flight, fly_show
from skysim.show.planning import ShowPlan, plan_show
from skysim.show.spec import ShowSpec
from skysim.show.validate import Series, show_series
from skysim.telemetry.report import write_metrics_json


@dataclass(frozen=True)
class ShowResult:
    """A planned, validated (and maybe flown) show and the files written."""

    plan: ShowPlan
    series: Series
    report: dict[str, Any]
    flight: Flight | None = None
    files: list[Path] = field(default_factory=list)

    @property
    def valid(self) -> bool:
        """True if the validation passed."""
        return bool(self.report["valid"])


def flight_summary(flight: Flight) -> dict[str, Any]:
    """The flown run's headline numbers for show.json (metrics.json has them all)."""
    m = flight.metrics
    return {"collisions": m.get("collisions"), "d_min_m": m.get("d_min_m"),
            "v_peak_mps": m.get("v_peak_mps"), "below_r_min_s": m.get("below_r_min_s"),
            "filter": m.get("filter"), "backend": m.get("backend"), **m["show_flight"]}


def run_show(spec: ShowSpec, out_dir: str | Path | None = None, *, n: int | None = None,
             fly: bool = True, backend: str | None = None, safety_filter: str | None = None,
             plots: bool = True, gif: bool = True, resolve: bool = True,
             progress: Callable[[str], None] | None = None) -> ShowResult:
    """Plan ``spec`` for ``n`` drones, validate it, fly it (``fly``) and, with ``out_dir``,
    write show.json, trajectories.csv, crazyswarm2/, validation.png and the flown run's
    files (metrics.json, trajectory.csv, events.json, figures, flight.gif, recording.mcap).
    """
    say = progress or (lambda line: None)
    plan = plan_show(spec, n, resolve=resolve)
    say(f"planned {len(plan.scenes)} scenes for {plan.n} drones in {plan.planning_s:.2f} s: "
        f"{plan.timeline.duration_s:.1f} s of show")
    began = time.perf_counter()
    series = show_series(plan.timeline, spec.limits.sample_dt_s)
    validation_s = time.perf_counter() - began
    flight = fly_show(plan, out_dir, backend=backend, safety_filter=safety_filter,
                      plots=plots, gif=gif, progress=progress) if fly else None
    report = show_report(plan, series, validation_s,
                         flight_summary(flight) if flight is not None else None)
    files: list[Path] = list(flight.files) if flight is not None else []
    if out_dir is not None:
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        files += [write_metrics_json(out / "show.json", report),
                  write_trajectories(plan.timeline, out / "trajectories.csv",
                                     spec.limits.sample_dt_s)]
        write_crazyswarm2(plan.timeline, out / "crazyswarm2")
        files.append(out / "crazyswarm2")
        if plots:
            from skysim.show.figure import FIGURE, plot_validation

            files.append(plot_validation(plan, series, out / FIGURE))
    return ShowResult(plan, series, report, flight, files)
