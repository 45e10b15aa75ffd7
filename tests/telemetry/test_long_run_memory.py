"""Long flights stay in bounded memory: resident memory stops growing once the bounded
recorders are full (an unbounded MemoryRecorder would take ~97 B per drone-tick: ~970 MB
for the 10^5 ticks at N = 100 flown here)."""

import os

import numpy as np

from skysim.config import Config
from skysim.control.session import Session
from skysim.run import RunRecorder
from skysim.telemetry import RollingRecorder

N = 100


def _resident_mb() -> float:
    """This process's resident memory now, MB (/proc/self/statm)."""
    with open("/proc/self/statm") as statm:
        return int(statm.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


def _fly(session: Session, ticks: int, start: int = 0) -> None:
    """Tick ``session``, moving the swarm between two layouts every 1000 ticks (each move
    a plan event, as a live command would leave)."""
    home = session.state.positions.copy()
    away = home + np.array([1.0, 0.5, 0.3])
    for k in range(start, start + ticks):
        if k % 1000 == 0:
            session.goals = away if (k // 1000) % 2 else home
            session.emit("plan_applied", "move", command="move")
        session.tick()


def test_a_rolling_recorder_flies_1e5_ticks_of_100_drones_in_flat_memory():
    config = Config(seed=0, filter="none")  # kinematic backend, passthrough filter
    recorder = RollingRecorder(max_drone_ticks=200_000, max_events=50)  # 2000 ticks
    session = Session(config, N, recorder=recorder)
    _fly(session, 5_000)  # warm-up: the window is full, the buffers at their size
    before = _resident_mb()
    _fly(session, 95_000, start=5_000)
    growth = _resident_mb() - before
    assert recorder.ticks == 100_000 and recorder.recording().ticks == 2_000
    assert recorder.dropped_events == 50
    assert growth < 200, f"resident memory grew {growth:.0f} MB"


def test_a_long_run_streams_its_metrics_in_flat_memory():
    config = Config(seed=0, filter="none")
    recorder = RunRecorder(config.sim, config.apf, max_drone_ticks=200_000)
    session = Session(config, N, recorder=recorder)
    _fly(session, 5_000)  # warm-up: past the limit, thinned, measured as it flies
    before = _resident_mb()
    _fly(session, 15_000, start=5_000)
    growth = _resident_mb() - before
    metrics = recorder.metrics()
    assert recorder.thinned and recorder.recording().ticks <= 2_001
    assert metrics["ticks"] == 20_000 and len(metrics["segments"]) == 20
    assert growth < 60, f"resident memory grew {growth:.0f} MB"  # a whole run: ~150 MB
