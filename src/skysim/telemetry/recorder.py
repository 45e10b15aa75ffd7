"""Recording a run: the Recorder seam, in-memory recorders and the `Recording` they return.

The control loop calls ``recorder.record(...)`` once per tick (20 Hz by default). The
in-memory recorders write into preallocated numpy buffers, so a tick costs a few
``(N, 3)`` copies and no per-tick Python objects besides the events.

Memory: 4 arrays x 3 floats + 1 bool per drone per tick, i.e. ~97 B/drone/tick at float64
(N=1000 for 10^4 ticks is ~1 GB; pass ``dtype=np.float32`` to halve it). `MemoryRecorder`
keeps the whole run (buffers double when full); for loops that run for ever,
`RollingRecorder` keeps a fixed window of the latest ticks and events
(`skysim.telemetry.thinning.ThinningRecorder`: the whole run thinned in time).
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from skysim.errors import InvalidInput
from skysim.types import Event, SwarmState

_VECTOR_FIELDS = ("positions", "velocities", "goals", "commands")
WINDOW_DRONE_TICKS = 2_000_000
"""Default size of the bounded recorders, drone-ticks (~190 MB at float64, ~100 MB at
float32): 10^4 ticks (8 min at 20 Hz) at N = 200, 2 h at N = 10."""


class Recorder(Protocol):
    """Receives one call per control tick."""

    def record(self, t: float, state: SwarmState, goals: np.ndarray, cmds: np.ndarray,
               events: Sequence[Event] = (), active: np.ndarray | None = None,
               filter_ms: float = math.nan) -> None:
        """t: s; state: the swarm after/at this tick; goals: (N, 3) m, world; cmds: (N, 3)
        m/s, the filtered commands sent; events: what happened since the last tick;
        active: (N,) bool, True where the filter changed drone i's command; filter_ms: the
        filter's compute time this tick, ms."""
        ...


@dataclass(frozen=True)
class Recording:
    """A whole run as arrays (T ticks, N drones), world frame (X forward, Y left, Z up).

    times: (T,) s. positions: (T, N, 3) m. velocities: (T, N, 3) m/s. goals: (T, N, 3) m,
    the goals in force at each tick. commands: (T, N, 3) m/s, the filtered commands sent.
    active: (T, N) bool, the filter changed drone i's command. filter_ms: (T,) ms, NaN where
    unknown. events: every event, in the order recorded.
    """

    times: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    goals: np.ndarray
    commands: np.ndarray
    active: np.ndarray
    filter_ms: np.ndarray
    events: tuple[Event, ...] = ()

    @property
    def n(self) -> int:
        """Number of drones (0 for an empty recording)."""
        return int(self.positions.shape[1]) if self.positions.ndim == 3 else 0

    @property
    def ticks(self) -> int:
        """Number of ticks T."""
        return int(self.times.shape[0])

    @property
    def dt(self) -> float:
        """Median control period, s (NaN with fewer than two ticks)."""
        return float(np.median(np.diff(self.times))) if self.ticks > 1 else math.nan

    @classmethod
    def empty(cls, events: Sequence[Event] = ()) -> Recording:
        """A recording of no ticks (and no drones)."""
        vectors = np.zeros((0, 0, 3))
        return cls(np.zeros(0), vectors, vectors, vectors, vectors, np.zeros((0, 0), bool),
                   np.zeros(0), tuple(events))

    @classmethod
    def from_arrays(cls, times: Any, positions: Any, *, velocities: Any = None,
                    goals: Any = None, commands: Any = None, active: Any = None,
                    filter_ms: Any = None, events: Sequence[Event] = ()) -> Recording:
        """Build a recording from arrays (tests, imports). Missing velocities are finite
        differences of positions; missing goals are the final positions; missing commands
        are the velocities; missing active is all False; missing filter_ms is NaN."""
        times = np.asarray(times, dtype=np.float64).reshape(-1)
        positions = np.asarray(positions, dtype=np.float64)
        if positions.ndim != 3 or positions.shape[2] != 3 or positions.shape[0] != times.size:
            raise InvalidInput(f"positions must have shape (T={times.size}, N, 3), "
                               f"got {positions.shape}")
        if velocities is None:
            velocities = (np.gradient(positions, times, axis=0) if times.size > 1
                          else np.zeros_like(positions))
        goals = np.broadcast_to(positions[-1:] if goals is None else goals, positions.shape)
        commands = velocities if commands is None else commands
        active = np.zeros(positions.shape[:2], bool) if active is None else active
        filter_ms = np.full(times.size, math.nan) if filter_ms is None else filter_ms
        return cls(times, positions, np.asarray(velocities, np.float64),
                   np.asarray(goals, np.float64), np.asarray(commands, np.float64),
                   np.asarray(active, bool), np.asarray(filter_ms, np.float64), tuple(events))


class BufferedRecorder:
    """The base of the in-memory recorders: per-tick arrays (see `Recording`) for a swarm
    whose size N the first tick fixes, ``capacity`` ticks of room, and the events."""

    def __init__(self, capacity: int, dtype: Any) -> None:
        self._capacity = max(1, int(capacity))
        self._dtype = np.dtype(dtype)
        self._n: int | None = None
        self._buffers: dict[str, np.ndarray] = {}
        self._events: list[Event] | deque[Event] = []

    def _write(self, i: int, t: float, state: SwarmState, goals: np.ndarray,
               cmds: np.ndarray, active: np.ndarray | None, filter_ms: float) -> None:
        """Store one tick in row i (allocating the buffers on the first tick)."""
        n = state.n
        if self._n is None:
            self._n = n
            self._resize(self._first_capacity(n), slice(0, 0))
        elif n != self._n:
            raise InvalidInput(f"recorder got {n} drones, but the run started with {self._n}")
        b = self._buffers
        b["times"][i] = t
        b["positions"][i] = state.positions
        b["velocities"][i] = state.velocities
        b["goals"][i] = goals
        b["commands"][i] = cmds
        b["active"][i] = False if active is None else active
        b["filter_ms"][i] = filter_ms

    def _first_capacity(self, n: int) -> int:
        return self._capacity

    def _resize(self, capacity: int, rows: slice) -> None:
        """New buffers of ``capacity`` ticks starting with the old buffers' ``rows``."""
        self._capacity, n, old = capacity, self._n, self._buffers
        self._buffers = {"times": np.zeros(capacity)}
        for name in _VECTOR_FIELDS:
            self._buffers[name] = np.zeros((capacity, n, 3), self._dtype)
        self._buffers["active"] = np.zeros((capacity, n), bool)
        self._buffers["filter_ms"] = np.full(capacity, math.nan)
        for name, array in old.items():
            kept = array[rows]
            self._buffers[name][:len(kept)] = kept

    def _recording(self, rows: slice | np.ndarray) -> Recording:
        """The rows as a `Recording`: read-only views for a slice, copies for an index."""
        if self._n is None:
            return Recording.empty(self._events)
        arrays = {}
        for name, buffer in self._buffers.items():
            arrays[name] = buffer[rows]
            arrays[name].flags.writeable = False
        return Recording(**arrays, events=tuple(self._events))


class MemoryRecorder(BufferedRecorder):
    """Keeps the whole run in numpy buffers; ``recording()`` returns it as a `Recording`.

    capacity: initial number of ticks to allocate (grows by doubling).
    dtype: float dtype of the vector buffers (float64, or float32 to halve memory).
    """

    def __init__(self, capacity: int = 1024, dtype: Any = np.float64) -> None:
        super().__init__(capacity, dtype)
        self._size = 0

    # No __len__ on purpose: an empty recorder must stay truthy (`recorder or default`).
    @property
    def ticks(self) -> int:
        """Ticks recorded so far."""
        return self._size

    def record(self, t: float, state: SwarmState, goals: np.ndarray, cmds: np.ndarray,
               events: Sequence[Event] = (), active: np.ndarray | None = None,
               filter_ms: float = math.nan) -> None:
        """Append one tick; shapes as in `Recorder.record`. N is fixed by the first call."""
        if self._n is not None and self._size == self._capacity:
            self._resize(2 * self._capacity, slice(0, self._size))
        self._write(self._size, t, state, goals, cmds, active, filter_ms)
        self._events.extend(events)
        self._size += 1

    def recording(self) -> Recording:
        """The ticks so far as read-only views (no copy); later ticks do not alter it."""
        return self._recording(slice(0, self._size))


class RollingRecorder(BufferedRecorder):
    """Keeps the latest ticks of an endless run in a ring buffer, and the latest events.

    max_ticks: the window, ticks; or max_drone_ticks: the window in drone-ticks (the tick
    window is max_drone_ticks // N, at least 1, fixed by the first tick; default
    `WINDOW_DRONE_TICKS`). max_events: how many of the latest events are kept. dtype: as
    `MemoryRecorder`. The buffers grow by doubling up to the window and stay there: memory
    is flat however long the loop runs. ``dropped_ticks`` and ``dropped_events`` count
    what fell out of the window.
    """

    def __init__(self, max_ticks: int | None = None, *, max_drone_ticks: int | None = None,
                 max_events: int = 10_000, dtype: Any = np.float64) -> None:
        self._window = window_ticks(max_ticks, max_drone_ticks, least=1)
        super().__init__(min(1024, self._window or 1024), dtype)
        self._drone_ticks = max_drone_ticks or WINDOW_DRONE_TICKS
        self._events = deque(maxlen=max(0, int(max_events)))
        self._start = self._held = self.ticks = self._events_seen = 0

    @property
    def dropped_ticks(self) -> int:
        """Ticks recorded but no longer held."""
        return self.ticks - self._held

    @property
    def dropped_events(self) -> int:
        """Events recorded but no longer held."""
        return self._events_seen - len(self._events)

    def record(self, t: float, state: SwarmState, goals: np.ndarray, cmds: np.ndarray,
               events: Sequence[Event] = (), active: np.ndarray | None = None,
               filter_ms: float = math.nan) -> None:
        """Add one tick, overwriting the oldest once the window is full; shapes as in
        `Recorder.record`."""
        if self._n is not None and self._held == self._capacity < self._window:
            self._resize(min(2 * self._capacity, self._window), slice(0, self._held))
        full = self._n is not None and self._held == self._window
        self._write(self._start if full else self._held, t, state, goals, cmds, active,
                    filter_ms)
        if full:
            self._start = (self._start + 1) % self._window
        else:
            self._held += 1
        self.ticks += 1
        self._events.extend(events)
        self._events_seen += len(events)

    def recording(self) -> Recording:
        """The window, oldest tick first, and the kept events (a copy)."""
        return self._recording((self._start + np.arange(self._held)) % self._capacity)

    def _first_capacity(self, n: int) -> int:
        self._window = self._window or max(1, self._drone_ticks // n)
        return min(self._capacity, self._window)


def window_ticks(max_ticks: int | None, max_drone_ticks: int | None, least: int
                 ) -> int | None:
    """The window of a bounded recorder in ticks, or None when it is given in drone-ticks
    (it waits for N); checks that at most one is given, an integer >= ``least``."""
    if max_ticks is not None and max_drone_ticks is not None:
        raise InvalidInput("give max_ticks or max_drone_ticks, not both")
    for name, value in (("max_ticks", max_ticks), ("max_drone_ticks", max_drone_ticks)):
        if value is not None and (not isinstance(value, int) or value < least):
            raise InvalidInput(f"{name} must be an integer >= {least}, got {value!r}")
    return max_ticks


class MultiRecorder:
    """Fans each tick out to several recorders, in order."""

    def __init__(self, *recorders: Recorder) -> None:
        self.recorders: tuple[Recorder, ...] = recorders

    def record(self, t: float, state: SwarmState, goals: np.ndarray, cmds: np.ndarray,
               events: Sequence[Event] = (), active: np.ndarray | None = None,
               filter_ms: float = math.nan) -> None:
        """Forward the tick to every recorder."""
        for recorder in self.recorders:
            recorder.record(t, state, goals, cmds, events, active, filter_ms)
