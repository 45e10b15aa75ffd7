"""Files of the safety benchmark: results.json, results.md and two figures.

safety_ticks.png: filter tick time p99 (ms) against N per filter, log-log, with the 50 ms
budget of a 20 Hz tick. safety_dmin.png: d_min (m) against N per filter (the worst
scenario at each N), with r_min and the collision distance. safety_arrived.png: the share
of drones that arrived against N, one panel per scenario with spaced goals, with the 99 %
target. matplotlib is imported only here, inside `write_figures`.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from skysim.telemetry.plots import plots_available


def write_outputs(out: Path, report: dict[str, Any], markdown: str, plots: bool = True
                  ) -> list[Path]:
    """Write results.json, results.md and (``plots`` and matplotlib) the figures."""
    out.mkdir(parents=True, exist_ok=True)
    files = [out / "results.json", out / "results.md"]
    files[0].write_text(json.dumps(report, indent=2) + "\n", encoding="utf-8")
    files[1].write_text(markdown, encoding="utf-8")
    if plots and plots_available() and report["results"]:
        files += write_figures(out, report)
    return files


def _series(report: dict[str, Any], key: str, worst: Any) -> dict[str, tuple[list, list]]:
    """Per filter: (sizes, worst value of ``key`` over scenarios at each size)."""
    by_filter: dict[str, dict[int, list[float]]] = {}
    for row in report["results"]:
        if row[key] is not None:
            by_filter.setdefault(row["filter"], {}).setdefault(row["drones"], []).append(row[key])
    return {name: (sorted(v), [worst(v[n]) for n in sorted(v)]) for name, v in by_filter.items()}


def write_figures(out: Path, report: dict[str, Any]) -> list[Path]:
    """The two figures; returns their paths."""
    from skysim.telemetry.plots import _figure, _save

    limits = report["limits"]
    fig = _figure((6.4, 4.0))
    ax = fig.add_subplot()
    for name, (sizes, values) in _series(report, "tick_ms_p99", max).items():
        ax.plot(sizes, values, "o-", label=name)
    ax.axhline(50.0, color="red", ls="--", lw=1.0, label="50 ms (20 Hz tick)")
    ax.set(xscale="log", yscale="log", xlabel="drones N", ylabel="filter tick p99 (ms)",
           title="Safety filter tick time (worst scenario)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, which="both")
    ticks = _save(fig, out / "safety_ticks.png")
    fig = _figure((6.4, 4.0))
    ax = fig.add_subplot()
    for name, (sizes, values) in _series(report, "d_min_m", min).items():
        ax.plot(sizes, values, "o-", label=name)
    ax.axhline(limits["r_min_m"], color="red", ls="--", lw=1.0,
               label=f"r_min {limits['r_min_m']:g} m")
    ax.axhline(limits["collision_distance_m"], color="black", ls=":", lw=1.0,
               label=f"collision {limits['collision_distance_m']:g} m")
    ax.set(xscale="log", xlabel="drones N", ylabel="d_min (m)", ylim=(0, None),
           title="Minimum separation (worst scenario)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return [ticks, _save(fig, out / "safety_dmin.png"), arrival_figure(out, report)]


MARKERS = ("o", "s", "^", "D", "v")


def arrival_figure(out: Path, report: dict[str, Any]) -> Path:
    """safety_arrived.png: arrived share (%) against N per filter, one panel per scenario
    with spaced goals run at several sizes; runs with collisions are left out (arriving
    by flying through each other is not arriving)."""
    from skysim.telemetry.plots import _figure, _save

    rows = [r for r in report["results"] if r["goals_spaced"] and r["collisions"] == 0]
    sizes: dict[str, set[int]] = {}
    for r in rows:
        sizes.setdefault(r["scenario"], set()).add(r["drones"])
    scenarios = [name for name, n in sizes.items() if len(n) > 1] or list(sizes)
    fig = _figure((3.4 * max(1, len(scenarios)), 3.4))
    filters = list(dict.fromkeys(r["filter"] for r in rows))
    for k, scenario in enumerate(scenarios):
        ax = fig.add_subplot(1, max(1, len(scenarios)), k + 1)
        for f, name in enumerate(filters):
            mine = sorted((r["drones"], 100.0 * r["converged_fraction"]) for r in rows
                          if r["scenario"] == scenario and r["filter"] == name)
            if mine:
                ax.plot(*zip(*mine, strict=True), marker=MARKERS[f % len(MARKERS)],
                        ls="-", ms=7 - 1.5 * f, label=name)
        ax.axhline(99.0, color="black", ls="--", lw=1.0, label="99 % target")
        ax.set(xscale="log", ylim=(0, 104), xlabel="drones N", title=scenario)
        ax.set_ylabel("arrived, collision-free runs (%)" if k == 0 else "")
        ax.grid(alpha=0.3)
    if fig.axes:
        fig.axes[0].legend(fontsize=7, loc="lower left")
    return _save(fig, out / "safety_arrived.png")
