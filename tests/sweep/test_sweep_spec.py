"""Sweep files: the product of the axes, defaults, overrides, command files, and one-line
errors for every mistake (through the CLI: exit 2, one line on stderr)."""

from pathlib import Path

import pytest
from sweep_support import CIRCLE, SWAP, write_sweep

from skysim.cli import main
from skysim.sweep import load_sweep, run_episode, sweep_from_dict

ROOT = Path(__file__).resolve().parents[2]


def test_product_in_file_order_with_defaults():
    spec = sweep_from_dict({"commands": [CIRCLE, SWAP], "filters": ["apf", "cbf"],
                            "seeds": 3, "overrides": {"sim": {"spawn_jitter_m": [0, 0.2]}}})
    episodes = spec.episodes()
    assert len(episodes) == 2 * 2 * 1 * 2
    assert [e.index for e in episodes] == list(range(8))
    first = episodes[0].axes
    assert first == {"command": CIRCLE, "drones": 10, "filter": "apf", "backend": "kinematic",
                     "planner": "offline", "seed": 3, "sim.spawn_jitter_m": 0}
    assert episodes[1].axes["sim.spawn_jitter_m"] == 0.2
    assert episodes[-1].axes["command"] == SWAP and episodes[-1].axes["filter"] == "cbf"
    assert len({e.key for e in episodes}) == 8
    config = episodes[1].build_config()
    assert (config.sim.spawn_jitter_m, config.seed, config.filter) == (0.2, 3, "apf")


def test_key_depends_on_what_the_episode_is():
    one = sweep_from_dict({"commands": [CIRCLE]}).episodes()[0]
    again = sweep_from_dict({"commands": [CIRCLE], "drones": [10]}).episodes()[0]
    other = sweep_from_dict({"commands": [CIRCLE], "config": {"apf": {"kp": 2.0}}}).episodes()
    assert one.key == again.key != other[0].key


def test_scenario_and_show_files_are_commands(tmp_path):
    show = tmp_path / "tiny_show.toml"
    show.write_text('drones = 4\n[[scene]]\ncommand = "form a circle of radius 2 m at height '
                    '2 m"\nhold_s = 1\n', encoding="utf-8")
    scenario = ROOT / "scenarios" / "swap.toml"
    sweep = write_sweep(tmp_path, f'commands = ["tiny_show.toml", "{scenario}"]\n')
    episodes = load_sweep(sweep).episodes()
    assert [e.axes["drones"] for e in episodes] == [4, 10]  # each file's own
    show_row, swap_row = (run_episode(e) for e in episodes)
    assert show_row["status"] == "converged", show_row["error"]
    assert "show_flight.tracking_error_m.max" in show_row
    assert swap_row["status"] == "converged", swap_row["error"]
    assert swap_row["segments.1.command"].startswith("All drones swap")


BAD = [
    ('drones = [3]\n', "needs commands"),
    (f'commands = ["{CIRCLE}"]\nfilter = ["apf"]\n', "unknown key(s) filter; valid: name,"),
    (f'commands = ["{CIRCLE}"]\nfilters = ["apf", "magic"]\n',
     "filters: unknown safety filter 'magic'; valid: apf, cbf,"),
    (f'commands = ["{CIRCLE}"]\nbackends = ["gazebo"]\n', "unknown backend 'gazebo'"),
    (f'commands = ["{CIRCLE}"]\ndrones = []\n', "drones is an empty list"),
    (f'commands = ["{CIRCLE}"]\ndrones = [3, 3]\n', "drones lists 3 more than once"),
    (f'commands = ["{CIRCLE}"]\ndrones = [0]\n', "drones must be at least 1"),
    (f'commands = ["{CIRCLE}"]\nseeds = [1.5]\n', "seeds must be whole numbers"),
    ('commands = [""]\n', "the command text is empty"),
    (f'commands = ["{CIRCLE}"]\n[overrides]\n"sim.warp" = [1]\n', "unknown field sim.warp"),
    (f'commands = ["{CIRCLE}"]\n[overrides]\n"sim.rate_hz" = [20, -5]\n',
     "sim.rate_hz must be > 0"),
    (f'commands = ["{CIRCLE}"]\n[overrides]\nseed = [1]\n', "must be section.field"),
    (f'commands = ["{CIRCLE}"]\n[config]\napf = {{ kp = "fast" }}\n', "apf.kp must be float"),
    ('commands = ["missing.toml"]\n', "cannot read command file"),
    ('commands = ["unclosed\n', "is not valid TOML"),
]


@pytest.mark.parametrize(("text", "message"), BAD)
def test_bad_sweep_files_are_one_line(tmp_path, capsys, text, message):
    sweep = write_sweep(tmp_path, text)
    assert main(["sweep", str(sweep), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("skysim: error: sweep file ")
    assert message in err
    assert not (tmp_path / "out").exists()


def test_missing_sweep_file_and_bad_flags(tmp_path, capsys):
    assert main(["sweep", str(tmp_path / "nope.toml"), "--out", str(tmp_path)]) == 2
    assert "cannot read sweep file" in capsys.readouterr().err
    sweep = write_sweep(tmp_path, f'commands = ["{CIRCLE}"]\n')
    assert main(["sweep", str(sweep), "--out", str(tmp_path / "o"), "--workers", "0"]) == 2
    assert "--workers must be at least 1" in capsys.readouterr().err


def test_row_holds_every_metrics_json_field(tmp_path):
    """With --episode-reports the episode writes `skysim run`'s files; its row holds every
    field of that metrics.json, flattened, with the same values (but the trajectory.csv
    stride, which describes a file rows do not have)."""
    import json

    from skysim.sweep.episode import flatten, is_timing

    episode = sweep_from_dict({"commands": [f"take off, then {CIRCLE}"],
                               "drones": [4]}).episodes()[0]
    row = run_episode(episode, report_dir=str(tmp_path))
    metrics = json.loads((tmp_path / "00000" / "metrics.json").read_text(encoding="utf-8"))
    assert row["status"] == "converged", row["error"]
    expected = flatten(metrics)
    assert "segments.1.command" in expected  # two steps flown
    for column, value in expected.items():
        if column not in ("drones", "filter", "backend", "planner", "seed",
                          "trajectory_csv_stride_ticks"):
            assert column in row, column
            if not is_timing(column):
                assert row[column] == value, column
