"""MemoryRecorder, RollingRecorder, MultiRecorder and Recording: shapes, growth, snapshots."""

import math

import numpy as np
import pytest

from skysim.errors import InvalidInput
from skysim.telemetry import MemoryRecorder, MultiRecorder, Recording, RollingRecorder
from skysim.types import Event, SwarmState


def _tick(recorder, k, n=4, dt=0.05, events=(), active=None):
    positions = np.full((n, 3), float(k)) + np.arange(n)[:, None]
    velocities = np.full((n, 3), 0.1 * k)
    state = SwarmState(positions, velocities, k * dt)
    recorder.record(k * dt, state, positions + 1.0, velocities * 2.0, events, active, 0.5 * k)


def test_shapes_values_and_growth_past_capacity():
    recorder = MemoryRecorder(capacity=2)
    event = Event(0.1, "plan_applied", "go", {"command": "go"})
    for k in range(37):
        _tick(recorder, k, events=(event,) if k == 2 else ())
    rec = recorder.recording()
    assert recorder.ticks == 37 and rec.ticks == 37 and rec.n == 4
    assert rec.times.shape == (37,) and rec.filter_ms.shape == (37,)
    for name in ("positions", "velocities", "goals", "commands"):
        assert getattr(rec, name).shape == (37, 4, 3)
    assert rec.active.shape == (37, 4) and rec.active.dtype == bool and not rec.active.any()
    assert rec.positions[36, 3, 0] == 36 + 3
    np.testing.assert_allclose(rec.goals, rec.positions + 1.0)
    np.testing.assert_allclose(rec.commands[10], np.full((4, 3), 2.0))
    assert rec.filter_ms[4] == 2.0
    assert rec.events == (event,)
    assert rec.dt == pytest.approx(0.05)


def test_capacity_doubles_rather_than_growing_per_tick():
    recorder = MemoryRecorder(capacity=1)
    for k in range(1000):
        _tick(recorder, k, n=2)
    assert recorder._capacity == 1024  # amortised doubling: 10 reallocations for 1000 ticks


def test_recording_is_a_read_only_snapshot():
    recorder = MemoryRecorder(capacity=4)
    for k in range(3):
        _tick(recorder, k)
    before = recorder.recording()
    for k in range(3, 20):
        _tick(recorder, k)
    assert before.ticks == 3 and before.positions[2, 0, 0] == 2.0
    with pytest.raises(ValueError):
        before.positions[0, 0, 0] = 99.0
    assert recorder.recording().ticks == 20


def test_active_mask_and_default_filter_time():
    recorder = MemoryRecorder()
    state = SwarmState.at_rest(np.zeros((3, 3)))
    recorder.record(0.0, state, np.zeros((3, 3)), np.zeros((3, 3)), (),
                    np.array([True, False, True]))
    recorder.record(0.05, state, np.zeros((3, 3)), np.zeros((3, 3)))
    rec = recorder.recording()
    assert rec.active.tolist() == [[True, False, True], [False, False, False]]
    assert math.isnan(rec.filter_ms[1])


def test_changing_drone_count_is_refused():
    recorder = MemoryRecorder()
    _tick(recorder, 0, n=3)
    with pytest.raises(InvalidInput, match="3"):
        _tick(recorder, 1, n=4)


def test_empty_recording_and_float32_storage():
    assert MemoryRecorder().recording().ticks == 0
    assert MemoryRecorder()  # truthy while empty, so `recorder or MemoryRecorder()` keeps it
    recorder = MemoryRecorder(dtype=np.float32)
    _tick(recorder, 1)
    assert recorder.recording().positions.dtype == np.float32


def test_multi_recorder_fans_out_every_tick():
    first, second = MemoryRecorder(), MemoryRecorder()
    multi = MultiRecorder(first, second)
    for k in range(5):
        _tick(multi, k, active=np.ones(4, bool))
    for recorder in (first, second):
        rec = recorder.recording()
        assert rec.ticks == 5 and rec.active.all() and rec.filter_ms[2] == 1.0


def test_from_arrays_fills_defaults():
    times = np.arange(5) * 0.1
    positions = np.zeros((5, 2, 3))
    positions[:, 0, 0] = times * 2.0
    rec = Recording.from_arrays(times, positions)
    np.testing.assert_allclose(rec.velocities[:, 0, 0], 2.0)
    np.testing.assert_allclose(rec.goals[0], positions[-1])
    assert rec.n == 2 and rec.ticks == 5 and not rec.active.any()
    with pytest.raises(InvalidInput):
        Recording.from_arrays(times, np.zeros((4, 2, 3)))


def test_rolling_recorder_keeps_the_latest_window_in_order():
    recorder = RollingRecorder(5, max_events=2)
    events = [Event(0.05 * k, "note", str(k)) for k in range(4)]
    for k in range(13):
        _tick(recorder, k, events=events[k:k + 1] if k < 4 else ())
    rec = recorder.recording()
    assert rec.ticks == 5 and recorder.ticks == 13 and recorder.dropped_ticks == 8
    np.testing.assert_allclose(rec.times, np.arange(8, 13) * 0.05)
    assert rec.positions[:, 0, 0].tolist() == [8.0, 9.0, 10.0, 11.0, 12.0]
    assert rec.filter_ms.tolist() == [4.0, 4.5, 5.0, 5.5, 6.0]
    assert [e.message for e in rec.events] == ["2", "3"] and recorder.dropped_events == 2
    _tick(recorder, 13)
    assert rec.positions[0, 0, 0] == 8.0  # a copy: later ticks do not alter it
    assert recorder.recording().positions[0, 0, 0] == 9.0


def test_rolling_recorder_before_the_window_fills_and_empty():
    assert RollingRecorder(4).recording().ticks == 0
    recorder = RollingRecorder(1000)
    for k in range(3):
        _tick(recorder, k)
    rec = recorder.recording()
    assert rec.ticks == 3 and rec.positions[:, 0, 0].tolist() == [0.0, 1.0, 2.0]
    assert recorder.dropped_ticks == 0 and recorder.dropped_events == 0


def test_rolling_window_in_drone_ticks_is_fixed_by_the_first_tick():
    recorder = RollingRecorder(max_drone_ticks=20, dtype=np.float32)
    for k in range(3000):  # the buffers grow by doubling up to the window, then stay
        _tick(recorder, k, n=4)
    rec = recorder.recording()
    assert rec.ticks == 5 and rec.positions.dtype == np.float32
    assert rec.times[-1] == pytest.approx(2999 * 0.05)
    with pytest.raises(InvalidInput, match="4"):
        _tick(recorder, 1, n=3)


@pytest.mark.parametrize("kwargs", [{"max_ticks": 0}, {"max_drone_ticks": -5},
                                    {"max_ticks": 3, "max_drone_ticks": 30},
                                    {"max_ticks": 2.5}])
def test_rolling_recorder_refuses_bad_windows(kwargs):
    with pytest.raises(InvalidInput, match="max_"):
        RollingRecorder(**kwargs)
