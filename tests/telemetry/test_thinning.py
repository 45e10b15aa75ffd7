"""ThinningRecorder: a whole run thinned in time, in bounded memory."""

import numpy as np
import pytest

from skysim.errors import InvalidInput
from skysim.telemetry import MemoryRecorder, ThinningRecorder
from skysim.types import Event, SwarmState


def _tick(recorder, k, n=3):
    positions = np.full((n, 3), float(k))
    state = SwarmState(positions, positions * 0.5, 0.05 * k)
    events = (Event(0.05 * k, "note", str(k)),) if k % 100 == 0 else ()
    recorder.record(0.05 * k, state, positions + 1.0, positions * 2.0, events,
                    np.full(n, k % 2 == 0), float(k))


def test_every_tick_is_kept_until_full_like_a_memory_recorder():
    thinning, memory = ThinningRecorder(50), MemoryRecorder()
    for k in range(50):
        _tick(thinning, k)
        _tick(memory, k)
    assert thinning.stride == 1 and thinning.full
    ours, theirs = thinning.recording(), memory.recording()
    for name in ("times", "positions", "velocities", "goals", "commands", "active",
                 "filter_ms"):
        np.testing.assert_array_equal(getattr(ours, name), getattr(theirs, name))
    assert ours.events == theirs.events


@pytest.mark.parametrize("limit", [2, 7, 50, 64])
def test_beyond_full_it_keeps_multiples_of_a_doubling_stride_and_the_latest(limit):
    recorder = ThinningRecorder(limit)
    for k in range(1001):
        _tick(recorder, k)
        rec = recorder.recording()
        kept = np.arange(0, k + 1, recorder.stride)
        expected = kept if kept[-1] == k else np.append(kept, k)
        assert rec.positions[:, 0, 0].tolist() == expected.tolist()
        assert rec.ticks <= limit + 1
    np.testing.assert_array_equal(rec.goals[:, 1, 2], expected + 1.0)
    np.testing.assert_array_equal(rec.active[:, 0], expected % 2 == 0)
    np.testing.assert_array_equal(rec.filter_ms, expected)
    assert [e.message for e in rec.events] == [str(k) for k in range(0, 1001, 100)]
    assert recorder.ticks == 1001 and recorder.stride >= 1001 // limit // 2


def test_window_in_drone_ticks_and_bad_limits():
    recorder = ThinningRecorder(max_drone_ticks=30)  # 10 ticks of 3 drones
    for k in range(100):
        _tick(recorder, k)
    assert recorder.recording().ticks <= 11 and recorder.stride == 16
    assert ThinningRecorder(4).recording().ticks == 0
    with pytest.raises(InvalidInput, match="max_ticks"):
        ThinningRecorder(1)
