"""The first Ctrl-C or SIGTERM stops a flight; a second one waits for its report
(``skysim.cli.interrupts``): in-process, and on a real ``skysim run`` process."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from skysim.cli.interrupts import STOPPING, interrupt_once

CIRCLE = "Form a circle of radius 3m at height 2m centered at zero."


def test_the_first_signal_interrupts_and_later_ones_are_only_noted(capsys):
    before = signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)
    with interrupt_once():
        with pytest.raises(KeyboardInterrupt):
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(1.0)  # the handler runs here
        for each in (signal.SIGINT, signal.SIGTERM, signal.SIGINT):
            os.kill(os.getpid(), each)
            time.sleep(0.05)  # noted, not raised: the block goes on
        finished = True
    assert finished
    assert capsys.readouterr().err.strip().splitlines() == [STOPPING]  # said once
    assert (signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)) == before


@pytest.mark.parametrize("second", [signal.SIGINT, signal.SIGTERM])
def test_a_second_signal_does_not_lose_the_report_of_a_stopped_run(tmp_path, second):
    """Before: Ctrl-C twice exited 130 with no report; Ctrl-C then SIGTERM was killed."""
    out = tmp_path / "run"
    command = [sys.executable, "-m", "skysim", "run", CIRCLE, "--drones", "30", "--realtime",
               "--no-plots", "--out", str(out)]
    # as from a terminal, whatever the parent of this test run ignores
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        _wait_for_flight(out / "recording.mcap", process)
        process.send_signal(signal.SIGINT)
        time.sleep(0.02)
        process.send_signal(second)
        _, err = process.communicate(timeout=60)
    finally:
        if process.poll() is None:
            process.kill()
            process.communicate()
    assert process.returncode == 130, err
    assert STOPPING in err and err.strip().endswith("skysim: interrupted"), err
    kinds = [event["kind"] for event in json.loads((out / "events.json").read_text())]
    assert "interrupted" in kinds and (out / "metrics.json").exists()


def _wait_for_flight(mcap: Path, process: subprocess.Popen, limit_s: float = 60) -> None:
    """Until the run's recording has its first chunks (the flight is under way)."""
    give_up = time.monotonic() + limit_s
    while not (mcap.exists() and mcap.stat().st_size >= 20_000):
        assert process.poll() is None, process.communicate()
        assert time.monotonic() < give_up, "the run wrote no recording"
        time.sleep(0.05)
