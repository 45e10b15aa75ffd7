"""A tiny run of the control benchmark: report keys, table, script entry point."""

from __future__ import annotations

import json

import numpy as np
import pytest

from skysim.bench.control import (
    auto_baseline_ticks,
    format_table,
    main,
    packed_cluster,
    run_control_bench,
)

RESULT_KEYS = {"filter", "drones", "tick_ms_p50", "tick_ms_p99", "baseline_ms_p50",
               "speedup_p50", "ticks", "baseline_ticks"}


@pytest.fixture(scope="module")
def report():
    # N = 30: below ~15 drones the paper's loop is cheaper than numpy's per-call overhead.
    return run_control_bench((10, 30), ticks=10, baseline_ticks=3)


def test_report_has_the_documented_keys(report):
    assert [r["drones"] for r in report["results"]] == [10, 30]
    for result in report["results"]:
        assert set(result) >= RESULT_KEYS
        assert result["filter"] == "apf"
        assert (result["ticks"], result["baseline_ticks"]) == (10, 3)
        assert result["tick_ms_p50"] <= result["tick_ms_p99"]
        assert result["max_abs_diff_mps"] < 1e-12
    assert {"python", "numpy", "cpu_count"} <= set(report["machine"])
    json.dumps(report)


@pytest.mark.solo
def test_vectorised_beats_the_paper_loop_at_30_drones(report):
    """Solo: a timing ratio measured in one process, which another test worker on the same
    two cores can tip (0.92 in one CI run)."""
    assert report["results"][1]["speedup_p50"] > 1


def test_benchmark_state_is_dense():
    state, goals = packed_cluster(30)
    d = np.linalg.norm(state.positions[:, None] - state.positions[None], axis=-1)
    close = (d[np.triu_indices(30, 1)] < 0.8).sum()
    assert close >= 30  # at least one neighbour inside r_min per drone on average
    np.testing.assert_array_equal(goals, goals[:1].repeat(30, axis=0))


def test_table_lists_each_size(report):
    table = format_table(report)
    assert "speedup" in table.splitlines()[0]
    assert sum(line.startswith("apf") for line in table.splitlines()) == 2


def test_auto_baseline_ticks_scale_down_with_n():
    assert auto_baseline_ticks(30, 200) == 200
    assert auto_baseline_ticks(300, 200) == 22
    assert auto_baseline_ticks(1000, 200) == 3
    assert auto_baseline_ticks(1000, 1) == 1


def test_main_writes_json_to_a_path(tmp_path, capsys):
    out = tmp_path / "bench.json"
    assert main(["--drones", "20", "--ticks", "3", "--baseline-ticks", "2",
                 "--json", str(out)]) == 0
    captured = capsys.readouterr()
    assert "apf" in captured.out and "N=20" in captured.err
    assert json.loads(out.read_text())["results"][0]["drones"] == 20


def test_main_json_without_path_prints_only_json_to_stdout(capsys):
    assert main(["--drones", "20", "--ticks", "3", "--baseline-ticks", "2", "--json"]) == 0
    captured = capsys.readouterr()
    assert json.loads(captured.out)["results"][0]["ticks"] == 3
    assert "speedup" in captured.err


@pytest.mark.parametrize("drones", ["abc", "1", "30,-3"])
def test_main_rejects_bad_drone_lists(drones, capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["--drones", drones])
    assert exit_info.value.code == 2
    assert "drone" in capsys.readouterr().err
