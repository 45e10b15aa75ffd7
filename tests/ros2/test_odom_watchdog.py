"""The odometry watchdog: a drone whose odometry stops is stopped and given a wider berth;
when all stop, every drone is commanded zero; all resume when the data returns."""

from __future__ import annotations

import threading
import time
from dataclasses import replace

import numpy as np
import pytest
from test_ros2_bridge import FakeLink, dds_env  # noqa: F401

from skysim.config import Config
from skysim.ros2.backend import Ros2Backend
from skysim.ros2.params import Ros2Params
from skysim.ros2.watchdog import OdomWatchdog

STALE_S = 0.15


class SilentLink(FakeLink):
    """A FakeLink that stamps arrivals and can stop reporting some drones (``quiet``)."""

    def __init__(self, names, start):
        super().__init__(names, start)
        self.received_s = np.full(len(self.names), time.monotonic())
        self.quiet = np.zeros(len(self.names), bool)
        self.published = []

    def poll_odometry(self):
        super().poll_odometry()  # the drones fly on; only their reports stop
        self.received_s[~self.quiet] = time.monotonic()

    def publish_cmd_vel(self, velocities):
        super().publish_cmd_vel(velocities)
        self.published.append(np.array(velocities))


def _backend(**kwargs) -> tuple[Ros2Backend, SilentLink]:
    config = replace(Config(), ros2=Ros2Params(odom_stale_s=STALE_S))
    start = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [2.0, 0.0, 1.0]])
    links = []
    backend = Ros2Backend(config, link_factory=lambda names: links.append(
        SilentLink(names, start)) or links[-1], **kwargs)
    backend.reset(start)
    return backend, links[0]


def _fly(backend: Ros2Backend, seconds: float, dt: float = 0.02):
    cmd = np.tile([0.2, 0.1, 0.0], (3, 1))
    states = []
    for _ in range(round(seconds / dt)):
        states.append(backend.step(cmd, dt))
    return states


def test_one_drone_then_all_go_stale_and_all_resume():
    lines = []
    backend, link = _backend()
    backend.say = lines.append
    _fly(backend, 0.2)
    assert not backend.stale().any() and not link.events
    link.quiet[1] = True
    states = _fly(backend, 0.4)
    assert backend.stale().tolist() == [False, True, False]
    assert backend.stale_age_s()[1] > STALE_S and backend.stale_age_s()[[0, 2]].max() < 0.1
    np.testing.assert_array_equal(link.published[-1][1], 0.0)  # the stale drone: zero
    assert np.abs(link.published[-1][[0, 2]]).sum() > 0  # the others fly on
    u = states[-1].uncertainty_m
    assert u[0] == u[2] == 0.0
    assert u[1] == np.float64(Config().apf.v_max * backend.stale_age_s()[1])
    first = link.events[0]
    assert first["kind"] == "odom_stale" and first["data"]["drones"] == ["crazyflie2"]
    assert first["data"]["all"] is False

    link.quiet[:] = True
    _fly(backend, 0.4)
    assert backend.stale().all()
    assert not np.any(link.published[-1])  # every drone commanded zero
    everyone = link.events[-1]
    assert everyone["kind"] == "odom_stale" and everyone["data"]["all"] is True
    assert "all 3 drones" in everyone["message"] and "zero velocity" in everyone["message"]

    link.quiet[:] = False
    states = _fly(backend, 0.1)
    assert not backend.stale().any() and states[-1].uncertainty_m is None
    back = link.events[-1]
    assert back["kind"] == "odom_resumed" and back["data"]["was_all"] is True
    assert back["data"]["drones"] == ["crazyflie", "crazyflie2", "crazyflie3"]
    assert "resuming control" in back["message"]
    np.testing.assert_allclose(link.published[-1], np.tile([0.2, 0.1, 0.0], (3, 1)))
    kinds = [e["kind"] for e in link.events]
    assert kinds == ["odom_stale", "odom_stale", "odom_resumed"]
    assert lines == [e["message"] for e in link.events]  # each one a line on stderr too


def test_events_go_to_on_event_when_a_session_listens():
    heard = []
    backend, link = _backend()
    backend.say = lambda line: None
    backend.on_event = lambda kind, message, **data: heard.append((kind, data))
    link.quiet[2] = True
    _fly(backend, 0.3)
    assert [kind for kind, _ in heard] == ["odom_stale"] and not link.events
    assert heard[0][1]["indices"] == [2]
    assert [e.kind for e in backend.events] == ["odom_stale"]


def test_watchdog_transitions_on_a_synthetic_clock():
    said = []
    dog = OdomWatchdog(["a", "b"], 0.5, 0.5, lambda kind, message, **data: said.append(
        (kind, data)))
    received = np.array([0.0, 0.0])
    assert not dog.check(received, 0.4).any() and dog.uncertainty_m() is None
    assert dog.check(received, 0.6).all()  # both at once: one event, all
    assert said == [("odom_stale", said[0][1])] and said[0][1]["all"] is True
    np.testing.assert_allclose(dog.uncertainty_m(), [0.3, 0.3])
    received = np.array([1.0, 0.0])
    assert dog.check(received, 1.0).tolist() == [False, True]
    assert said[-1][0] == "odom_resumed" and said[-1][1]["gap_s"] == [1.0]
    np.testing.assert_allclose(dog.uncertainty_m(), [0.0, 0.5])


def test_stale_drone_over_dds_with_the_standin(dds_env, monkeypatch):  # noqa: F811
    """The stand-in (in a thread) stops drone 1's odometry at 1.0-2.5 s and everyone's at
    3.5-5.0 s; the backend, stepping at 20 Hz over DDS, stops them and resumes."""
    from skysim.ros2.dds import DdsDroneLink, DdsSwarmLink
    from skysim.ros2.standin import run_standin

    for key in ("CYCLONEDDS_URI", "ROS_DOMAIN_ID"):
        monkeypatch.setenv(key, dds_env[key])
    start = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [2.0, 0.0, 1.0]])
    drones = DdsDroneLink(["crazyflie", "crazyflie2", "crazyflie3"])
    stop = threading.Event()
    thread = threading.Thread(target=run_standin, args=(drones, start), daemon=True, kwargs={
        "should_stop": stop.is_set, "silence": [(1, 1.0, 2.5), (None, 3.5, 5.0)]})
    thread.start()
    began = time.monotonic()
    backend = Ros2Backend(link_factory=DdsSwarmLink)
    backend.say = lambda line: None
    sent, stale = [], []
    try:
        backend.reset(start)
        publish = backend.link.publish_cmd_vel
        backend.link.publish_cmd_vel = lambda v: (sent.append(np.array(v)), publish(v))
        while time.monotonic() - began < 6.5:
            stale.append(backend.stale())
            backend.step(np.tile([0.1, 0.0, 0.0], (3, 1)), 0.05)
    finally:
        stop.set()
        thread.join()
        backend.close()
        drones.close()
    stale, sent = np.array(stale), np.array(sent)
    kinds = [(e.kind, e.data["indices"]) for e in backend.events]
    assert kinds[:2] == [("odom_stale", [1]), ("odom_resumed", [1])], kinds
    assert kinds[2][0] == "odom_stale" and backend.events[2].data["all"] is True
    assert kinds[3] == ("odom_resumed", [0, 1, 2]) and len(kinds) == 4, kinds
    assert stale[:, 1].sum() > 10 and stale.all(axis=1).sum() > 10  # ~1 s each, at 20 Hz
    flown = sent[:len(stale)]  # close() sent one more, all zero
    np.testing.assert_array_equal(flown[stale], 0.0)  # a stale drone: zero, every tick
    assert np.all(flown[~stale] == [0.1, 0.0, 0.0])  # the others: the command as given
    assert not stale[-10:].any()  # resumed


def test_bridge_flies_on_through_a_gap_and_publishes_the_events():
    from test_ros2_bridge import TRIANGLE, _fast, _triangle_ok

    from skysim.ros2.bridge import Bridge

    config = replace(_fast(Config()), ros2=Ros2Params(odom_stale_s=STALE_S))
    start = [[0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [2.0, 0.0, 1.0]]
    links = []
    bridge = Bridge(config, 3, link_factory=lambda names: links.append(
        SilentLink(names, start)) or links[-1])
    link = links[0]
    bridge.backend.say = lambda line: None
    gap = {"began": None}

    def lose_drone_0(backend):  # 0.5 s without drone 0's odometry, early in the flight
        if backend.time > 0.2 and gap["began"] is None:
            gap["began"] = time.monotonic()
        link.quiet[0] = gap["began"] is not None and time.monotonic() - gap["began"] < 0.5

    bridge.backend.hooks.append(lose_drone_0)
    outcomes = bridge.serve([TRIANGLE], once=True)
    bridge.close()
    assert outcomes[0].outcome == "converged"
    _triangle_ok(link.positions)
    kinds = [e["kind"] for e in link.events]
    assert kinds.index("odom_stale") < kinds.index("odom_resumed") < kinds.index("converged")
    stale = next(e for e in link.events if e["kind"] == "odom_stale")
    assert stale["data"]["drones"] == ["crazyflie"] and stale["data"]["all"] is False


def test_standin_silence_windows():
    from skysim.cli.ros2 import _silence
    from skysim.errors import InvalidInput
    from skysim.ros2.standin import silent

    assert _silence("1@3-5", 3) == (1, 3.0, 5.0) and _silence("all@0-2", 3) == (None, 0.0, 2.0)
    for text, message in (("1@5-3", "T0 < T1"), ("7@1-2", "not one of 0..2"),
                          ("x@1-2", "DRONE@T0-T1"), ("1-2", "DRONE@T0-T1")):
        with pytest.raises(InvalidInput, match=message):
            _silence(text, 3)
    windows = [(1, 1.0, 2.0), (None, 3.0, 4.0)]
    assert silent(windows, 3, 0.5).tolist() == [False, False, False]
    assert silent(windows, 3, 1.5).tolist() == [False, True, False]
    assert silent(windows, 3, 3.5).all() and not silent(windows, 3, 4.0).any()
