"""`--planner auto`: offline first, the named LLM (real client, loopback server) only for
commands the parser does not understand; never for negations or unsafe plans."""

import json
from dataclasses import replace

import numpy as np
import pytest
from llm_wire import WireServer

from skysim.cli import main
from skysim.config import Config, LlmParams, PlannerParams
from skysim.errors import CommandNotUnderstood, NotFlown, PlanRejected
from skysim.planners.auto import AutoPlanner
from skysim.planners.base import PLANNERS, PlanContext
from skysim.plugins import load_plugins
from skysim.types import SwarmState

START = [[0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [0.0, 1.0, 1.0]]
CIRCLE = '{"kind": "shape", "shape": "circle", "params": {"radius": 2}, "altitude": 1.5}'


@pytest.fixture
def server(monkeypatch):
    monkeypatch.setenv("OPENAI_API_KEY", "sk-test-SECRETopenai1234567890")
    wire = WireServer().start()
    yield wire
    wire.stop()


def auto(server) -> AutoPlanner:
    load_plugins()
    config = Config(planner=PlannerParams("auto", 10.0, fallback="openai"),
                    llm=LlmParams(base_url=server.url + "/v1", timeout_s=5.0, mode="program"))
    return PLANNERS.create("auto", config)


def plan(planner, text):
    return planner.plan(text, SwarmState.at_rest(START), PlanContext())


def test_understood_commands_never_reach_the_llm(server):
    result = plan(auto(server), "form a circle of radius 2 m at 1.5 m")
    assert result.planner == "offline" and server.requests == []


def test_a_refused_command_goes_to_the_fallback_with_the_parsers_reason(server):
    server.script(CIRCLE)
    result = plan(auto(server), "make a wobbly circle, 2 m across, at 1.5 m")
    assert result.planner == "openai (fallback)"
    assert result.notes[0].startswith("the offline parser refused (understood a circle")
    assert result.notes[1].startswith("read back: a circle of radius 2 m at 1.5 m")
    assert np.allclose(np.linalg.norm(result.goals[:, :2], axis=1), 2.0)
    sent = json.dumps(server.requests[0]["body"])
    assert "A rule-based parser read this command and refused" in sent and "wobbly" in sent


@pytest.mark.parametrize("text", ["don't climb 1 m", "if it rains, land", "where are you?"])
def test_negations_conditions_and_questions_never_reach_the_llm(server, text):
    with pytest.raises(NotFlown):
        plan(auto(server), text)
    assert server.requests == []


def test_an_unsafe_plan_is_not_sent_to_the_llm(server):
    with pytest.raises(PlanRejected):
        plan(auto(server), "climb 20 m then land")
    assert server.requests == []


def test_without_a_fallback_the_refusal_says_how_to_set_one():
    load_plugins()
    planner = PLANNERS.create("auto", Config(planner=PlannerParams("auto")))
    with pytest.raises(CommandNotUnderstood, match="--fallback gemini|openai|local"):
        plan(planner, "make a wobbly circle")


def test_an_unconfirmed_plan_is_not_flown(server):
    server.script(CIRCLE)
    planner = auto(server)
    asked = []
    planner.confirm = lambda p: asked.append(p.notes) or False
    with pytest.raises(CommandNotUnderstood, match="not confirmed"):
        plan(planner, "make a wobbly circle")
    assert asked and "read back: a circle" in asked[0][1]


def test_a_local_fallback_asks_for_confirmation_unless_yes():
    load_plugins()
    asked = PLANNERS.create("auto", Config(planner=PlannerParams("auto", fallback="local")))
    trusted = PLANNERS.create("auto", Config(planner=PlannerParams(
        "auto", fallback="local", confirm_local=False)))
    assert asked.confirm is not None and trusted.confirm is None


def test_cli_plan_says_which_planner_answered(server, capsys):
    server.script(CIRCLE)
    code = main(["plan", "make a wobbly circle", "--positions", json.dumps(START), "--json",
                 "--planner", "auto", "--fallback", "openai", "--llm-base-url",
                 server.url + "/v1", "--llm-mode", "program"])
    out = json.loads(capsys.readouterr().out)
    assert code == 0 and out["planner"] == "openai (fallback)"


def test_a_bad_fallback_name_is_a_config_error():
    with pytest.raises(Exception, match="planner.fallback must be"):
        replace(Config(), planner=PlannerParams("auto", fallback="bard")).validate()
