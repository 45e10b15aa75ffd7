"""Helpers for the ground-station tests: step a live session until something happens,
time its ticks, and speak a command (Debian's espeak-ng, resampled with sox). A module of
its own, not conftest.py: other test folders have a conftest too, and ``from conftest
import`` would pick whichever was collected last."""

from __future__ import annotations

import shutil
import subprocess
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from skysim.planners.auto import AutoPlanner
from skysim.planners.offline import OfflinePlanner
from skysim.types import Plan
from skysim.web.live import LiveSession

CIRCLE = "Form a circle of radius 3m at height 2m centered at zero."
REFUSED = "make a wobbly circle"
"""A command the offline parser refuses (so `--planner auto` asks its fallback)."""
FAKE_READ_BACK = "read back: everyone 1 m up (a fake local model)"
SPOKEN_CIRCLE = "form a circle of radius three meters at a height of two meters"
"""The paper's N = 10 circle as a person says it (espeak-ng speaks it in the voice tests)."""


class FakeLocal:
    """A stand-in for the local model: every drone 1 m up, read back in its notes."""

    name = "local"

    def plan(self, command, state, ctx):
        return Plan(command, self.name, state.positions + np.array([0.0, 0.0, 1.0]),
                    ordered=True, notes=(FAKE_READ_BACK,))


def gated_planner() -> AutoPlanner:
    """`--planner auto --fallback local` as the CLI builds it: a local plan needs a yes
    (here a hook that would refuse; the ground station replaces it with its gate)."""
    return AutoPlanner(OfflinePlanner(), FakeLocal(), confirm=lambda plan: False)


def step_until(live: LiveSession, done: Callable[[], bool], max_steps: int = 4000) -> int:
    """Step ``live`` (no loop thread) until ``done()``; returns the steps taken."""
    for count in range(max_steps):
        if done():
            return count
        if live.status == "planning":
            time.sleep(0.002)  # the planner thread needs a moment
        live.step()
    raise AssertionError(f"not done after {max_steps} steps (status {live.status})")


def wait_until(done, timeout_s: float = 20.0) -> None:
    give_up = time.monotonic() + timeout_s
    while not done():
        assert time.monotonic() < give_up, "timed out"
        time.sleep(0.01)


def tick_stamps(live: LiveSession) -> list[float]:
    """Wall times (s) of every tick of ``live`` from now on."""
    stamps: list[float] = []
    tick = live.session.tick

    def stamped() -> None:
        tick()
        stamps.append(time.perf_counter())

    live.session.tick = stamped
    return stamps


def speech(text: str, pad_s: tuple[float, float] = (0.0, 0.0), repeat: int = 1,
           voice: str = "en-us", wpm: int = 160) -> bytes:
    """``text`` spoken by espeak-ng as a 16 kHz 16-bit mono WAV (``repeat`` times), with
    ``pad_s`` seconds of silence before and after. Fails (never skips) where espeak-ng or
    sox is missing: CI installs both (.ci/run)."""
    missing = [tool for tool in ("espeak-ng", "sox") if shutil.which(tool) is None]
    assert not missing, f"voice tests need {' and '.join(missing)}: apt-get install " \
                        "espeak-ng sox"
    with tempfile.TemporaryDirectory() as folder:
        raw, out = Path(folder) / "raw.wav", Path(folder) / "out.wav"
        subprocess.run(["espeak-ng", "-v", voice, "-s", str(wpm), "-w", str(raw), text],
                       check=True, capture_output=True)
        subprocess.run(["sox", *[str(raw)] * repeat, "-r", "16000", "-c", "1", "-b", "16",
                        str(out), "pad", str(pad_s[0]), str(pad_s[1])],
                       check=True, capture_output=True)
        return out.read_bytes()


