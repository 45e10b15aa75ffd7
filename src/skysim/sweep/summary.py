"""A sweep's summary: summary.md (status counts, a table per filter and swarm size, the
failed episodes) and summary.png (arrival %, d_min and convergence time against N, one
line per filter).

Statistics are over flown episodes (status converged or not_converged): arrival % is the
mean share of drones within the goal tolerance at the end; d_min the smallest over the
group's episodes; convergence time the mean over those that converged.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Sequence
from pathlib import Path
from typing import Any

FLOWN = ("converged", "not_converged")
STYLES = ("-", "--", ":", "-.")
MAX_FAILED_LISTED = 20


def group_stats(rows: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """One entry per (command, filter, drones) with episodes, flown, arrival_pct,
    converged_pct, d_min_m, convergence_time_s and collisions, in that order."""
    groups: dict[tuple[str, str, int], list[dict[str, Any]]] = {}
    for row in rows:
        key = (str(row.get("command")), str(row.get("filter")), int(row.get("drones") or 0))
        groups.setdefault(key, []).append(row)
    order = list(dict.fromkeys(str(row.get("command")) for row in rows))
    stats = []
    for (command, name, n), members in sorted(groups.items(),
                                              key=lambda g: (order.index(g[0][0]), g[0][1:])):
        flown = [r for r in members if r.get("status") in FLOWN]
        times = [r["convergence_time_s"] for r in flown
                 if r.get("status") == "converged" and _number(r.get("convergence_time_s"))]
        stats.append({
            "command": command, "filter": name, "drones": n, "episodes": len(members),
            "flown": len(flown),
            "arrival_pct": _mean([100 * r["arrived_fraction"] for r in flown
                                  if _number(r.get("arrived_fraction"))]),
            "converged_pct": 100 * len(times) / len(flown) if flown else None,
            "d_min_m": min((r["d_min_m"] for r in flown if _number(r.get("d_min_m"))),
                           default=None),
            "convergence_time_s": _mean(times),
            "collisions": sum(int(r.get("collisions") or 0) for r in flown)})
    return stats


def summary_markdown(name: str, rows: Sequence[dict[str, Any]], figure: str | None) -> str:
    """The text of summary.md."""
    counts = Counter(str(row.get("status")) for row in rows)
    lines = [f"# Sweep: {name}", "",
             f"{len(rows)} episodes: " + ", ".join(f"{n} {s}" for s, n in counts.most_common()),
             "", "| command | filter | N | episodes | flown | arrival % | converged % | "
             "d_min m | convergence s | collisions |",
             "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for s in group_stats(rows):
        lines.append(f"| {_short(s['command'], 60)} | {s['filter']} | {s['drones']} | "
                     f"{s['episodes']} | {s['flown']} | "
                     f"{_fmt(s['arrival_pct'], 1)} | {_fmt(s['converged_pct'], 0)} | "
                     f"{_fmt(s['d_min_m'], 3)} | {_fmt(s['convergence_time_s'], 1)} | "
                     f"{s['collisions']} |")
    if figure:
        lines += ["", f"![summary]({figure})"]
    failed = [row for row in rows if row.get("status") not in FLOWN]
    if failed:
        lines += ["", "## Not flown", ""]
        lines += [f"- episode {r.get('episode')} ({r.get('filter')}, N={r.get('drones')}, "
                  f"{r.get('command')!r}): {r.get('status')}: {r.get('error')}"
                  for r in failed[:MAX_FAILED_LISTED]]
        if len(failed) > MAX_FAILED_LISTED:
            lines.append(f"- ... and {len(failed) - MAX_FAILED_LISTED} more (results.csv)")
    return "\n".join(lines) + "\n"


def write_summary(out: str | Path, name: str, rows: Sequence[dict[str, Any]],
                  plots: bool = True) -> list[Path]:
    """Write summary.png (when plots and matplotlib allow) and summary.md into ``out``."""
    from skysim.telemetry.plots import plots_available

    out = Path(out)
    files = []
    if plots and plots_available() and any(r.get("status") in FLOWN for r in rows):
        files.append(plot_summary(rows, out / "summary.png", name))
    md = out / "summary.md"
    md.write_text(summary_markdown(name, rows, files[0].name if files else None),
                  encoding="utf-8")
    return [md, *files]


def plot_summary(rows: Sequence[dict[str, Any]], path: Path, title: str) -> Path:
    """Three panels against N, one line per filter (colour) and command (line style):
    arrival %, d_min, convergence time."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    stats = group_stats(rows)
    collision_m = next((r["limits.collision_distance_m"] for r in rows
                        if _number(r.get("limits.collision_distance_m"))), 0.11)
    figure = Figure(figsize=(12, 3.6), layout="constrained")
    FigureCanvasAgg(figure)
    panels = (("arrival_pct", "arrival %"), ("d_min_m", "d_min (m)"),
              ("convergence_time_s", "convergence time (s)"))
    lines = list(dict.fromkeys((s["command"], s["filter"]) for s in stats))
    commands = list(dict.fromkeys(command for command, _ in lines))
    filters = sorted({name for _, name in lines})
    sizes = sorted({s["drones"] for s in stats})
    for index, (key, label) in enumerate(panels):
        axes = figure.add_subplot(1, 3, index + 1)
        for command, name in lines:
            points = [(s["drones"], s[key]) for s in stats if (s["command"], s["filter"])
                      == (command, name) and _number(s[key])]
            if points:
                legend = name if len(commands) == 1 else f"{name} · {_short(command, 28)}"
                axes.plot(*zip(*points, strict=True), marker="o", label=legend,
                          color=f"C{filters.index(name)}",
                          linestyle=STYLES[commands.index(command) % len(STYLES)])
        if key == "d_min_m":
            axes.axhline(collision_m, color="tab:red", lw=0.8, ls="--", label="collision")
        axes.set_xlabel("drones N")
        axes.set_ylabel(label)
        axes.grid(alpha=0.3)
        if len(sizes) > 2:
            axes.set_xscale("log")
        axes.set_xticks(sizes, [str(n) for n in sizes])
    figure.axes[0].legend(fontsize=7)
    figure.suptitle(f"sweep: {title}", fontsize=10)
    figure.savefig(path, dpi=110)
    return path


def _short(text: str, limit: int) -> str:
    return text if len(text) <= limit else text[:limit - 1].rstrip() + "…"


def _number(value: object) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) \
        and math.isfinite(value)


def _mean(values: list[float]) -> float | None:
    return sum(values) / len(values) if values else None


def _fmt(value: float | None, digits: int) -> str:
    return "—" if value is None else f"{value:.{digits}f}"
