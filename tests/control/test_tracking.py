"""Moving formations flown live: a spinning circle holds its radius and rate (the issue's
Done-means, through `skysim run` and its recording, kinematic and quadrotor), the tracking
error reaches metrics.json, and a motion is interrupted or refused like any command."""

import json

import numpy as np
import pytest

from skysim.cli import main
from skysim.config import ApfParams, Config
from skysim.control.session import Session
from skysim.control.tracking import error_summary, lead_goals

COMMAND = ("form a circle of radius 3 m at 2 m, then rotate it at 12 degrees per second "
           "for 15 seconds")


def spin_of(run_dir) -> dict:
    """Radius (m) and angular rate (deg/s) of the swarm in trajectory.csv over the steady
    part of the recorded spin (its "motion_done" event gives the window)."""
    rows = np.loadtxt(run_dir / "trajectory.csv", delimiter=",", skiprows=1, usecols=range(5))
    events = json.loads((run_dir / "events.json").read_text())
    done = next(e["data"] for e in events if e["kind"] == "motion_done")
    ramp, duration = done["motion"]["ramp_s"], done["motion"]["duration_s"]
    n = int(rows[:, 1].max()) + 1
    times = rows[rows[:, 1] == 0, 0]
    xy = rows[:, 2:4].reshape(len(times), n, 2)
    window = (times >= done["started_s"] + ramp) & (times <= done["started_s"] + duration - ramp)
    arms = xy[window] - xy[window].mean(axis=1, keepdims=True)
    angles = np.unwrap(np.arctan2(arms[..., 1], arms[..., 0]), axis=0)
    rates = np.degrees(np.polyfit(times[window], angles, 1)[0])
    return {"radius": np.linalg.norm(arms, axis=-1), "rates": rates,
            "seconds": float(times[window][-1] - times[window][0])}


@pytest.mark.parametrize("backend", ["kinematic", "quadrotor"])
def test_a_spinning_circle_holds_its_radius_and_rate(tmp_path, backend):
    config = tmp_path / "fast.toml"
    config.write_text("[apf]\nv_max = 1.0\n")  # the rim needs 0.63 m/s: above the paper's 0.5
    out = tmp_path / backend
    code = main(["run", COMMAND, "--drones", "10", "--config", str(config), "--backend",
                 backend, "--out", str(out), "--no-plots"])
    assert code == 0
    spin = spin_of(out)
    assert spin["seconds"] >= 13.9
    assert np.abs(spin["rates"] - 12.0).max() <= 0.15 * 12.0
    assert np.abs(spin["radius"] - 3.0).max() <= 0.15 * 3.0
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["collisions"] == 0
    tracking = metrics["tracking_error_m"]
    assert tracking["motions"] == 1 and tracking["drone_ticks"] == 10 * 320
    assert 0 < tracking["mean"] <= tracking["p99"] <= tracking["max"] < 0.3
    if backend == "kinematic":  # a single integrator follows the lead goals exactly
        assert np.abs(spin["rates"] - 12.0).max() < 0.05
        assert tracking["mean"] < 0.01


def test_with_the_papers_v_max_the_said_rate_is_refused_and_nothing_moves(tmp_path, capsys):
    out = tmp_path / "run"
    code = main(["run", COMMAND, "--drones", "10", "--out", str(out), "--no-plots"])
    assert code == 4
    assert "at most 8.5 deg/s fits" in capsys.readouterr().err
    events = json.loads((out / "events.json").read_text())
    assert not any(e["kind"] == "motion_done" for e in events)
    assert json.loads((out / "metrics.json").read_text())["tracking_error_m"] is None


def _circle_session(**apf: float) -> Session:
    config = Config(apf=ApfParams(**apf))
    session = Session(config, 8)
    assert session.command("form a circle of radius 2 m at 2 m").outcome == "converged"
    return session


def test_a_newer_command_supersedes_a_motion():
    session = _circle_session(v_max=1.0)
    ticks = iter(range(10**6))
    session.interrupted = lambda: next(ticks) > 40
    outcome = session.command("spin the circle for 20 s")
    assert outcome.outcome == "superseded"
    assert session.time_s - outcome.start_s < 3.0


def test_a_motion_from_where_the_swarm_holds_is_checked_again():
    session = _circle_session(v_max=2.0)
    session.goals = session.goals + [8.5, 0.0, 0.0]  # held near the fence's edge
    outcome = session.command("spin the circle for 10 s")
    assert outcome.outcome == "rejected" and "geofence" in outcome.reason


def test_lead_goals_give_the_reference_velocity():
    reference = np.cumsum(np.full((5, 2, 3), 0.02), axis=0)
    goals = lead_goals(reference, 0.05, 1.0)
    assert np.allclose(1.0 * (goals - reference[:-1]), 0.4)  # 0.02 m per 0.05 s
    assert error_summary(np.array([])) == {"mean": 0.0, "p99": 0.0, "max": 0.0}
