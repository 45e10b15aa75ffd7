"""A smoke test of ``skysim bench safety`` (the full N = 1000 benchmark is not a test)."""

from __future__ import annotations

import json

from skysim.bench.safety import main, meets_targets
from skysim.bench.safety_scenarios import box_lattice, make_case, scenarios_for
from skysim.config import Config
from skysim.formations import min_spacing

R_SAFE = Config().apf.r_min + Config().cbf.margin_m  # 0.805 m: what the CBF promises


def test_bench_safety_runs_small_and_writes_json_and_markdown(tmp_path, capsys):
    out = tmp_path / "bench"
    code = main(["--drones", "3", "--filter", "cbf,none", "--scenario",
                 "swap-opposite,converge", "--max-time", "30", "--no-plots", "--out",
                 str(out), "--json"], prog="skysim bench safety")
    assert code == 0
    report = json.loads(capsys.readouterr().out)
    rows = {(r["scenario"], r["filter"]): r for r in report["results"]}
    assert set(rows) == {("swap-opposite", "cbf"), ("swap-opposite", "none"),
                         ("converge", "cbf"), ("converge", "none")}
    cbf = rows[("swap-opposite", "cbf")]
    assert cbf["collisions"] == 0 and cbf["d_min_m"] >= R_SAFE - 1e-6
    assert cbf["converged_fraction"] == 1.0 and cbf["meets_targets"]
    assert not rows[("converge", "cbf")]["goals_spaced"]
    for key in ("tick_ms_p50", "tick_ms_p99", "tick_ms_max", "intervention_mps", "deadlocks",
                "convergence_time_s"):
        assert key in cbf
    assert cbf["traffic"] == "reactive" and cbf["tick_ms_max"] >= cbf["tick_ms_p99"]
    assert "| scenario |" in (out / "results.md").read_text()
    assert json.loads((out / "results.json").read_text())["results"]


def test_scenarios_have_spaced_goals_where_the_arrival_target_applies():
    assert scenarios_for(30) == ["swap-opposite", "converge", "random-permutation", "star",
                                 "christmas-tree", "formation-change", "swap-off-centre"]
    assert "swap-off-centre" in scenarios_for(768) and "swap-off-centre" not in scenarios_for(1000)
    assert "star" not in scenarios_for(100)
    assert min_spacing(box_lattice(1000)) >= 1.0 - 1e-9
    for name in ("swap-opposite", "random-permutation", "formation-change", "swap-off-centre"):
        assert make_case(name, 40).spaced
    block = make_case("swap-off-centre", 768).start
    fence = Config().geofence
    assert block[:, 0].max() < fence.x_max and block[:, 0].min() > fence.x_min


def test_the_off_centre_swap_of_600_drones_arrives_like_the_centred_one():
    """Issue 13 item 7: the ring turn is about the swarm's own centre, not the fence's (before,
    the plan was too slow about the fence's centre and 89 % arrived in 120 s reactively)."""
    from skysim.bench.safety import run_safety_bench

    report = run_safety_bench([600], ["cbf"], ["swap-off-centre"], 120.0, 0)
    row = report["results"][0]
    assert "ring turn of 180 deg" in row["traffic"]
    assert row["collisions"] == 0 and row["converged_fraction"] >= 0.99
    assert row["d_min_m"] >= Config().apf.r_min + Config().cbf.margin_m - 1e-6


def test_targets_need_zero_collisions_and_arrival():
    row = {"collisions": 0, "d_min_m": 0.795, "goals_spaced": True, "converged_fraction": 1.0,
           "drones": 1000, "tick_ms_p99": 40.0}
    assert meets_targets(row, 0.8)
    assert not meets_targets({**row, "tick_ms_p99": 60.0}, 0.8)
    assert not meets_targets({**row, "converged_fraction": 0.9}, 0.8)
    assert not meets_targets({**row, "d_min_m": 0.78}, 0.8)


def test_figures_show_tick_time_separation_and_arrival(tmp_path):
    from PIL import Image

    from skysim.bench.safety import run_safety_bench
    from skysim.bench.safety_report import write_figures

    report = run_safety_bench([3, 10], ["cbf", "none"], ["swap-opposite", "converge"],
                              max_time_s=20.0)
    files = write_figures(tmp_path, report)
    assert [f.name for f in files] == ["safety_ticks.png", "safety_dmin.png",
                                       "safety_arrived.png"]
    for f in files:
        with Image.open(f) as image:
            assert image.size[0] > 300 and image.size[1] > 200
