"""The odometry watchdog: which drones' data is too old to steer on, and the news of it.

Each check takes the wall-clock arrival time of every drone's latest odometry
(``received_s`` (N,) s, `time.monotonic()`, stamped by the link) and the time now. A drone
whose odometry is older than ``stale_s`` is stale: the backend commands it zero velocity
and reports ``uncertainty_m`` = v_max x age for it, so the safety filter keeps its
neighbours that much further away (`skysim.safety.uncertainty`). Transitions are events:
"odom_stale" (drones that just went stale; ``all`` when none is left fresh, and then every
drone is commanded zero) and "odom_resumed" (drones whose data came back).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

Emit = Callable[..., object]
"""``emit(kind, message, **data)``, as `skysim.control.session.Session.emit`."""


class OdomWatchdog:
    """Stale-odometry bookkeeping for drones ``names``; see the module docstring.

    age_s: (N,) s, the age of each drone's latest odometry at the last `check`;
    stale: (N,) bool, age_s > stale_s there.
    """

    def __init__(self, names: Sequence[str], stale_s: float, v_max: float, emit: Emit) -> None:
        self.names = list(names)
        self.stale_s, self.v_max, self.emit = float(stale_s), float(v_max), emit
        self.age_s = np.zeros(len(self.names))
        self.stale = np.zeros(len(self.names), dtype=bool)
        self._since = np.zeros(len(self.names))  # arrival time of the last data before a gap

    def check(self, received_s: np.ndarray, now: float) -> np.ndarray:
        """Update ages and stale flags from received_s (N,) s at wall time now, s; emit
        the transitions. Returns the (N,) bool stale mask."""
        received = np.asarray(received_s, dtype=np.float64)
        self.age_s = np.maximum(now - received, 0.0)
        stale = self.age_s > self.stale_s
        went, back = stale & ~self.stale, ~stale & self.stale
        was_all = bool(self.stale.all())
        self._since[went] = received[went]
        self.stale = stale
        if back.any():
            self._resumed(back, received, was_all)
        if went.any():
            self._went_stale(went)
        return stale

    def uncertainty_m(self) -> np.ndarray | None:
        """(N,) m, v_max x age for stale drones and 0 for the others; None if none is."""
        if not self.stale.any():
            return None
        return np.where(self.stale, self.v_max * self.age_s, 0.0)

    def _went_stale(self, went: np.ndarray) -> None:
        drones = np.flatnonzero(went)
        names = [self.names[i] for i in drones]
        ages = [round(float(self.age_s[i]), 3) for i in drones]
        everyone = bool(self.stale.all())
        if everyone:
            message = (f"odometry stale on all {len(self.names)} drones (none for more than "
                       f"{self.stale_s:g} s): commanding zero velocity to every drone until "
                       "it returns")
        else:
            message = (f"odometry stale on {', '.join(names)} ({max(ages):.2f} s old, limit "
                       f"{self.stale_s:g} s): commanding zero velocity there; neighbours keep "
                       f"{self.v_max:g} m/s x its age further away")
        self.emit("odom_stale", message, drones=names, indices=drones.tolist(), age_s=ages,
                  all=everyone, odom_stale_s=self.stale_s)

    def _resumed(self, back: np.ndarray, received: np.ndarray, was_all: bool) -> None:
        drones = np.flatnonzero(back)
        names = [self.names[i] for i in drones]
        gaps = [round(float(received[i] - self._since[i]), 3) for i in drones]
        resume = "; resuming control" if was_all else ""
        self.emit("odom_resumed", f"odometry back on {', '.join(names)} after a "
                  f"{max(gaps):.2f} s gap{resume}", drones=names, indices=drones.tolist(),
                  gap_s=gaps, was_all=was_all)
