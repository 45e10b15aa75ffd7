"""MetricsAccumulator and RunRecorder: a run measured as it flies gives compute_metrics'
numbers, in memory that does not hold the run."""

import json

import numpy as np
import pytest

from skysim.config import Config
from skysim.control.session import Session
from skysim.run import RunRecorder, fly_and_report
from skysim.scenario import Step
from skysim.telemetry import MemoryRecorder, MetricsAccumulator, MultiRecorder, compute_metrics
from skysim.telemetry import metrics as metrics_module
from skysim.telemetry.mcap_recorder import mcap_available

FLIGHTS = {  # n, filter, commands: separation, collisions, landing, a refusal, KD-tree
    "circle": (10, "apf", ["form a circle of radius 2 m at height 2 m"]),
    "pile-up": (8, "none", ["all drones converge to one point"]),
    "refused-then-land": (3, "apf", ["form a triangle at height 2m centered at zero",
                                     "form a circle of radius 30 m", "land"]),
    "kd-tree": (210, "apf", ["move 0.3 m up"]),
}


@pytest.fixture(scope="module", params=sorted(FLIGHTS))
def flown(request):
    """One flight recorded whole, measured as it flew (chunks of 13 ticks) and kept by a
    RunRecorder whose limit is a tenth of the flight."""
    n, name, commands = FLIGHTS[request.param]
    config = Config(seed=2, filter=name)
    saved, metrics_module.CHUNK_DRONE_TICKS = metrics_module.CHUNK_DRONE_TICKS, 13 * n
    try:
        whole, accumulator = MemoryRecorder(), MetricsAccumulator(config.sim, config.apf)
        bounded = RunRecorder(config.sim, config.apf, max_drone_ticks=12 * n)
        session = Session(config, n, recorder=MultiRecorder(whole, accumulator, bounded))
        for command in commands:
            session.command(command, 30.0)
        expected = compute_metrics(whole.recording(), config.sim, config.apf)
        return whole.recording(), expected, accumulator.metrics(), bounded
    finally:
        metrics_module.CHUNK_DRONE_TICKS = saved


def test_the_flights_exercise_what_they_are_named_for(flown):
    recording, expected, _, _ = flown
    assert recording.ticks > 40
    if recording.n == 8:
        assert expected["collisions"] == 28
    if recording.n == 3:
        assert [s["outcome"] for s in expected["segments"]] == ["applied", "rejected",
                                                                "applied"]


def test_accumulated_metrics_equal_compute_metrics_exactly(flown):
    _, expected, accumulated, _ = flown
    assert accumulated == expected


def test_run_recorder_beyond_its_limit_thins_and_measures_every_tick(flown):
    recording, expected, _, bounded = flown
    metrics = bounded.metrics()
    memory = metrics.pop("memory")
    assert bounded.thinned and memory["recording_stride_ticks"] == bounded.stride > 1
    got, want = metrics.pop("intervention_mps"), expected.pop("intervention_mps")
    assert metrics == expected
    assert got["max"] == want["max"] and got["mean"] == pytest.approx(want["mean"], 1e-12)
    for key in ("p50", "p99"):
        assert got[key] == pytest.approx(want[key], rel=1e-4, abs=1e-9)
    thinned = bounded.recording()
    assert thinned.ticks == memory["recording_ticks"] <= 13
    kept = np.arange(0, recording.ticks, bounded.stride)
    np.testing.assert_array_equal(thinned.times[:kept.size], recording.times[kept])
    np.testing.assert_array_equal(thinned.positions[-1], recording.positions[-1])
    assert thinned.events == recording.events


def test_below_its_limit_a_run_recorder_is_the_whole_run():
    config = Config(seed=1)
    whole, bounded = MemoryRecorder(), RunRecorder(config.sim, config.apf)
    session = Session(config, 5, recorder=MultiRecorder(whole, bounded))
    session.command("form a circle of radius 2 m at height 2 m", 20.0)
    assert not bounded.thinned and bounded.accumulator is None
    np.testing.assert_array_equal(bounded.recording().positions, whole.recording().positions)
    assert bounded.metrics() == compute_metrics(whole.recording(), config.sim, config.apf)


@pytest.mark.skipif(not mcap_available(), reason="needs the mcap extra")
def test_a_long_run_report_says_what_it_thinned_and_the_mcap_has_every_tick(tmp_path):
    from skysim.telemetry.mcap_reader import read_run

    steps = [Step("Form a triangle at height 2m centered at zero.", 30.0)]
    result = fly_and_report(Config(seed=3), 3, steps, tmp_path, plots=False,
                            max_drone_ticks=90)
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    stride = metrics["memory"]["recording_stride_ticks"]
    assert stride > 1 and metrics["trajectory_csv_stride_ticks"] == stride
    assert result.recording.ticks == metrics["memory"]["recording_ticks"] <= 31
    rows = (tmp_path / "trajectory.csv").read_text().splitlines()
    assert len(rows) == 1 + 3 * result.recording.ticks
    assert read_run(tmp_path / "recording.mcap").recording.ticks == metrics["ticks"]
