"""Show files: one-line errors for bad files; the exported CSVs match the plan."""

import csv
import json

import numpy as np
import pytest

from skysim.cli import main
from skysim.errors import CommandNotUnderstood, InvalidInput, PlanRejected
from skysim.show import load_show, plan_show, show_from_dict
from skysim.show.export import CRAZYSWARM2_HEADER, write_crazyswarm2, write_trajectories

SMALL = {"drones": 6, "scene": [{"command": "form a line at height 2 m", "hold_s": 1},
                                {"command": "form a circle of radius 3 m at height 2.5 m"}]}


@pytest.mark.parametrize(("data", "words"), [
    ({"scene": []}, "at least one [[scene]]"),
    ({"drones": 3, "fly": True, "scene": [{"command": "land"}]}, "unknown show key(s): fly"),
    ({"scene": [{"command": "land", "hold": 2}]}, "scene 1: unknown key(s) hold"),
    ({"scene": [{"command": "land", "hold_s": -1}]}, "scene 1: hold_s must be"),
    ({"scene": [{"transition_s": 3}]}, "scene 1 needs a command"),
    ({"drones": 0, "scene": [{"command": "land"}]}, "show drones must be"),
    ({"limits": {"a_max": 1}, "scene": [{"command": "land"}]}, "unknown limits key(s)"),
    ({"limits": {"a_max_mps2": 0}, "scene": [{"command": "land"}]}, "limits.a_max_mps2"),
    ({"config": {"apf": {"r_min": "big"}}, "scene": [{"command": "land"}]}, "apf.r_min"),
])
def test_bad_show_files_raise_one_line_errors(data, words):
    with pytest.raises(InvalidInput) as error:
        show_from_dict(data)
    assert words in str(error.value) and "\n" not in str(error.value)


def test_bad_toml_is_one_line(tmp_path):
    path = tmp_path / "broken.toml"
    path.write_text("[[scene]\ncommand = 'land'\n")
    with pytest.raises(InvalidInput, match="not valid TOML") as error:
        load_show(path)
    assert "\n" not in str(error.value)


def test_a_scene_the_planner_refuses_is_named():
    data = {"drones": 4, "scene": [{"command": "form a line at height 2 m"},
                                   {"command": "do a barrel roll"}]}
    with pytest.raises(CommandNotUnderstood, match=r"^scene 2 \('do a barrel roll'\)"):
        plan_show(show_from_dict(data))
    fenced = {"drones": 4, "scene": [{"command": "form a circle of radius 30 m"}]}
    with pytest.raises(PlanRejected, match="^scene 1 "):
        plan_show(show_from_dict(fenced))


def test_trajectories_csv_reads_back_as_the_plan(tmp_path):
    plan = plan_show(show_from_dict(SMALL))
    path = write_trajectories(plan.timeline, tmp_path / "trajectories.csv", 0.05)
    with path.open(newline="") as handle:
        rows = list(csv.reader(handle))
    assert rows[0] == ["t", "drone", "x", "y", "z"]
    data = np.array(rows[1:], dtype=float)
    t = data[::plan.n, 0]
    assert (data[:, 1].reshape(-1, plan.n) == np.arange(plan.n)).all()
    assert t[0] == 0.0 and t[-1] == pytest.approx(plan.timeline.duration_s, abs=1e-3)
    expected = plan.timeline.sample(t)[0].reshape(-1, 3)
    np.testing.assert_allclose(data[:, 2:], expected, atol=1e-3)


def test_crazyswarm2_csv_evaluates_to_the_plan(tmp_path):
    plan = plan_show(show_from_dict(SMALL))
    paths = write_crazyswarm2(plan.timeline, tmp_path)
    assert [p.name for p in paths[:2]] == ["crazyflie.csv", "crazyflie2.csv"]
    for drone, path in enumerate(paths):
        lines = path.read_text().splitlines()
        assert lines[0] == CRAZYSWARM2_HEADER
        table = np.loadtxt(path, delimiter=",", skiprows=1, usecols=range(33), ndmin=2)
        assert table[:, 0].sum() == pytest.approx(plan.timeline.duration_s, abs=1e-6)
        ends = np.concatenate([[0.0], np.cumsum(table[:, 0])])
        t = np.linspace(0, plan.timeline.duration_s, 97)
        piece = np.clip(np.searchsorted(ends, t, side="right") - 1, 0, len(table) - 1)
        local = t - ends[piece]
        got = np.array([[np.polynomial.polynomial.polyval(tt, table[k, 1 + 8 * a:9 + 8 * a])
                         for a in range(3)] for tt, k in zip(local, piece, strict=True)])
        np.testing.assert_allclose(got, plan.timeline.sample(t)[0][:, drone], atol=1e-6)


def test_cli_writes_every_file(tmp_path, capsys):
    show = tmp_path / "small.toml"
    show.write_text('name = "small"\ndrones = 6\n[[scene]]\n'
                    'command = "form a line at height 2 m"\nhold_s = 1\n')
    out = tmp_path / "out"
    assert main(["show", str(show), "--out", str(out), "--no-gif", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert {"valid", "min_distance_m", "max_speed_mps", "max_accel_mps2", "duration_s",
            "scenes", "flight"} <= set(report)
    assert report["valid"] and report["flight"]["collisions"] == 0
    assert report["scenes"][0]["command"] == "form a line at height 2 m"
    for name in ("show.json", "trajectories.csv", "validation.png", "metrics.json",
                 "recording.mcap", "crazyswarm2/crazyflie6.csv"):
        assert (out / name).exists(), name
    assert "d_min_m" in json.loads((out / "metrics.json").read_text())


def test_cli_bad_file_exits_2_with_one_line(tmp_path, capsys):
    show = tmp_path / "bad.toml"
    show.write_text('[[scene]]\ncommand = "land"\nspeed = 3\n')
    assert main(["show", str(show), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("skysim: error: scene 1: unknown key(s) speed") and "\n" not in err
