"""A copy of a whole run, however long, in bounded memory: thinned in time as it grows."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from skysim.telemetry.recorder import (
    WINDOW_DRONE_TICKS,
    BufferedRecorder,
    Recording,
    window_ticks,
)
from skysim.types import Event, SwarmState


class ThinningRecorder(BufferedRecorder):
    """Keeps a whole run, however long, thinned in time to at most max_ticks ticks.

    Every tick is kept until the buffers are full; then every 2nd, then every 4th, ...
    (each time they fill, every other kept tick is dropped and the stride doubles: the kept
    ticks are those whose index is a multiple of ``stride``), and the latest tick always.
    Events are all kept. max_ticks / max_drone_ticks: as `RollingRecorder` (at least 2).
    """

    def __init__(self, max_ticks: int | None = None, *, max_drone_ticks: int | None = None,
                 dtype: Any = np.float64) -> None:
        self._limit = window_ticks(max_ticks, max_drone_ticks, least=2)
        super().__init__(min(1024, self._limit or 1024), dtype)
        self._drone_ticks = max_drone_ticks or WINDOW_DRONE_TICKS
        self.stride = 1
        self.ticks = self._held = 0
        self._latest_pending = False  # row _held holds the latest tick, not a kept one

    @property
    def full(self) -> bool:
        """True when the next kept tick makes it thin (and double the stride)."""
        return self._n is not None and self._held == self._limit

    def record(self, t: float, state: SwarmState, goals: np.ndarray, cmds: np.ndarray,
               events: Sequence[Event] = (), active: np.ndarray | None = None,
               filter_ms: float = math.nan) -> None:
        """Add one tick (kept if its index is a multiple of the stride, else held as the
        latest until the next); shapes as in `Recorder.record`."""
        keep = self.ticks % self.stride == 0
        if keep and self.full:
            self._halve()
            keep = self.ticks % self.stride == 0
        if self._n is not None and self._held == self._capacity:
            self._resize(min(2 * self._capacity, self._limit + 1), slice(0, self._held))
        self._write(self._held, t, state, goals, cmds, active, filter_ms)
        self._held += keep
        self._latest_pending = not keep
        self.ticks += 1
        self._events.extend(events)

    def recording(self) -> Recording:
        """The kept ticks and the latest: a copy while the latest is not a kept tick, else
        read-only views, which stay valid until the buffers next thin (in place, so that
        thinning needs no second copy): take it when the run is over, or copy it."""
        if self._latest_pending:
            return self._recording(np.arange(self._held + 1))
        return self._recording(slice(0, self._held))

    def _first_capacity(self, n: int) -> int:
        self._limit = self._limit or max(2, self._drone_ticks // n)
        return min(self._capacity, self._limit + 1)

    def _halve(self) -> None:
        """Keep rows 0, 2, 4, ... (in place) and double the stride."""
        kept = (self._held + 1) // 2
        for array in self._buffers.values():
            low = 1
            while low < kept:  # rows [low, 2 low) <- [2 low, 4 low) by 2: never overlapping
                high = min(2 * low, kept)
                array[low:high] = array[2 * low:2 * high:2]
                low = high
        self._held, self.stride = kept, 2 * self.stride
