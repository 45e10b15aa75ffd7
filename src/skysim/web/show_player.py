"""A planned show played by the ground station's 20 Hz loop: play, pause, scrub, resume.

`ShowPlayer` owns the show's reference clock ``t`` (simulated seconds into the timeline).
Each tick while it plays, the loop sets the session's goals to the *lead goal*
g = p_ref(t) + (p_ref(t + dt) - p_ref(t)) / (Kp dt), as `skysim.show.fly` and
`skysim.control.tracking` do: the filter's nominal Kp (g - p) becomes feed-forward plus
feedback, and the filter still bounds every command at v_max and keeps drones r_min apart.

States: ``loaded`` -> (Play) ``rejoining`` -> ``playing`` -> ``done``; Pause (``paused``)
stops the clock and holds the swarm at p_ref(t); a scrub moves ``t`` without moving anyone
(the page draws p_ref(t) as ghost points); a newer command, a stop or a reset ``stopped``.
Play from any t first *rejoins*: the clock stands still and every drone flies to its own
reference point p_ref(t) as a static goal through the safety filter (the move any command
makes: v_max and r_min hold on the way); the clock starts once every drone is within the
goal tolerance, and a swarm that cannot get there in `REJOIN_LIMIT_S` is stopped, holding.
So the show always goes on along its validated paths, never from wherever the drones were.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from skysim.control.tracking import lead_goals
from skysim.errors import InvalidInput
from skysim.show.planning import ShowPlan

REJOIN_LIMIT_S = 30.0
"""Simulated time a swarm may take to reach its show positions before Play gives up, s."""
AHEAD_S = 3.0
"""How far ahead the page draws each drone's planned path, s."""
ACTIVE = ("rejoining", "playing")
Emit = Callable[..., object]


class ShowPlayer:
    """One loaded show: its plan and validation ``report`` (show.json's fields), the clock
    ``t`` s in [0, duration_s], ``status`` and ``message`` (one line), ``version`` (one per
    load). Methods are called under the live session's lock."""

    def __init__(self, plan: ShowPlan, report: dict[str, Any], version: int) -> None:
        self.plan, self.report, self.version = plan, report, version
        self.duration_s = float(plan.timeline.duration_s)
        self.t = 0.0
        self.status = "loaded"
        self.message = "loaded: press Play"
        self.error_max_m: float | None = None
        self._rejoin_began = 0.0
        self._scene = 0

    @property
    def n(self) -> int:
        """Drones the show was planned for."""
        return self.plan.n

    @property
    def active(self) -> bool:
        """True while it flies the swarm (rejoining or playing)."""
        return self.status in ACTIVE

    def reference(self, t: float) -> np.ndarray:
        """Where the show has every drone at time ``t`` s: (N, 3) m, world."""
        return self.plan.timeline.sample(np.array([t], dtype=np.float64))[0][0]

    def scene_at(self, t: float) -> int:
        """The (1-based) scene playing at time ``t`` s."""
        for scene in self.plan.scenes:
            if t < scene.end_s - 1e-9:
                return scene.index
        return self.plan.scenes[-1].index

    def play(self, now_s: float, emit: Emit) -> None:
        """Start (or resume) from ``t``: rejoin, then play. A finished show starts over.
        Raises `InvalidInput` for a show that did not validate (nothing is flown)."""
        if not self.report.get("valid"):
            problems = "; ".join(self.report.get("problems", [])) or "it did not validate"
            raise InvalidInput(f"not flown: the show is not valid ({problems})")
        if self.status == "done":
            self.t = 0.0
        self.status, self._rejoin_began, self._scene = "rejoining", now_s, 0
        self.message = f"rejoining the show at t = {self.t:.1f} s"
        emit("show_play", f"show '{self.plan.spec.name}' from t = {self.t:.1f} s",
             show=self.plan.spec.name, show_t=self.t)

    def pause(self, emit: Emit) -> np.ndarray | None:
        """Stop the clock; the goals to hold (p_ref(t), (N, 3) m), None if not flying."""
        if not self.active:
            return None
        self.status, self.message = "paused", f"paused at t = {self.t:.1f} s"
        emit("show_pause", self.message, show=self.plan.spec.name, show_t=self.t)
        return self.reference(self.t)

    def seek(self, t: object, emit: Emit) -> np.ndarray | None:
        """Move the clock to ``t`` s (clipped to the show); a playing show pauses first at
        its current time (returns those goals to hold; None if it was not flying)."""
        if isinstance(t, bool) or not isinstance(t, int | float) or not np.isfinite(t):
            raise InvalidInput(f"t must be a number of seconds, got {t!r}")
        held = self.pause(emit)
        self.t = float(np.clip(t, 0.0, self.duration_s))
        if self.status == "done":
            self.status = "paused"
        self.message = f"{self.status} at t = {self.t:.1f} s"
        return held

    def stop(self, reason: str, emit: Emit) -> np.ndarray | None:
        """End the show (a newer command, stop all, a reset); the goals to hold (p_ref(t))
        if it was flying, else None."""
        held = self.reference(self.t) if self.active else None
        if self.status not in ("stopped", "done") or held is not None:
            self.status, self.message = "stopped", reason
            emit("show_stopped", reason, show=self.plan.spec.name, show_t=self.t)
        return held

    def goals(self, positions: np.ndarray, tolerance_m: float, dt: float, kp: float,
              now_s: float, emit: Emit) -> np.ndarray | None:
        """This tick's goals (N, 3) m while rejoining or playing (None otherwise);
        positions: (N, 3) m now. Advances the clock by dt while playing."""
        if self.status == "rejoining":
            target = self.reference(self.t)
            error = float(np.linalg.norm(positions - target, axis=1).max(initial=0.0))
            if error > tolerance_m:
                if now_s - self._rejoin_began < REJOIN_LIMIT_S:
                    return target
                self.status = "stopped"
                self.message = (f"stopped: the swarm did not reach its show positions within "
                                f"{REJOIN_LIMIT_S:g} s (max error {error:.2f} m) · holding")
                emit("show_stopped", self.message, show=self.plan.spec.name, show_t=self.t)
                return positions.copy()
            self.status, self.message = "playing", f"playing from t = {self.t:.1f} s"
        if self.status != "playing":
            return None
        return self._advance(positions, dt, kp, emit)

    def _advance(self, positions: np.ndarray, dt: float, kp: float, emit: Emit) -> np.ndarray:
        reference = self.plan.timeline.sample(np.array([self.t, self.t + dt]))[0]
        self.error_max_m = float(np.linalg.norm(positions - reference[0], axis=1).max())
        scene = self.scene_at(self.t)
        if scene != self._scene:
            self._scene = scene
            command = self.plan.scenes[scene - 1].command
            emit("show_scene", f"show scene {scene} at t = {self.t:.1f} s: {command}",
                 command=command, scene=scene, show_t=self.t)
        self.t = min(self.t + dt, self.duration_s)
        if self.t >= self.duration_s - 1e-9:
            self.t, self.status = self.duration_s, "done"
            self.message = f"done: {len(self.plan.scenes)} scenes in {self.duration_s:.1f} s"
            emit("show_done", self.message, show=self.plan.spec.name)
            return self.reference(self.duration_s)
        return lead_goals(reference, dt, kp)[0]

    def ahead(self, points: int, at: float | None = None) -> np.ndarray:
        """Each drone's planned path over the `AHEAD_S` s after ``at`` s (default: the
        clock): (N, points, 3) m."""
        start = self.t if at is None else at
        times = start + np.linspace(AHEAD_S / points, AHEAD_S, points)
        return np.swapaxes(self.plan.timeline.sample(np.minimum(times, self.duration_s))[0],
                           0, 1)

    def to_frame(self) -> dict[str, Any]:
        """What each stream frame says of the show (JSON-able)."""
        return {"version": self.version, "name": self.plan.spec.name, "status": self.status,
                "message": self.message, "t": round(self.t, 3),
                "duration_s": round(self.duration_s, 3), "scene": self.scene_at(self.t),
                "scenes": len(self.plan.scenes), "valid": bool(self.report.get("valid")),
                "drones": self.n, "error_max_m": None if self.error_max_m is None
                else round(self.error_max_m, 3)}
