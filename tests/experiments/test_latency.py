from PIL import Image

from skysim.experiments.latency import latency_markdown, measure_latency, plot_latency
from skysim.planners.offline import OfflinePlanner


def test_latency_rows_count_samples_and_refusals(tmp_path):
    commands = ["Form a circle of radius 2 m", "Form a 5x6 grid at 2 m"]
    rows = measure_latency(OfflinePlanner(), commands, [3, 40], repeats=2)
    assert [r["drones"] for r in rows] == [3, 40]
    assert all(r["samples"] == 4 for r in rows)
    assert rows[0]["refused"] == 2 and rows[1]["refused"] == 2  # 30 places, 3 or 40 drones
    assert all(0 < r["p50_ms"] <= r["p90_ms"] <= r["max_ms"] for r in rows)
    assert rows[0]["paper_mean_s"] == 34.0 and rows[1]["paper_mean_s"] is None
    table = latency_markdown(rows)
    assert "| 40 | 4 (2) |" in table and "≈34 s" in table
    path = plot_latency(rows, tmp_path / "latency.png")
    assert Image.open(path).size == (700, 360)
