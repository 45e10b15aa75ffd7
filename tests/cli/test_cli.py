"""The command-line contract of DESIGN.md: JSON shape, exit codes, one-line errors."""

import json
import subprocess
import sys

import numpy as np
import pytest

from skysim.cli import main

CIRCLE = "Form a circle of radius 3m at height 2m centered at zero."


def run_cli(*args):
    """The real console entry point in a subprocess (as a user runs it)."""
    return subprocess.run([sys.executable, "-m", "skysim", *args], capture_output=True,
                          text=True, timeout=120)


def test_plan_json_has_the_contract_keys():
    result = run_cli("plan", CIRCLE, "--drones", "10", "--json")
    assert result.returncode == 0, result.stderr
    data = json.loads(result.stdout)
    assert {"command", "planner", "goals", "latency_s"} <= set(data)
    assert data["command"] == CIRCLE and data["planner"] == "offline"
    goals = np.array(data["goals"])
    assert goals.shape == (10, 3)
    np.testing.assert_allclose(np.linalg.norm(goals[:, :2], axis=1), 3.0, atol=1e-6)
    np.testing.assert_allclose(goals[:, 2], 2.0)


def test_plan_keeps_the_drone_order_of_given_positions(capsys):
    positions = [[0, 0, 1], [1, 0, 1], [5, 5, 1]]
    code = main(["plan", "move 2 m forward", "--positions", json.dumps(positions), "--json"])
    assert code == 0
    goals = json.loads(capsys.readouterr().out)["goals"]
    np.testing.assert_allclose(goals, np.array(positions) + [2, 0, 0])


def test_plan_assigns_slots_to_the_nearest_drones(capsys):
    positions = [[3.2, 0, 2], [-3.1, 0, 2]]
    main(["plan", "Form a line 6 m long along the x axis at height 2 m centered at zero",
          "--positions", json.dumps(positions), "--json"])
    goals = np.array(json.loads(capsys.readouterr().out)["goals"])
    assert goals[0, 0] > 0 > goals[1, 0]


@pytest.mark.parametrize(
    ("args", "code", "needle"),
    [(["plan", "make me a sandwich", "--drones", "5"], 3, "not understand"),
     (["plan", "Form a circle of radius 20 m", "--drones", "5"], 4, "geofence"),
     (["plan", "   ", "--drones", "5"], 2, "empty"),
     (["plan", CIRCLE, "--drones", "0"], 2, "at least 1"),
     (["plan", CIRCLE, "--drones", "-4"], 2, "at least 1"),
     (["plan", CIRCLE, "--drones", "1000000"], 2, "maximum"),
     (["plan", CIRCLE, "--drones", "ten"], 2, "whole number"),
     (["plan", CIRCLE, "--positions", "[[0,0]]"], 2, "triples"),
     (["plan", CIRCLE, "--positions", "[[0,0,1]]", "--drones", "3"], 2, "holds 1 drones"),
     (["plan", CIRCLE, "--planner", "gpt-17"], 2, "unknown planner 'gpt-17'; valid: "),
     (["run", CIRCLE, "--filter", "magic", "--out", "x"], 2,
      "unknown safety filter 'magic'; valid: apf, ")],
)
def test_errors_exit_non_zero_with_one_line_and_no_goals(args, code, needle, capsys):
    assert exit_code(args) == code
    out, err = capsys.readouterr()
    assert out == ""
    assert len(err.strip().splitlines()) == 1
    assert needle.lower() in err.lower()


def exit_code(args):
    """main()'s exit code, whether returned or raised by argparse."""
    try:
        return main(args)
    except SystemExit as stop:
        return stop.code


def test_bad_drone_count_exit_code_in_a_real_process():
    result = run_cli("plan", CIRCLE, "--drones", "0")
    assert result.returncode == 2 and result.stdout == ""
    assert len(result.stderr.strip().splitlines()) == 1


def test_run_writes_metrics_and_figures(tmp_path):
    out = tmp_path / "circle"
    result = run_cli("run", CIRCLE, "--drones", "10", "--out", str(out))
    assert result.returncode == 0, result.stderr
    assert "converged in" in result.stdout and "d_min" in result.stdout
    metrics = json.loads((out / "metrics.json").read_text())
    for key in ("d_min_m", "v_peak_mps", "converged", "convergence_time_s", "collisions",
                "planner_latency_s"):
        assert key in metrics
    assert metrics["converged"] is True and metrics["collisions"] == 0
    assert metrics["v_peak_mps"] <= 0.5 + 1e-9
    for name in ("trajectory.csv", "formation.png", "distances.png", "velocity.png",
                 "flight.gif"):
        assert (out / name).stat().st_size > 0


def test_run_of_a_rejected_command_holds_and_still_writes_the_log(tmp_path, capsys):
    out = tmp_path / "far"
    code = main(["run", "Form a circle of radius 30 m", "--drones", "4", "--out", str(out),
                 "--no-plots"])
    assert code == 4
    assert "geofence" in capsys.readouterr().err
    events = json.loads((out / "events.json").read_text())
    assert [e["kind"] for e in events][:2] == ["command", "plan_rejected"]


def test_help_explains_every_command():
    for command in ("plan", "run", "experiment", "bench"):
        result = run_cli(command, "--help")
        assert result.returncode == 0 and "usage: skysim" in result.stdout


def test_bench_control_prints_json_with_the_contract_keys():
    result = run_cli("bench", "control", "--drones", "30", "--ticks", "5", "--json")
    assert result.returncode == 0, result.stderr
    rows = json.loads(result.stdout)["results"]
    assert rows[0]["filter"] == "apf" and rows[0]["drones"] == 30
    assert {"tick_ms_p50", "tick_ms_p99", "baseline_ms_p50"} <= set(rows[0])


def test_unknown_benchmark_is_refused_in_one_line(capsys):
    assert exit_code(["bench", "warp-drive"]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1


@pytest.mark.parametrize("command", ["plan", "run"])
def test_start_ground_reaches_the_config_and_is_documented(command, capsys):
    from skysim.cli import build_parser
    from skysim.cli.options import config_from_args

    parser = build_parser()
    args = parser.parse_args([command, "take off", "--start", "ground"])
    assert config_from_args(args).sim.start == "ground"
    assert config_from_args(parser.parse_args([command, "x"])).sim.start == "hover"
    with pytest.raises(SystemExit) as exit_:
        parser.parse_args([command, "x", "--start", "air"])
    assert exit_.value.code == 2
    with pytest.raises(SystemExit):
        parser.parse_args([command, "--help"])
    assert "--start {hover,ground}" in capsys.readouterr().out


def test_the_bridge_names_a_large_swarm_by_its_first_and_last_drones():
    from skysim.cli.ros2 import _name_range

    assert _name_range(["a", "b", "c"]) == "a, b, c"
    names = [f"cf{i}" for i in range(1, 1001)]
    assert _name_range(names) == "cf1, cf2, cf3, ..., cf1000"


def test_plan_takes_the_speed_limit_from_the_config_as_run_does(tmp_path, capsys):
    """A rotation at 12 deg/s on r = 3 m needs 0.63 m/s: over the default v_max 0.5, within
    a config's v_max 1.0; `skysim plan` judges it by the config's limit, as `skysim run`."""
    fast = tmp_path / "fast.toml"
    fast.write_text("[apf]\nv_max = 1.0\n")
    command = ("form a circle of radius 3 m at 2 m, then rotate it at 12 degrees per second "
               "for 15 seconds")
    assert main(["plan", command, "--drones", "10", "--config", str(fast)]) == 0, \
        capsys.readouterr()
    assert "rotate" in capsys.readouterr().out.lower()


def test_a_reader_that_goes_away_ends_the_output_quietly():
    """`skysim plan ... | head -1`: no traceback, the status of a SIGPIPE'd process."""
    import subprocess
    import sys

    process = subprocess.Popen([sys.executable, "-m", "skysim", "plan", "form a circle",
                                "--drones", "2000"], stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE)
    first = process.stdout.readline()
    process.stdout.close()  # the reader goes away after one line
    _, err = process.communicate(timeout=60)
    assert first.startswith(b"planned 2000 goals")
    assert err == b"" and process.returncode == 141
