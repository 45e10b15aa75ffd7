"""The validation figure of a show: closest pair over time against r_min, the fastest drone
against v_max and the largest acceleration against a_max, with the scenes marked."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from skysim.show.planning import ShowPlan
from skysim.show.validate import Series
from skysim.telemetry.plots import require_matplotlib

FIGURE = "validation.png"


def plot_validation(plan: ShowPlan, series: Series, path: str | Path) -> Path:
    """Write the figure (PNG, 1000 x 760 px) to ``path``; needs matplotlib."""
    require_matplotlib()
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(10, 7.6), dpi=100, layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(3, 1, sharex=True)
    limits = plan.limits
    d = np.where(np.isfinite(series.min_distance), series.min_distance, np.nan)
    rows = [(axes[0], d, limits.r_min_m, "closest pair (m)", "r_min"),
            (axes[1], series.max_speed, limits.v_max_mps, "fastest drone (m/s)", "v_max"),
            (axes[2], series.max_accel, limits.a_max_mps2, "largest accel. (m/s²)", "a_max")]
    for ax, values, limit, label, name in rows:
        ax.plot(series.times, values, lw=1.2, color="tab:blue")
        ax.axhline(limit, color="tab:red", ls="--", lw=1.0, label=f"{name} = {limit:g}")
        ax.set_ylabel(label)
        ax.set_ylim(bottom=0)
        ax.legend(loc="upper right", fontsize=8)
        ax.grid(alpha=0.3)
    clearance = plan.settings.get("clearance_m")
    if clearance:
        axes[0].axhline(clearance, color="tab:orange", ls=":", lw=1.0,
                        label=f"planned clearance = {clearance:g}")
        axes[0].legend(loc="upper right", fontsize=8)
    for scene in plan.scenes:
        for ax in axes:
            ax.axvline(scene.start_s, color="0.6", lw=0.8)
        axes[0].annotate(str(scene.index), (scene.start_s, 1), xycoords=("data", "axes fraction"),
                         xytext=(3, -12), textcoords="offset points", fontsize=8)
    axes[2].set_xlabel("show time (s); scenes numbered")
    fig.suptitle(f"{plan.spec.name}: {plan.n} drones, {len(plan.scenes)} scenes, "
                 f"{plan.timeline.duration_s:.0f} s")
    path = Path(path)
    fig.savefig(path, format="png")
    return path
