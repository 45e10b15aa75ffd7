"""skysim bench planner and experiment latency, on the offline planner and a loopback
OpenAI-compatible server (the local model's numbers are measured by hand: see README)."""

import csv
import json

import pytest
from llm_wire import WireServer

from skysim.bench.planner import format_table, main, run_planner_bench
from skysim.cli import main as skysim_main
from skysim.config import Config
from skysim.config.llm import LlmParams
from skysim.experiments.planner_latency import run_latency_experiment

CIRCLE = '{"kind": "shape", "shape": "circle", "params": {"radius": 3}, "altitude": 2}'


@pytest.fixture
def server(monkeypatch):
    monkeypatch.setenv("OPENAI_API_KEY", "sk-test-benchKEY0123456789")
    wire = WireServer().start()
    wire.script(CIRCLE)
    yield wire
    wire.stop()


def test_bench_rows_per_case_and_size(server):
    config = Config(llm=LlmParams(base_url=server.url + "/v1"))
    report = run_planner_bench(["offline", "openai:program"], [3, 10], repeats=2,
                               config=config)
    rows = report["results"]
    assert [(r["planner"], r["drones"]) for r in rows] == [
        ("offline", 3), ("offline", 10), ("openai", 3), ("openai", 10)]
    assert all(r["valid"] == 2 and r["error"] is None for r in rows)
    assert rows[2]["mode"] == "program" and rows[2]["completion_tokens"] == 22
    assert rows[0]["prompt_tokens"] is None
    assert "offline" in format_table(report)


def test_bench_cli_json(tmp_path, capsys):
    path = tmp_path / "bench.json"
    assert main(["--drones", "3", "--cases", "offline", "--json", str(path)]) == 0
    assert json.loads(path.read_text())["results"][0]["valid"] == 1
    capsys.readouterr()
    assert skysim_main(["bench", "planner", "--drones", "3", "--cases", "offline",
                        "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["results"][0]["planner"] == "offline"


def test_latency_experiment_per_planner_and_mode(server, tmp_path):
    config = Config(llm=LlmParams(base_url=server.url + "/v1"))
    report = run_latency_experiment(["offline", "openai:program", "openai:coordinates"],
                                    [3, 10], tmp_path, commands=["Form a circle"],
                                    config=config)
    assert set(report["series"]) == {"offline", "openai:program", "openai:coordinates"}
    program = report["series"]["openai:program"]
    assert [r["refused"] for r in program] == [0, 0]
    assert all(r["refused"] == 1 for r in report["series"]["openai:coordinates"])  # not a list
    assert {p.name for p in tmp_path.iterdir()} >= {"latency.json", "latency.md",
                                                    "latency.png", "planner_log.csv"}
    rows = list(csv.DictReader((tmp_path / "planner_log.csv").open()))
    assert {r["mode"] for r in rows} == {"program", "coordinates"}


def test_experiment_latency_cli(tmp_path, capsys):
    code = skysim_main(["experiment", "latency", "--cases", "offline", "--drones", "3",
                        "--out", str(tmp_path), "--no-plots"])
    assert code == 0 and (tmp_path / "latency.json").exists()
