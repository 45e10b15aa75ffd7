"""The LLM prompt's few-shot examples are never commands that an evaluation scores."""

import re
import tomllib
from importlib import resources
from pathlib import Path

from skysim.bench.planner import DEFAULT_COMMAND
from skysim.bench.planner_accuracy import paper_commands
from skysim.experiments.paper import SCENARIO_A
from skysim.planners.llm.prompt import PROGRAM_EXAMPLES

ROOT = Path(__file__).resolve().parents[2]


def _normal(text: str) -> str:
    return " ".join(re.findall(r"[a-z0-9.]+", text.lower()))


def _evaluated() -> set[str]:
    cases = resources.files("skysim.bench").joinpath("data/language_cases.toml")
    commands = {c["command"] for c in tomllib.loads(cases.read_text())["case"]}
    commands |= {text for _, text, _ in SCENARIO_A} | {c for c, _ in paper_commands()}
    commands.add(DEFAULT_COMMAND)
    for scenario in (ROOT / "scenarios").glob("*.toml"):
        steps = tomllib.loads(scenario.read_text()).get("step", [])
        commands |= {step["command"] for step in steps}
    return {_normal(c) for c in commands}


def test_no_few_shot_example_is_an_evaluated_command():
    evaluated = _evaluated()
    assert len(evaluated) > 250
    for example, _ in PROGRAM_EXAMPLES:
        assert _normal(example) not in evaluated
        assert not any(_normal(example) in command for command in evaluated)
