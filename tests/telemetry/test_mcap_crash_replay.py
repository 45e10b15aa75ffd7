"""A killed run's recording reads back; Ctrl-C closes it; replay reproduces the run."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from mcap.exceptions import McapError
from mcap.reader import NonSeekingReader, make_reader
from mcap_ros2.decoder import DecoderFactory

from skysim.cli import main
from skysim.config import Config
from skysim.replay import replay, verify
from skysim.run import fly_and_report
from skysim.scenario import Step
from skysim.telemetry.mcap_reader import read_run
from skysim.telemetry.metrics import compute_metrics

CIRCLE = "Form a circle of radius 3m at height 2m centered at zero."


def _start_realtime_run(out: Path) -> subprocess.Popen:
    """A 30-drone run ticking on the wall clock (converging takes ~15 s)."""
    command = [sys.executable, "-m", "skysim", "run", CIRCLE, "--drones", "30", "--realtime",
               "--no-plots", "--out", str(out)]
    # As from a terminal: a test run started in the background (nohup, `&`) inherits SIGINT
    # ignored, and Python then never turns Ctrl-C into KeyboardInterrupt.
    return subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))


def _wait_for_bytes(path: Path, size: int, process: subprocess.Popen, limit_s: float = 30):
    give_up = time.monotonic() + limit_s
    while not (path.exists() and path.stat().st_size >= size):
        assert process.poll() is None, process.communicate()
        assert time.monotonic() < give_up, "the run wrote no chunks"
        time.sleep(0.05)


def _stop(process: subprocess.Popen) -> None:
    if process.poll() is None:
        process.kill()
    process.communicate(timeout=10)


def test_sigkilled_run_leaves_a_readable_recording(tmp_path):
    path = tmp_path / "recording.mcap"
    process = _start_realtime_run(tmp_path)
    try:
        _wait_for_bytes(path, 20_000, process)  # past the first completed chunks
        time.sleep(0.5)
        os.kill(process.pid, signal.SIGKILL)
        process.wait(timeout=10)
    finally:
        _stop(process)
    assert process.returncode == -signal.SIGKILL
    with path.open("rb") as handle, pytest.raises(McapError):  # no footer ...
        make_reader(handle).get_summary()
    decoded = []
    with path.open("rb") as handle:  # ... but reads every completed chunk in order
        try:
            for _, channel, _, msg in NonSeekingReader(
                    handle, decoder_factories=[DecoderFactory()]).iter_decoded_messages(
                        log_time_order=False):
                decoded.append((channel.topic, msg))
        except Exception:  # noqa: BLE001 - the torn last chunk
            pass
    assert any(topic == "/crazyflie30/odom" for topic, _ in decoded)
    run = read_run(path)
    assert not run.complete
    assert run.recording.n == 30 and run.recording.ticks >= 10
    assert np.isfinite(run.recording.positions).all()
    assert run.commands == [CIRCLE]
    assert np.allclose(np.diff(run.recording.times), 0.05)
    check = verify(run)  # the prefix that survived matches a re-flight
    assert check.ok, check.message


def test_ctrl_c_closes_the_recording_cleanly(tmp_path):
    path = tmp_path / "recording.mcap"
    process = _start_realtime_run(tmp_path)
    try:
        _wait_for_bytes(path, 20_000, process)
        process.send_signal(signal.SIGINT)
        _, stderr = process.communicate(timeout=30)  # reads the pipes, so none fills up
    finally:
        _stop(process)
    assert process.returncode == 130, stderr.decode()
    assert b"Traceback" not in stderr and b"skysim: interrupted" in stderr
    with path.open("rb") as handle:
        assert make_reader(handle).get_summary() is not None
    run = read_run(path)
    assert run.complete
    assert run.recording.events[-1].kind == "interrupted"
    assert verify(run).ok


@pytest.fixture(scope="module")
def flown(tmp_path_factory):
    out = tmp_path_factory.mktemp("run")
    steps = [Step("Form a triangle at height 2m centered at zero.", 30.0),
             Step("move 1 m forward", 30.0)]
    result = fly_and_report(Config(seed=3), 3, steps, out, plots=False)
    return out, result


def test_run_writes_recording_and_replay_reproduces_its_metrics(flown):
    out, result = flown
    assert out / "recording.mcap" in result.files
    again = replay(out / "recording.mcap")
    for key, value in compute_metrics(result.recording).items():
        _assert_close(again.metrics[key], value, key)
    np.testing.assert_array_equal(again.run.recording.positions, result.recording.positions)
    np.testing.assert_array_equal(again.run.recording.goals, result.recording.goals)
    np.testing.assert_array_equal(again.run.recording.active, result.recording.active)
    assert again.run.recording.events == result.recording.events
    assert again.run.config == Config(seed=3)


def _assert_close(ours, theirs, where: str) -> None:
    """Equal, floats within 1e-9 (times come back from integer nanoseconds)."""
    if isinstance(theirs, dict):
        assert set(ours) == set(theirs), where
        for key in theirs:
            _assert_close(ours[key], theirs[key], f"{where}.{key}")
    elif isinstance(theirs, list | tuple):
        assert len(ours) == len(theirs), where
        for i, (a, b) in enumerate(zip(ours, theirs, strict=True)):
            _assert_close(a, b, f"{where}[{i}]")
    elif isinstance(theirs, float):
        assert ours == pytest.approx(theirs, rel=1e-9, abs=1e-9), where
    else:
        assert ours == theirs, where


def test_replay_writes_the_same_report(flown, tmp_path):
    out, _ = flown
    replay(out / "recording.mcap", tmp_path, plots=False)
    assert (tmp_path / "trajectory.csv").read_bytes() == (out / "trajectory.csv").read_bytes()
    assert (tmp_path / "events.json").read_bytes() == (out / "events.json").read_bytes()
    ours, theirs = (json.loads((d / "metrics.json").read_text()) for d in (tmp_path, out))
    for key in ("d_min_m", "v_peak_mps", "converged", "convergence_time_s", "collisions",
                "segments", "active_fraction", "filter_ms"):
        assert ours[key] == theirs[key], key


def test_verify_refly_commands_matches_exactly(flown):
    out, _ = flown
    check = verify(read_run(out / "recording.mcap"))
    assert check.ok and check.mode == "commands" and check.max_error_m == 0.0
    assert check.ticks == check.recorded_ticks == check.reflown_ticks


def test_verify_goal_schedule_mode_for_non_reproducible_planners(flown):
    out, _ = flown
    run = read_run(out / "recording.mcap")
    llm = replace(run, config=replace(run.config, planner=replace(run.config.planner,
                                                                  name="gemini")))
    check = verify(llm)
    assert check.ok and check.mode == "goals" and check.max_error_m == 0.0


def test_verify_catches_a_different_trajectory(flown):
    out, _ = flown
    run = read_run(out / "recording.mcap")
    moved = replace(run, start_positions=run.start_positions + [0.3, 0.0, 0.0])
    check = verify(moved)
    assert not check.ok and check.max_error_m > 0.01


def test_cli_replay_verify_json(flown, tmp_path, capsys):
    out, _ = flown
    code = main(["replay", str(out / "recording.mcap"), "--verify", "--json", "--out",
                 str(tmp_path), "--no-plots"])
    assert code == 0
    metrics = json.loads(capsys.readouterr().out)
    assert metrics["verify"]["ok"] and metrics["converged"]
    assert (tmp_path / "metrics.json").exists()


def test_cli_replay_of_a_non_recording_is_a_one_line_error(tmp_path, capsys):
    (tmp_path / "x.mcap").write_bytes(b"not an mcap")
    assert main(["replay", str(tmp_path / "x.mcap")]) == 2
    assert "not a SkySim recording" in capsys.readouterr().err


def test_verify_holds_as_long_as_the_recorded_planner_thought():
    from skysim.config import Config
    from skysim.control.session import Session
    from skysim.replay import planning_holds
    from skysim.telemetry.recorder import MemoryRecorder

    recorder = MemoryRecorder()
    session = Session(Config(seed=2), 3, recorder=recorder)
    session.emit("command", CIRCLE, command=CIRCLE)
    session.hold(0.25)  # 5 ticks of a slow (or realtime) planner
    session.emit("plan_applied", CIRCLE)
    session.hold(0.1)
    session.emit("command", "move 1 m up", command="move 1 m up")
    session.hold(0.15)  # interrupted while planning
    assert planning_holds(recorder.recording(), 0.05) == [5, 3]
