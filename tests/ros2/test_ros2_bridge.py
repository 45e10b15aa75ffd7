"""The ROS 2 bridge: in-process with a fake link, and over DDS with a separate stand-in."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pytest

from skysim.cli.interrupts import STOPPING
from skysim.config import Config
from skysim.errors import BackendUnavailable
from skysim.ros2.backend import Ros2Backend
from skysim.ros2.bridge import Bridge
from skysim.ros2.names import drone_names
from skysim.safety.passthrough import PassthroughFilter

TRIANGLE = "Form a triangle at height 2m centered at zero."


class FakeLink:
    """Drones that track cmd_vel perfectly, in-process (no DDS)."""

    def __init__(self, names, start):
        self.names = list(names)
        self.positions = np.array(start, dtype=float)
        self.velocities = np.zeros_like(self.positions)
        self.seen = np.ones(len(self.names), bool)
        self.commands, self.use_apf, self.goals, self.events = [], [], [], []
        self.closed = False

    def poll_odometry(self):
        self.positions = self.positions + self.velocities * 0.05

    def publish_cmd_vel(self, velocities):
        self.velocities = np.array(velocities)

    def publish_goals(self, t, goals):
        self.goals.append(np.array(goals))

    def publish_event(self, text):
        self.events.append(json.loads(text))

    def poll_commands(self):
        out, self.commands = self.commands, []
        return out

    def poll_use_apf(self):
        return self.use_apf.pop() if self.use_apf else None

    def close(self):
        self.closed = True


def _fast(config: Config) -> Config:
    from dataclasses import replace

    return replace(config, sim=replace(config.sim, rate_hz=200.0, settle_time_s=0.1))


def _triangle_ok(positions: np.ndarray) -> None:
    sides = [np.linalg.norm(positions[i] - positions[(i + 1) % 3]) for i in range(3)]
    assert np.allclose(sides, 2 * np.sqrt(3), atol=0.25), sides  # radius 2 m
    assert np.allclose(positions[:, 2], 2.0, atol=0.15)


def test_bridge_flies_commands_from_the_topic_and_switches_use_apf():
    start = [[0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [2.0, 0.0, 1.0]]
    links = []

    def factory(names):
        links.append(FakeLink(names, start))
        return links[-1]

    bridge = Bridge(_fast(Config()), 3, link_factory=factory)
    link = links[0]
    assert link.names == drone_names(3)
    link.commands.append(TRIANGLE)
    link.use_apf.append(False)
    outcomes = bridge.serve([], once=False, should_stop=lambda: bool(bridge.session.outcomes))
    assert outcomes[0].outcome == "converged"
    _triangle_ok(link.positions)
    assert isinstance(bridge.session.safety, PassthroughFilter) and not bridge.use_apf
    kinds = [e["kind"] for e in link.events]
    assert "use_apf" in kinds and "plan_applied" in kinds and "converged" in kinds
    np.testing.assert_allclose(link.goals[-1], bridge.session.goals)
    bridge.close()
    assert link.closed and np.all(link.velocities == 0)


def test_ros2_backend_without_odometry_says_what_is_missing():
    class Silent(FakeLink):
        def __init__(self, names):
            super().__init__(names, np.zeros((len(names), 3)))
            self.seen[:] = False

    backend = Ros2Backend(link_factory=Silent, odom_timeout_s=0.1)
    with pytest.raises(BackendUnavailable, match="/crazyflie2/odom"):
        backend.reset(np.zeros((2, 3)))


LOOPBACK = """<CycloneDDS><Domain id="any"><General><Interfaces>
<NetworkInterface name="lo"/></Interfaces><AllowMulticast>false</AllowMulticast></General>
<Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>30</MaxAutoParticipantIndex>
<Peers><Peer address="127.0.0.1"/></Peers></Discovery></Domain></CycloneDDS>"""


@pytest.fixture
def dds_env(tmp_path):
    """Loopback-only Cyclone DDS (no multicast) on a domain no other test holds: domains
    are claimed with an exclusive lock file, so parallel workers never share one."""
    config = tmp_path / "cyclonedds.xml"
    config.write_text(LOOPBACK)
    lock = None
    for domain in range(101 + os.getpid() % 50, 221):
        path = Path(tempfile.gettempdir()) / f"skysim-test-dds-domain-{domain}.lock"
        try:
            os.close(os.open(path, os.O_CREAT | os.O_EXCL))
        except FileExistsError:
            if time.time() - path.stat().st_mtime > 600:  # left by a killed run
                path.unlink(missing_ok=True)
            continue
        lock = path
        break
    assert lock is not None, "no free DDS domain"
    env = dict(os.environ, CYCLONEDDS_URI=config.as_uri(), ROS_DOMAIN_ID=str(domain))
    yield env
    lock.unlink(missing_ok=True)


def _skysim(*args: str, env: dict, **kwargs) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "skysim", *args], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kwargs)


def fly_triangle_over_dds(env: dict, out: Path, *standin_args: str) -> dict:
    """A 3-drone stand-in (``standin_args`` added) and a bridge flying TRIANGLE once, as
    two processes; the bridge's metrics, after checking both exited cleanly and that the
    flight converged with no collision within the speed limit. Recording in ``out``."""
    standin = _skysim("ros2", "standin", "--drones", "3", "--duration", "90", *standin_args,
                      env=env)
    try:
        bridge = _skysim("ros2", "bridge", "--drones", "3", "--command", TRIANGLE, "--once",
                         "--out", str(out), "--json", env=env)
        try:
            stdout, stderr = bridge.communicate(timeout=90)
        finally:
            if bridge.poll() is None:
                bridge.kill()
                bridge.communicate()
        assert bridge.returncode == 0, stderr
        assert standin.poll() is None, standin.communicate()
    finally:
        standin.terminate()
        standin.communicate(timeout=20)
    assert standin.returncode == 0
    metrics = json.loads(stdout)
    assert metrics["converged"] and metrics["collisions"] == 0
    assert metrics["v_peak_mps"] <= 0.5 + 1e-6
    return metrics


def test_triangle_flown_over_dds_by_two_processes(dds_env, tmp_path):
    out = tmp_path / "bridge"
    fly_triangle_over_dds(dds_env, out)
    from skysim.telemetry.mcap_reader import read_run

    run = read_run(out / "recording.mcap")
    assert run.complete and run.commands == [TRIANGLE]
    _triangle_ok(run.recording.positions[-1])
    start = run.start_positions  # the stand-in's spawn grid, read from odometry
    assert np.allclose(start[:, 2], 1.0)


CIRCLE_30 = "Form a circle of radius 3m at height 2m centered at zero."


def test_a_second_sigterm_does_not_lose_the_bridges_report(dds_env, tmp_path):
    """A supervisor that signals twice: the first SIGTERM stops the flight, the second waits
    for the report (before: exit 130 and no events.json)."""
    # 30 drones: closing the links and writing the report take long enough that the
    # second signal lands there, where it used to abort the writing
    standin = _skysim("ros2", "standin", "--drones", "30", "--duration", "90", env=dds_env)
    out = tmp_path / "bridge"
    bridge = _skysim("ros2", "bridge", "--drones", "30", "--command", CIRCLE_30, "--out",
                     str(out), env=dds_env)
    try:
        _wait_for_line(bridge, "bridge up")
        time.sleep(2.0)  # flying
        bridge.terminate()
        _wait_for_line(bridge, "bridge stopping")
        bridge.terminate()  # lands while the links close and the report is written
        _, err = bridge.communicate(timeout=30)
    finally:
        for process in (bridge, standin):
            if process.poll() is None:
                process.kill()
            process.communicate()
    # stopped (converged or not), or killed by a second signal that came only after the
    # report was written; never 130 with the report lost
    assert bridge.returncode in (0, 5, -signal.SIGTERM), (bridge.returncode, err)
    assert bridge.returncode == -signal.SIGTERM or STOPPING in err, err  # noted, not obeyed
    kinds = [e["kind"] for e in json.loads((out / "events.json").read_text())]
    assert "command" in kinds and (out / "metrics.json").exists()


def test_send_and_use_apf_reach_a_running_bridge(dds_env, tmp_path):
    standin = _skysim("ros2", "standin", "--drones", "3", "--duration", "90", env=dds_env)
    out = tmp_path / "bridge"
    bridge = _skysim("ros2", "bridge", "--drones", "3", "--out", str(out), env=dds_env)
    try:
        _wait_for_line(bridge, "bridge up")
        for args in (("use-apf", "off"), ("send", TRIANGLE)):
            sender = subprocess.run([sys.executable, "-m", "skysim", "ros2", *args],
                                    env=dds_env, capture_output=True, text=True, timeout=30)
            assert sender.returncode == 0, sender.stderr
        _wait_for_line(bridge, "converged", stream="stdout")
        bridge.terminate()  # SIGTERM stops it like Ctrl-C: report and recording written
        bridge.communicate(timeout=30)
    finally:
        for process in (bridge, standin):
            if process.poll() is None:
                process.kill()
            process.communicate()
    events = json.loads((out / "events.json").read_text())
    kinds = [e["kind"] for e in events]
    assert kinds.index("use_apf") < kinds.index("command") < kinds.index("converged")
    assert events[kinds.index("use_apf")]["data"]["use_apf"] is False


def _wait_for_line(process: subprocess.Popen, text: str, stream: str = "stderr",
                   limit_s: float = 60) -> None:
    import selectors

    pipe = getattr(process, stream)
    selector = selectors.DefaultSelector()
    selector.register(pipe, selectors.EVENT_READ)
    give_up = time.monotonic() + limit_s
    seen = []
    while time.monotonic() < give_up:
        if selector.select(timeout=0.5):
            line = pipe.readline()
            seen.append(line)
            if text in line:
                return
            if not line and process.poll() is not None:
                break
    raise AssertionError(f"{text!r} never appeared on {stream}: {''.join(seen)[-2000:]}")


def test_bridge_cli_without_cyclone_is_a_one_line_error(monkeypatch, capsys):
    from skysim.cli import main

    monkeypatch.setitem(sys.modules, "cyclonedds", None)
    assert main(["ros2", "standin", "--drones", "1"]) == 1
    assert "pip install 'skysim[ros]'" in capsys.readouterr().err


def test_paths_are_loopback_only(dds_env):
    assert "lo" in Path(dds_env["CYCLONEDDS_URI"].removeprefix("file://")).read_text()


def test_rclpy_entry_point_without_ros_says_how_to_get_it():
    from skysim.ros2 import rclpy_node

    with pytest.raises(BackendUnavailable, match="jazzy"):
        rclpy_node.main(["--drones", "1"])


def test_send_with_no_bridge_listening_fails_with_a_clear_line(dds_env):
    """A command nobody received is an error, never a silent exit 0. (Domain 231 is
    outside the fixture's range: a participant another test left in a worker process may
    still hold a domain the fixture hands out again.)"""
    began = time.monotonic()
    sender = subprocess.run([sys.executable, "-m", "skysim", "ros2", "send", "land",
                             "--wait", "1"], env=dict(dds_env, ROS_DOMAIN_ID="231"),
                            capture_output=True, text=True, timeout=60)
    assert sender.returncode == 1
    assert "nobody subscribes to /skysim/user_command" in sender.stderr
    assert len(sender.stderr.strip().splitlines()) == 1
    assert time.monotonic() - began < 30
