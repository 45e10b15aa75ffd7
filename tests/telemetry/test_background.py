"""Recording off the loop: every tick reaches the inner recorder, in order and as it was
when recorded, however slow the inner recorder is; its errors are not lost."""

from __future__ import annotations

import time

import numpy as np
import pytest

from skysim.telemetry.background import BackgroundRecorder
from skysim.telemetry.recorder import MemoryRecorder
from skysim.types import Event, SwarmState


class Slow:
    """An inner recorder that takes ``delay_s`` a tick and may fail on one."""

    def __init__(self, delay_s: float = 0.0, fail_at: int | None = None) -> None:
        self.delay_s, self.fail_at = delay_s, fail_at
        self.times: list[float] = []
        self.closed = False

    def record(self, t, state, goals, cmds, events=(), active=None, filter_ms=float("nan")):
        time.sleep(self.delay_s)
        if self.fail_at is not None and len(self.times) == self.fail_at:
            raise OSError("disk full")
        self.times.append(t)

    def close(self) -> None:
        self.closed = True


def test_every_tick_arrives_in_order_as_it_was_when_recorded():
    memory = MemoryRecorder()
    background = BackgroundRecorder(memory)
    positions = np.zeros((4, 3))
    for k in range(50):
        positions[:, 0] = k  # the loop reuses its buffer
        state = SwarmState(positions, np.zeros((4, 3)), time_s=k * 0.05)
        events = [Event(k * 0.05, "note", f"tick {k}")] if k % 10 == 0 else []
        background.record(k * 0.05, state, positions + 1, positions * 0, events)
    background.close()
    recording = memory.recording()
    assert recording.ticks == 50
    np.testing.assert_array_equal(recording.positions[:, 0, 0], np.arange(50))
    np.testing.assert_array_equal(recording.goals[:, 0, 0], np.arange(50) + 1)
    assert [e.message for e in recording.events] == [f"tick {k}" for k in range(0, 50, 10)]


def test_a_slow_writer_never_slows_the_loop_and_close_waits_for_it():
    inner = Slow(delay_s=0.05)
    background = BackgroundRecorder(inner)
    state = SwarmState(np.zeros((2, 3)), np.zeros((2, 3)))
    began = time.perf_counter()
    for k in range(10):
        background.record(float(k), state, np.zeros((2, 3)), np.zeros((2, 3)))
    assert time.perf_counter() - began < 0.25  # the writer needs 0.5 s for these
    background.close()
    assert inner.times == [float(k) for k in range(10)] and inner.closed


def test_a_writer_error_stops_writing_and_is_raised_at_close():
    inner = Slow(fail_at=3)
    background = BackgroundRecorder(inner)
    state = SwarmState(np.zeros((2, 3)), np.zeros((2, 3)))
    for k in range(6):
        background.record(float(k), state, np.zeros((2, 3)), np.zeros((2, 3)))
    with pytest.raises(OSError, match="disk full"):
        background.close()
    assert inner.times == [0.0, 1.0, 2.0] and inner.closed
