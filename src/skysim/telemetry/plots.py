"""The paper's figures as PNG files, and an animated GIF of the flight.

matplotlib is optional (the ``plots`` extra) and imported inside the functions only. The
figures are built on `matplotlib.figure.Figure` with the Agg canvas, never pyplot, so
plotting touches no global backend state and works headless and in threads.
"""

from __future__ import annotations

import importlib.util
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from skysim.errors import BackendUnavailable
from skysim.telemetry.metrics import landed_mask, min_distance_series, speed_series
from skysim.telemetry.recorder import Recording
from skysim.types import Event

_ENVELOPE_ABOVE = 50  # drones; above this the velocity plot shows an envelope
_TRAIL_DRONES = 200  # at most this many drones get trails in the animation
_EVENT_STYLE = {"plan_applied": ("tab:green", "plan applied"),
                "plan_rejected": ("tab:orange", "plan rejected"),
                "plan_failed": ("tab:purple", "plan failed")}


def plots_available() -> bool:
    """True when matplotlib and pillow can be imported."""
    return all(importlib.util.find_spec(name) is not None for name in ("matplotlib", "PIL"))


def require_matplotlib() -> None:
    """Raise `BackendUnavailable` with the install hint when plotting is impossible."""
    if not plots_available():
        raise BackendUnavailable("plots need matplotlib: pip install 'skysim[plots]'")


def plot_formation(recording: Recording, path: str | Path, title: str = "") -> Path:
    """Fig. 2: final positions (dots) and goals (hollow circles) in 3D, m, world frame."""
    fig = _figure((6.0, 5.0))
    ax = fig.add_subplot(projection="3d")
    final, goals = recording.positions[-1], recording.goals[-1]
    ax.scatter(*goals.T, s=60, facecolors="none", edgecolors="tab:gray", label="goals")
    ax.scatter(*final.T, s=18, color="tab:blue", depthshade=False,
               label=f"drones (N={recording.n})")
    lo, hi = _bounds(final, goals)
    ax.set(xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]), zlim=(lo[2], hi[2]),
           xlabel="X forward (m)", ylabel="Y left (m)", zlabel="Z up (m)")
    extent = hi - lo
    ax.set_box_aspect(np.maximum(extent, 0.35 * extent.max()))  # keep flat swarms legible
    spread = np.ptp(np.vstack([final, goals]), axis=0)
    if spread[2] < 0.1 * max(spread[0], spread[1], 1e-9):
        ax.view_init(elev=60, azim=-60)  # a flat formation reads best from above
    ax.set_title(title or f"Final formation, N={recording.n}, t={recording.times[-1]:.1f} s")
    ax.legend(loc="upper left", fontsize=8)
    return _save(fig, path)


def plot_distances(recording: Recording, d_min: np.ndarray | Mapping[str, Any] | None,
                   r_min: float, collision_distance: float, path: str | Path,
                   title: str = "") -> Path:
    """Fig. 3: minimum inter-agent distance over time, m, with the APF activation radius
    ``r_min`` (red dashed) and the collision distance (2 x drone radius, m).

    d_min: the (T,) m series, or None / a metrics dict to compute it from the recording.
    """
    series = (np.asarray(d_min, dtype=np.float64) if isinstance(d_min, np.ndarray)
              else min_distance_series(recording.positions, landed_mask(recording.positions)))
    fig = _figure((7.0, 3.8))
    ax = fig.add_subplot()
    times = recording.times
    finite = np.isfinite(series)
    ax.plot(times[finite], series[finite], color="tab:blue", lw=1.4, label="$d_{min}$")
    ax.axhline(r_min, color="red", ls="--", lw=1.2, label=f"APF activation {r_min:g} m")
    ax.axhline(collision_distance, color="black", ls=":", lw=1.2,
               label=f"collision {collision_distance:g} m")
    if finite.any():
        k = int(np.argmin(np.where(finite, series, np.inf)))
        ax.plot(times[k], series[k], "v", color="tab:blue",
                label=f"min {series[k]:.3f} m at {times[k]:.1f} s")
    else:
        ax.text(0.5, 0.5, "single drone: no pairs", transform=ax.transAxes, ha="center")
    _mark_events(ax, recording.events)
    ax.set(xlabel="time (s)", ylabel="min inter-agent distance (m)", ylim=(0, None))
    ax.set_title(title or f"Minimum inter-agent distance, N={recording.n}")
    ax.legend(loc="best", fontsize=8)
    ax.grid(alpha=0.3)
    return _save(fig, path)


def plot_velocity(recording: Recording, v_max: float, path: str | Path,
                  title: str = "") -> Path:
    """Fig. 4: each drone's speed over time, m/s, with the ``v_max`` limit. Above 50 drones
    it shows the swarm's max/mean/min envelope and five sample drones instead."""
    speeds = speed_series(recording.velocities)
    times, n = recording.times, recording.n
    fig = _figure((7.0, 3.8))
    ax = fig.add_subplot()
    if n > _ENVELOPE_ABOVE:
        ax.fill_between(times, speeds.min(axis=1), speeds.max(axis=1), color="tab:blue",
                        alpha=0.2, label="min–max over drones")
        ax.plot(times, speeds.max(axis=1), color="tab:blue", lw=1.2, label="max")
        ax.plot(times, speeds.mean(axis=1), color="tab:green", lw=1.2, label="mean")
        for i in np.linspace(0, n - 1, 5).astype(int):
            ax.plot(times, speeds[:, i], lw=0.6, alpha=0.7)
    else:
        colors = _colors(n)
        for i in range(n):
            ax.plot(times, speeds[:, i], lw=1.0, color=colors[i],
                    label=f"drone {i}" if n <= 10 else None)
    peak = float(speeds.max()) if speeds.size else 0.0
    ax.axhline(v_max, color="red", ls="--", lw=1.2, label=f"$v_{{max}}$ {v_max:g} m/s")
    ax.axhline(peak, color="gray", ls=":", lw=1.0, label=f"peak {peak:.3f} m/s")
    _mark_events(ax, recording.events)
    ax.set(xlabel="time (s)", ylabel="speed (m/s)", ylim=(0, max(v_max, peak) * 1.15))
    ax.set_title(title or f"Velocity profile, N={n}")
    ax.legend(loc="upper right", fontsize=7, ncol=2)
    ax.grid(alpha=0.3)
    return _save(fig, path)


def plot_intervention(recording: Recording, path: str | Path, title: str = "",
                      apf: Any = None) -> Path:
    """How much the safety filter changed the commands over time, m/s: the swarm's mean
    and max of |u_sent - u_nominal| per tick (`intervention_series`), and the share of
    drones whose command the filter marked active (right axis)."""
    from skysim.telemetry.metrics import intervention_series

    change = intervention_series(recording, apf)
    times = recording.times
    fig = _figure((7.0, 3.8))
    ax = fig.add_subplot()
    if change.size:
        ax.plot(times, change.max(axis=1), color="tab:red", lw=1.0, label="max over drones")
        ax.plot(times, change.mean(axis=1), color="tab:blue", lw=1.4, label="mean")
    share = ax.twinx()
    share.plot(times, np.asarray(recording.active).mean(axis=1), color="tab:gray", lw=0.8,
               alpha=0.7, label="active share")
    share.set(ylabel="drones active (share)", ylim=(0, 1.05))
    _mark_events(ax, recording.events)
    ax.set(xlabel="time (s)", ylabel="|u − u_nominal| (m/s)", ylim=(0, None))
    ax.set_title(title or f"Filter intervention, N={recording.n}")
    ax.legend(loc="upper right", fontsize=8)
    ax.grid(alpha=0.3)
    return _save(fig, path)


def animate_flight(recording: Recording, path: str | Path, max_frames: int = 80,
                   title: str = "", trail_frames: int = 10) -> Path:
    """An animated GIF of the flight: top view (X–Y) and side view (X–Z), m, with the goals
    in force (hollow circles) and short trails; subsampled to at most ``max_frames``.

    Frames are blitted (axes drawn once, only the moving artists per frame) and written
    with one shared palette: ~10x faster than a full redraw per frame.
    """
    from PIL import Image

    frames = np.unique(np.linspace(0, recording.ticks - 1, max(1, max_frames)).astype(int))
    fig = _figure((7.2, 3.4), dpi=80, layout=None)
    views = _AnimationViews(fig, recording, title)
    images = []
    for k, tick in enumerate(frames):
        views.update(int(tick), frames[max(0, k - trail_frames):k + 1])
        images.append(Image.fromarray(views.render()[:, :, :3]))
    # The last frame holds every colour in use (drones, trails, goals); share its palette.
    palette = images[-1].quantize(colors=128)
    images = [im.quantize(palette=palette, dither=Image.Dither.NONE) for im in images]
    span = float(recording.times[-1] - recording.times[0])
    fps = float(np.clip(len(frames) / max(span, 1e-9), 2.0, 20.0))
    images[0].save(path, format="GIF", save_all=True, append_images=images[1:],
                   duration=int(1000 / fps), loop=0)
    return Path(path)


class _AnimationViews:
    """The artists of the two animation panels, updated in place and blitted per frame."""

    def __init__(self, fig: Any, recording: Recording, title: str) -> None:
        from matplotlib.collections import LineCollection

        self.fig, self.recording, self.title = fig, recording, title
        lo, hi = _bounds(recording.positions, recording.goals)
        n = recording.n
        self.trailed = np.linspace(0, n - 1, min(n, _TRAIL_DRONES)).astype(int)
        size = float(np.clip(25.0 / np.sqrt(max(n, 1)), 1.5, 6.0))  # marker size, pt
        self.panels = []
        for index, (axis, name) in enumerate(((1, "Y left (m)"), (2, "Z up (m)"))):
            ax = fig.add_subplot(1, 2, index + 1)
            ax.set(xlim=(lo[0], hi[0]), ylim=(lo[axis], hi[axis]), xlabel="X forward (m)",
                   ylabel=name, title="top view" if axis == 1 else "side view", aspect="equal")
            ax.grid(alpha=0.3)
            # Line2D markers, not scatter: Agg's fast marker path, ~10x faster for N=1000.
            (goals,) = ax.plot([], [], "o", ms=size * 1.6, mfc="none", mec="tab:gray",
                               mew=0.8, animated=True)
            trails = LineCollection([], colors="tab:blue", linewidths=0.6, alpha=0.4,
                                    animated=True)
            ax.add_collection(trails)
            (drones,) = ax.plot([], [], "o", ms=size, color="tab:blue", mew=0,
                                animated=True)
            self.panels.append((axis, goals, trails, drones))
        self.clock = fig.suptitle("", animated=True)
        fig.subplots_adjust(left=0.09, right=0.98, bottom=0.15, top=0.82, wspace=0.3)
        fig.canvas.draw()  # the static background: axes, ticks, labels
        self.background = fig.canvas.copy_from_bbox(fig.bbox)

    def update(self, tick: int, history: np.ndarray) -> None:
        """Show tick ``tick`` with trails through the ticks in ``history`` (indices)."""
        rec = self.recording
        trail = rec.positions[history][:, self.trailed]  # (H, M, 3)
        for axis, goals, trails, drones in self.panels:
            columns = [0, axis]
            goals.set_data(rec.goals[tick][:, 0], rec.goals[tick][:, axis])
            drones.set_data(rec.positions[tick][:, 0], rec.positions[tick][:, axis])
            trails.set_segments(np.swapaxes(trail[:, :, columns], 0, 1))
        prefix = f"{self.title}  " if self.title else ""
        self.clock.set_text(f"{prefix}N={rec.n}  t = {rec.times[tick]:.1f} s")

    def render(self) -> np.ndarray:
        """(H, W, 4) uint8 RGBA of the current frame (a copy)."""
        canvas = self.fig.canvas
        canvas.restore_region(self.background)
        for _, goals, trails, drones in self.panels:
            for artist in (goals, trails, drones):
                artist.axes.draw_artist(artist)
        self.fig.draw_artist(self.clock)
        return np.array(canvas.buffer_rgba())


def _mark_events(ax: Any, events: Sequence[Event]) -> None:
    """Vertical lines at plan events, one legend entry per kind."""
    seen: set[str] = set()
    for event in events:
        if event.kind not in _EVENT_STYLE:
            continue
        color, label = _EVENT_STYLE[event.kind]
        ax.axvline(event.time_s, color=color, ls="-.", lw=0.9, alpha=0.8,
                   label=None if event.kind in seen else label)
        seen.add(event.kind)


def _bounds(*arrays: np.ndarray, margin: float = 0.5) -> tuple[np.ndarray, np.ndarray]:
    """Lower/upper (3,) m corners around all points of ``arrays`` (..., 3), at least 1 m
    wide per axis, ignoring non-finite values."""
    lo = np.nanmin([np.nanmin(a.reshape(-1, 3), axis=0) for a in arrays], axis=0)
    hi = np.nanmax([np.nanmax(a.reshape(-1, 3), axis=0) for a in arrays], axis=0)
    if not (np.isfinite(lo).all() and np.isfinite(hi).all()):
        return np.full(3, -1.0), np.full(3, 1.0)
    centre, half = (lo + hi) / 2, np.maximum((hi - lo) / 2 + margin, 0.5)
    return centre - half, centre + half


def _colors(n: int) -> np.ndarray:
    from matplotlib import colormaps

    return colormaps["tab10" if n <= 10 else "viridis"](np.linspace(0, 1, max(n, 1)))


def _figure(size: tuple[float, float], dpi: int = 100, layout: str | None = "constrained") -> Any:
    """A pyplot-free Agg figure; PNGs come out exactly ``size`` x ``dpi`` pixels."""
    require_matplotlib()
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, dpi=dpi, layout=layout)
    FigureCanvasAgg(fig)
    return fig


def _save(fig: Any, path: str | Path) -> Path:
    path = Path(path)
    fig.savefig(path, format="png")
    return path
