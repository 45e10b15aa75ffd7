"""Moving formations in shows: a spin is one more segment (exact samples, exported pieces
that match them), a command of several steps plans to the same timeline as the equivalent
show file, and such a show validates and flies without the filter intervening."""

import numpy as np
import pytest

from skysim.cli import main
from skysim.formations.motion import Motion
from skysim.show import load_show, plan_show, show_from_command, show_series
from skysim.show.fly import fly_show
from skysim.show.moving import Moving
from skysim.show.segments import Hold

COMMAND = "form a circle of radius 3 m at 2 m, spin it for 10 s, then make a star and land"
EQUIVALENT = """
[[scene]]
command = "form a circle of radius 3 m at 2 m"
[[scene]]
command = "spin it for 10 s"
[[scene]]
command = "make a star"
[[scene]]
command = "land"
"""


@pytest.fixture(scope="module")
def spoken():
    return plan_show(show_from_command(COMMAND), 10)


def test_a_command_of_steps_is_the_same_timeline_as_its_show_file(tmp_path, spoken):
    path = tmp_path / "equivalent.toml"
    path.write_text(EQUIVALENT)
    written = plan_show(load_show(path), 10)
    a, b = spoken.timeline, written.timeline
    assert [type(s).__name__ for s in a.segments] == [type(s).__name__ for s in b.segments]
    assert np.allclose(a.starts, b.starts) and a.duration_s == pytest.approx(b.duration_s)
    times = np.linspace(0, a.duration_s, 997)
    for x, y in zip(a.sample(times), b.sample(times), strict=True):
        assert np.allclose(x, y)
    assert [s.command for s in spoken.scenes] == [s.command for s in written.scenes]


def test_the_spin_scene_is_a_moving_segment_that_turns_in_place(spoken):
    moving = [s for s in spoken.timeline.segments if isinstance(s, Moving)]
    assert len(moving) == 1 and moving[0].motion.kind == "spin"
    spin = moving[0]
    pos, vel, _ = spin.sample(np.linspace(0, spin.duration_s, 200))
    radius = np.linalg.norm(pos[..., :2] - pos[..., :2].mean(axis=1, keepdims=True), axis=-1)
    assert np.allclose(radius, 3.0, atol=1e-6)
    assert np.abs(vel[0]).max() == 0 and np.abs(vel[-1]).max() < 1e-12  # starts, ends at rest
    assert np.linalg.norm(vel, axis=-1).max() <= 0.9 * 0.5 + 1e-9  # slowed to v_max's 90 %
    assert any("slowed to fit" in note for note in spoken.scenes[1].notes)


def test_exported_pieces_follow_the_motion():
    angles = np.linspace(0, 2 * np.pi, 6, endpoint=False)
    base = np.c_[2 * np.cos(angles), 2 * np.sin(angles), np.full(6, 2.0)]
    for motion in (Motion("spin", 11.0, rate_deg_s=-12.0, ramp_s=1.0),
                   Motion("breathe", 9.0, amplitude_m=0.5, period_s=8.0, ramp_s=1.0),
                   Motion("wave", 9.0, amplitude_m=0.3, period_s=4.0, ramp_s=1.0)):
        segment = Moving(base, motion)
        for drone in (0, 3):
            pieces = segment.pieces(drone)
            assert sum(p.duration_s for p in pieces) == pytest.approx(motion.duration_s)
            start = 0.0
            for piece in pieces:
                local = np.linspace(0, piece.duration_s, 7)
                poly = np.array([np.polyval(c[::-1], local) for c in piece.coeffs]).T
                exact = segment.sample(start + local)[0][:, drone]
                assert np.abs(poly - exact).max() < 1e-3
                start += piece.duration_s


def test_a_show_with_a_spin_validates_and_flies_without_intervening(spoken):
    summary = show_series(spoken.timeline, 0.05).summary(spoken.limits)
    assert summary["valid"], summary["problems"]
    assert summary["min_distance_m"] >= 0.8 and summary["max_speed_mps"] <= 0.5
    flight = fly_show(spoken, plots=False, gif=False)
    assert flight.metrics["collisions"] == 0
    assert flight.metrics["show_flight"]["intervention_fraction"] == 0
    assert flight.metrics["show_flight"]["tracking_error_m"]["max"] < 1e-6


def test_a_timed_hold_is_a_hold_segment():
    plan = plan_show(show_from_command("form a line at 2 m, then hold for 5 s"), 4)
    holds = [s for s in plan.timeline.segments if isinstance(s, Hold)]
    assert any(h.duration_s == 5.0 for h in holds)


@pytest.mark.parametrize("args", [["--no-fly"], ["x.toml", "--command", "land", "--no-fly"]])
def test_the_cli_wants_a_file_or_a_command(args, capsys):
    assert main(["show", *args]) != 0
    assert "give a show file or --command TEXT" in capsys.readouterr().err


def test_the_cli_plans_a_show_from_a_command(tmp_path, capsys):
    code = main(["show", "--command", "form a circle at 2 m, then spin it for 5 s",
                 "--drones", "6", "--out", str(tmp_path), "--no-fly", "--no-plots"])
    assert code == 0
    assert "scene 2" not in capsys.readouterr().err
    assert (tmp_path / "show.json").exists() and (tmp_path / "trajectories.csv").exists()
