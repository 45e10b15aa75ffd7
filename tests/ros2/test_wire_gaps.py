"""The bridge never goes quiet on the wire: a peer process listening to a drone's cmd_vel
sees a message every tick while a 2 s LLM plans and the goals of 100 drones are guarded
and assigned. Gaps are wall-clock, measured in the
listener's process, from the bridge's first command to its last."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "planners"))
from llm_wire import Reply, WireServer  # noqa: E402
from test_ros2_bridge import _skysim, _wait_for_line, dds_env  # noqa: E402, F401

TICK_S = 0.05
LISTENER = Path(__file__).with_name("cmd_vel_listener.py")
GRID_PROGRAM = ('{"kind": "shape", "shape": "grid", "params": {"rows": 10, "cols": 10, '
                '"spacing": 1.0}, "altitude": 2.0}')
LOADED = 3.0
"""Largest gap allowed, in ticks, on a loaded 2-core machine (the issue's bound)."""
QUIET = 1.5
"""Largest gap allowed, in ticks, with nothing else running (the issue's quiet bound)."""
STANDIN_NICE = 10
"""The stand-in runs at low priority: it plays a simulator on another machine."""


def fly_and_listen(env: dict, n: int, bridge_args: list[str], commands: str | list[str],
                   out: Path, standin_args: tuple[str, ...] = (), pause_s: float = 5.0,
                   fly_limit_s: float = 120.0, fly_s: float | None = None
                   ) -> tuple[np.ndarray, list[dict]]:
    """Stand-in, listener and bridge as three processes; ``commands`` are sent on the topic
    once the bridge has flown (held) for a second, ``pause_s`` apart, and the bridge runs
    until each has its outcome (a single command must converge), or, given ``fly_s``, for
    that long after the last was sent. The listener's gaps (s) over the whole time the
    bridge published, and the bridge's events (given ``fly_s``, as a peer saw them on
    /skysim/events: the bridge was stopped mid-flight)."""
    times = out / "times.json"
    standin = _skysim("ros2", "standin", "--drones", str(n), "--duration", "200",
                      *standin_args, env=env, preexec_fn=lambda: os.nice(STANDIN_NICE))
    wire_events = out / "wire_events.json"
    listener = subprocess.Popen([sys.executable, str(LISTENER), "--out", str(times),
                                 "--events", str(wire_events)],
                                env=env, stderr=subprocess.PIPE, text=True)
    bridge = None
    try:
        _wait_for_line(listener, "listening")
        bridge = _skysim("ros2", "bridge", "--drones", str(n), "--out", str(out / "run"),
                         *bridge_args, env=env)
        _wait_for_line(bridge, "bridge up")
        for k, command in enumerate([commands] if isinstance(commands, str) else commands):
            time.sleep(1.0 if k == 0 else pause_s)
            sender = subprocess.run([sys.executable, "-m", "skysim", "ros2", "send", command],
                                    env=env, capture_output=True, text=True, timeout=60)
            assert sender.returncode == 0, sender.stderr
        sent = 1 if isinstance(commands, str) else len(commands)
        if fly_s is not None:
            time.sleep(fly_s)
        else:
            outcomes = _outcome_lines(bridge, sent, fly_limit_s)
            assert sent > 1 or "converged" in outcomes[-1], outcomes
        bridge.terminate()
        _, bridge_err = bridge.communicate(timeout=60)
        assert fly_s is not None or (out / "run" / "events.json").exists(), \
            f"bridge exited {bridge.returncode} without its report: {bridge_err[-2000:]}"
        listener.terminate()
        listener.communicate(timeout=30)
    finally:
        for process in (bridge, standin, listener):
            if process is not None and process.poll() is None:
                process.kill()
            if process is not None:
                process.communicate(timeout=30)
    stamps = np.array(json.loads(times.read_text()))
    assert len(stamps) > 40, f"only {len(stamps)} cmd_vel messages seen"
    gaps = np.diff(stamps)
    print(f"N = {n}: {len(stamps)} cmd_vel messages, gaps p50 {np.median(gaps) * 1e3:.0f} "
          f"ms, p99 {np.percentile(gaps, 99) * 1e3:.0f} ms, max {gaps.max() * 1e3:.0f} ms")
    if fly_s is not None:  # stopped mid-flight: the events as a peer saw them on the wire
        return gaps, json.loads(wire_events.read_text())
    return gaps, json.loads((out / "run" / "events.json").read_text())


def _outcome_lines(bridge: subprocess.Popen, count: int, limit_s: float) -> list[str]:
    """The bridge's first ``count`` outcome lines on stdout ("planned ... · converged in
    ...", "rejected: ... · holding position", ...), waiting up to limit_s s for them."""
    import selectors

    selector = selectors.DefaultSelector()
    selector.register(bridge.stdout, selectors.EVENT_READ)
    give_up, lines = time.monotonic() + limit_s, []
    while len(lines) < count and time.monotonic() < give_up:
        if selector.select(timeout=0.5):
            line = bridge.stdout.readline()
            if not line and bridge.poll() is not None:
                break
            lines += [line.strip()] if " · " in line else []
    assert len(lines) == count, f"{len(lines)} of {count} outcomes in {limit_s:.0f} s: {lines}"
    return lines


def fly_100_with_a_slow_llm(env: dict, out: Path) -> np.ndarray:
    """100 drones, a 10 x 10 grid from an OpenAI-wire server that answers after 2 s; the
    listener's gaps, s, after checking the slow answer was waited for."""
    server = WireServer().start()
    server.script(Reply(GRID_PROGRAM, delay_s=2.0))
    try:
        env = dict(env, OPENAI_API_KEY="sk-test-not-a-real-key")
        gaps, events = fly_and_listen(
            env, 100, ["--planner", "openai", "--llm-base-url", server.url + "/v1"],
            "spread into a 10 by 10 grid at 2 m", out)
    finally:
        server.stop()
    assert len(server.requests) == 1
    applied = next(e for e in events if e["kind"] == "plan_applied")
    assert applied["data"]["latency_s"] >= 2.0  # the slow answer was waited for ...
    return gaps


def test_no_gap_while_a_two_second_llm_plans_100_drones(dds_env, tmp_path):  # noqa: F811
    """Beside the rest of the suite (the loaded machine of the issue)."""
    gaps = fly_100_with_a_slow_llm(dds_env, tmp_path)
    assert gaps.max() < LOADED * TICK_S, f"max gap {gaps.max() * 1e3:.0f} ms"  # ... flying


@pytest.mark.solo
def test_no_gap_above_one_and_a_half_ticks_on_a_quiet_machine(dds_env, tmp_path):  # noqa: F811
    """The same flight with nothing else running (the issue's quiet bound)."""
    gaps = fly_100_with_a_slow_llm(dds_env, tmp_path)
    assert gaps.max() < QUIET * TICK_S, f"max gap {gaps.max() * 1e3:.0f} ms"


SWAP = "All drones swap positions with the drone directly opposite to you."


@pytest.mark.solo
def test_no_gap_while_1000_drones_are_planned_guarded_and_routed_offline(dds_env,  # noqa: F811
                                                                        tmp_path):
    """The paper's swap for 1000 drones on the bridge's default filter (APF): the opposite
    matching, guard and spacing check in the planning thread, then 8 s of flight. (With
    `--filter cbf` the ring-turn plan's slot assignment is one ~55 ms slice on the loop:
    docs/realtime.md.) The stand-in runs at the loop's 20 Hz and at low priority: it stands for a
    simulator on another machine, and at 50 Hz its 50,000 odometry messages a second would
    take a core of their own. Solo: stand-in, listener and bridge for 1000 drones load the
    two cores themselves (beside the rest of the suite the bridge gets a third of a core,
    not the ~0.6 it needs)."""
    gaps, events = fly_and_listen(dds_env, 1000, [], SWAP, tmp_path,
                                  standin_args=("--rate", "20"), fly_s=8.0)
    applied = [e["data"] for e in events if e["kind"] == "plan_applied"]
    assert [a["command"] for a in applied] == [SWAP], events
    assert len(gaps) > 150  # ~11 s of commands
    assert gaps.max() < LOADED * TICK_S, f"max gap {gaps.max() * 1e3:.0f} ms"
