import json

from skysim.experiments.paper import paper_cases, run_paper_experiment


def test_cases_cover_scenario_a_at_each_size_and_scenario_b():
    cases = paper_cases([3, 10, 30])
    names = {(c.scenario, c.name, c.drones) for c in cases}
    for n in (3, 10, 30):
        for shape in ("circle r=2 m", "sphere r=2 m", "3D cube", "Christmas tree", "star"):
            assert ("A", shape, n) in names
    # a 5x6 grid has 30 places: at N = 3 or 10 the planner refuses it, so it flies at 30 only
    assert {n for (_, shape, n) in names if shape == "5x6 grid at 2 m"} == {30}
    assert ("A", "triangle (Fig. 2)", 3) in names
    assert ("A", "circle r=3 m (Fig. 2)", 10) in names
    assert ("B", "converge on one point", 10) in names
    assert ("B", "swap with opposite", 10) in names


def test_experiment_writes_a_comparison_table(tmp_path):
    report = run_paper_experiment([3], tmp_path, plots=False)
    assert report["all_ok"]
    rows = report["cases"]
    assert len(rows) == 8  # 6 formations at N=3 plus converge and swap at N=10
    assert all(r["collisions"] == 0 and r["v_peak_mps"] <= 0.5 + 1e-9 for r in rows)
    swap = next(r for r in rows if r["case"] == "swap with opposite")
    assert swap["outcome"] == "converged"
    summary = (tmp_path / "summary.md").read_text()
    assert "| A | triangle (Fig. 2) | 3 |" in summary and "≈34 s" in summary
    assert "Planning latency vs N" in summary and report["latency"][0]["drones"] == 3
    assert json.loads((tmp_path / "summary.json").read_text())["all_ok"] is True
    assert (tmp_path / "A-triangle-fig-2-n3" / "metrics.json").is_file()
