"""skysim run --memory-drone-ticks: past the limit the report is drawn from a thinned copy
and metrics.json says so."""

import json

from skysim.cli import main

CIRCLE = "Form a circle of radius 3m at height 2m centered at zero."


def test_a_run_past_its_memory_limit_reports_what_it_thinned(tmp_path, capsys):
    out = tmp_path / "circle"
    code = main(["run", CIRCLE, "--drones", "4", "--out", str(out), "--no-plots",
                 "--memory-drone-ticks", "80"])
    assert code == 0, capsys.readouterr().err
    metrics = json.loads((out / "metrics.json").read_text())
    memory = metrics["memory"]
    assert memory["max_drone_ticks"] == 80 and memory["recording_stride_ticks"] > 1
    assert metrics["converged"] is True and metrics["ticks"] > memory["recording_ticks"]
    assert metrics["trajectory_csv_stride_ticks"] == memory["recording_stride_ticks"]
    rows = (out / "trajectory.csv").read_text().splitlines()
    assert len(rows) == 1 + 4 * memory["recording_ticks"]


def test_a_run_within_its_limit_has_no_memory_entry_and_a_bad_limit_is_refused(tmp_path,
                                                                                 capsys):
    out = tmp_path / "small"
    assert main(["run", CIRCLE, "--drones", "3", "--out", str(out), "--no-plots"]) == 0
    assert "memory" not in json.loads((out / "metrics.json").read_text())
    capsys.readouterr()
    assert main(["run", CIRCLE, "--drones", "3", "--out", str(out),
                 "--memory-drone-ticks", "1"]) != 0
    assert "--memory-drone-ticks" in capsys.readouterr().err
