"""A command that arrives on the topic while another is flying takes over at the next
tick: the first ends "superseded", the second flies to convergence."""

from __future__ import annotations

import numpy as np
from test_ros2_bridge import TRIANGLE, FakeLink, _fast, _triangle_ok

from skysim.config import Config
from skysim.ros2.bridge import Bridge

LINE = "Form a line along y at height 3 m"


def test_a_newer_command_supersedes_the_one_flying():
    start = [[0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [2.0, 0.0, 1.0]]
    links: list[FakeLink] = []
    bridge = Bridge(_fast(Config()), 3,
                    link_factory=lambda names: links.append(FakeLink(names, start)) or links[-1])
    link = links[0]
    link.commands.append(LINE)
    ticks = {"n": 0}

    def after_some_flight(backend):
        ticks["n"] += 1
        if ticks["n"] == 10:  # the line is under way: the triangle is sent
            link.commands.append(TRIANGLE)

    bridge.backend.hooks.insert(0, after_some_flight)
    outcomes = bridge.serve(should_stop=lambda: len(bridge.session.outcomes) >= 2)
    assert [o.outcome for o in outcomes] == ["superseded", "converged"]
    assert outcomes[0].flown and "newer command" in outcomes[0].reason
    assert outcomes[0].end_s < 1.0  # it did not fly on to the line's end
    _triangle_ok(link.positions)
    assert np.isfinite(link.velocities).all()
    kinds = [e["kind"] for e in link.events]
    assert kinds.count("plan_applied") == 2 and "superseded" in kinds
    bridge.close()


def test_commands_given_up_front_fly_one_after_another():
    start = [[0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [2.0, 0.0, 1.0]]
    links: list[FakeLink] = []
    bridge = Bridge(_fast(Config()), 3,
                    link_factory=lambda names: links.append(FakeLink(names, start)) or links[-1])
    outcomes = bridge.serve([LINE, TRIANGLE], once=True)
    assert [o.outcome for o in outcomes] == ["converged", "converged"]
    _triangle_ok(links[0].positions)
    bridge.close()
