"""Recording off the loop: a Recorder whose ticks are written by a thread of its own.

Writing a tick of an MCAP recording costs a few ms, but every chunk's end costs tens of
ms more (compressing ~1 s of flight and writing its index: ~50 ms at N = 1000 on a busy
core). In a wall-clock loop (the ROS 2 bridge) that is a tick the drones hear nothing.
`BackgroundRecorder` takes a copy of each tick and hands it to a writer thread; the loop
only pays for the copy. Compression runs in C outside the GIL, and the interpreter
switches threads every few ms, so the loop keeps its period while a chunk is written.

Nothing is dropped: the queue is unbounded (the writer keeps up on average: ~3 ms a tick
at N = 1000 against a 50 ms period), and `close` writes every queued tick before closing
the inner recorder. A writer that raises stops writing; `close` raises its error.
"""

from __future__ import annotations

import math
import queue
import threading
from collections.abc import Sequence
from dataclasses import replace
from typing import Any

import numpy as np

from skysim.telemetry.recorder import Recorder
from skysim.types import Event, SwarmState

_STOP = object()


class BackgroundRecorder:
    """Forwards every tick to ``inner`` from a writer thread (see the module docstring)."""

    def __init__(self, inner: Recorder, name: str = "recorder") -> None:
        self.inner = inner
        self.error: BaseException | None = None
        self._ticks: queue.SimpleQueue[Any] = queue.SimpleQueue()
        self._thread = threading.Thread(target=self._write, name=f"skysim-{name}", daemon=True)
        self._thread.start()
        self.closed = False

    def record(self, t: float, state: SwarmState, goals: np.ndarray, cmds: np.ndarray,
               events: Sequence[Event] = (), active: np.ndarray | None = None,
               filter_ms: float = math.nan) -> None:
        """Queue a copy of the tick (shapes as `Recorder.record`)."""
        if self.closed or self.error is not None:
            return
        self._ticks.put((t, _copy_state(state), np.array(goals), np.array(cmds),
                         tuple(events), None if active is None else np.array(active),
                         filter_ms))

    def _write(self) -> None:
        while (tick := self._ticks.get()) is not _STOP:
            if self.error is None:
                try:
                    self.inner.record(*tick)
                except BaseException as error:  # kept for close(): the thread must not die
                    self.error = error

    def close(self) -> None:
        """Write every queued tick, stop the thread, close ``inner`` (idempotent); raises
        the writer's error if it had one."""
        if not self.closed:
            self.closed = True
            self._ticks.put(_STOP)
            self._thread.join()
            close = getattr(self.inner, "close", None)
            if close is not None:
                close()
        if self.error is not None:
            raise self.error


def _copy_state(state: SwarmState) -> SwarmState:
    """The state with its arrays copied (a backend may reuse its buffers next tick)."""
    def copied(array: np.ndarray | None) -> np.ndarray | None:
        return None if array is None else np.array(array)

    return replace(state, positions=np.array(state.positions),
                   velocities=np.array(state.velocities),
                   orientations=copied(state.orientations),
                   uncertainty_m=copied(state.uncertainty_m))
