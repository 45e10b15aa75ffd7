"""A failing episode is a row with its error: a command the planner cannot understand, a
plan the guard rejects, a swarm too large; the sweep goes on and the CLI says how many."""

import pyarrow.parquet as pq
from sweep_support import CIRCLE, write_sweep

from skysim.cli import main

FAILING = f"""
commands = ["{CIRCLE}", "Do a barrel roll", "Form a sphere of radius 4 m at 2.5 m height"]
drones = [3, 20000]
"""


def test_failing_episodes_are_rows_with_their_error(tmp_path, capsys):
    sweep = write_sweep(tmp_path, FAILING)
    out = tmp_path / "out"
    assert main(["sweep", str(sweep), "--out", str(out), "--workers", "1"]) == 0
    captured = capsys.readouterr()
    assert "6 episodes (6 run now, 0 already done), 5 not flown" in captured.out
    assert "6/6 100%" in captured.err  # the progress bar
    rows = pq.read_table(out / "results.parquet").to_pylist()
    by = {(r["command"], r["drones"]): r for r in rows}
    assert by[(CIRCLE, 3)]["status"] == "converged" and by[(CIRCLE, 3)]["error"] == ""
    barrel = by[("Do a barrel roll", 3)]
    assert barrel["status"] == "failed" and "could not understand" in barrel["error"]
    sphere = by[("Form a sphere of radius 4 m at 2.5 m height", 3)]
    assert sphere["status"] == "rejected" and "outside the geofence" in sphere["error"]
    for command in (CIRCLE, "Do a barrel roll", "Form a sphere of radius 4 m at 2.5 m height"):
        big = by[(command, 20000)]
        assert big["status"] == "error"
        assert big["error"] == "drone count 20000 exceeds the maximum of 10000"
        assert big["d_min_m"] is None and big["wall_s"] >= 0
    summary = (out / "summary.md").read_text(encoding="utf-8")
    assert "6 episodes: 3 error, 1 converged, 1 failed, 1 rejected" in summary
    assert "exceeds the maximum of 10000" in summary
    assert (out / "summary.png").stat().st_size > 10_000


def test_rerun_into_the_same_folder_needs_resume(tmp_path, capsys):
    sweep = write_sweep(tmp_path, f'commands = ["{CIRCLE}"]\ndrones = [20000]\n')
    out = tmp_path / "out"
    assert main(["sweep", str(sweep), "--out", str(out), "--quiet"]) == 0
    assert main(["sweep", str(sweep), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert err.startswith("skysim: error: ") and "--resume" in err
    assert main(["sweep", str(sweep), "--out", str(out), "--quiet", "--resume"]) == 0
    assert "(0 run now, 1 already done)" in capsys.readouterr().out
