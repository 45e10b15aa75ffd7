"""The same sweep alone, on 1 and 2 pool workers and on a local Ray instance: identical rows
apart from the timing columns, and as results.csv/.parquet say."""

import csv
import json
import math

import pyarrow.parquet as pq
import pytest
from sweep_support import SMALL, write_sweep

from skysim.sweep import LOCAL, identity, is_timing, load_sweep, run_episode, run_sweep


@pytest.fixture(scope="module")
def sweeps(tmp_path_factory):
    """The small sweep run four ways: alone (in this process), 1 worker, 2 workers, Ray."""
    folder = tmp_path_factory.mktemp("identity")
    spec = load_sweep(write_sweep(folder, SMALL))
    alone = [run_episode(episode) for episode in spec.episodes()]
    runs = {"alone": alone}
    for label, options in (("w1", {"workers": 1}), ("w2", {"workers": 2}),
                           ("ray", {"workers": 2, "ray_address": LOCAL})):
        runs[label] = run_sweep(spec, folder / label, progress=False, **options).rows
    return folder, runs


def test_rows_identical_everywhere(sweeps):
    _, runs = sweeps
    expected = [identity(row) for row in runs["alone"]]
    assert len(expected) == 8
    assert all(row["status"] == "converged" for row in runs["alone"])
    for label in ("w1", "w2", "ray"):
        assert [identity(row) for row in runs[label]] == expected, label


def test_seeds_and_filters_differ(sweeps):
    """The rows compared are not trivially equal: seeds and filters change the flights."""
    _, runs = sweeps
    d_min = [row["d_min_m"] for row in runs["alone"]]
    assert len(set(d_min)) >= 6


def test_timing_columns_are_the_wall_clock_ones(sweeps):
    _, runs = sweeps
    row = runs["w2"][0]
    timing = sorted(column for column in row if is_timing(column))
    assert "wall_s" in timing and "planner_latency_s" in timing and "filter_ms.p50" in timing
    assert not any(is_timing(c) for c in ("d_min_m", "convergence_time_s", "seed", "ticks"))
    assert row["wall_s"] > 0


def test_results_files_hold_the_rows(sweeps):
    folder, runs = sweeps
    rows = runs["ray"]
    table = pq.read_table(folder / "ray" / "results.parquet").to_pylist()
    assert [identity(r) for r in table] == [identity(r) for r in rows]
    with (folder / "ray" / "results.csv").open(encoding="utf-8") as data:
        cells = list(csv.DictReader(data))
    assert [c["key"] for c in cells] == [r["key"] for r in rows]
    assert [float(c["d_min_m"]) for c in cells] == [r["d_min_m"] for r in rows]
    header = list(cells[0])
    assert header[:7] == ["episode", "command", "drones", "filter", "backend", "planner",
                          "seed"]
    assert {"status", "error", "wall_s", "intervention_mps.p99", "segments.0.d_min_m",
            "arrived_fraction"} <= set(header)
    metrics_fields = {"d_min_m", "v_peak_mps", "converged", "convergence_time_s",
                      "collisions", "planner_latency_s"}
    assert metrics_fields <= set(header)
    assert json.loads(cells[0]["collision_pairs"]) == []
    assert all(math.isclose(r["arrived_fraction"], 1.0) for r in rows)
